// usv_node between a hostile or broken network and its map: each bad
// ObstacleCloud and MissionGoal is refused with its reason, counted in the
// NodeStatus and the summary, and the node goes on (a good cloud after them
// is fused; a goal inside the mapped block is the planner's to refuse, and
// the vessel is then not driven).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

TEST(BadInput, UsvNodeRefusesBadCloudsAndGoalsWithTheirReasonsAndGoesOn) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  ChildProcess usv({built_executable("usv_node/usv_node"), "--config", config.path("usv_node.yaml"), "--domain", d},
                   temp_path("bad_input_usv.log"));
  ChildProcess hostile({built_executable("tests/dds_probe"), "send-bad-input", "--domain", d, "--for-s", "3"},
                       temp_path("bad_input_probe.log"));
  EXPECT_EQ(hostile.wait(60s), std::optional<int>(0)) << hostile.output() << usv.output();
  EXPECT_TRUE(usv.running()) << usv.output();
  EXPECT_EQ(usv.stop(10s), std::optional<int>(0)) << usv.output();
  const std::string log = usv.output();
  EXPECT_NE(log.find("refused ObstacleCloud: 1 future, 1 non_finite, 1 outside_area, 1 stale, 1 too_many_points, "
                     "1 wrong_frame; refused MissionGoal: 1 non_finite, 1 outside_area"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("fused 1 ObstacleCloud"), std::string::npos) << log;  // the good one
  EXPECT_NE(log.find("refused goal: outside_area"), std::string::npos) << log;
  // The goal inside the block: planned for, refused by the planner, no path tracked.
  EXPECT_NE(log.find("goal in collision"), std::string::npos) << log;
  EXPECT_NE(log.find("final state aborted"), std::string::npos) << log;
}

}  // namespace
}  // namespace tandem::testing
