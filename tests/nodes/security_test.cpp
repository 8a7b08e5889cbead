// DDS Security: with the test PKI (scripts/make_test_pki.sh) sim_node runs
// authenticated, access-controlled and encrypted. An outsider, with no
// security or with a complete PKI of its own, neither discovers it, nor
// reads its samples, nor gets a command to it; a participant holding the
// UAV's certificate cannot even create a ThrusterCommand writer. Each has a
// control: the USV's identity, which may.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"
#include "tests/support/test_pki.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

TEST(Security, AnOutsiderNeitherDiscoversNorReadsNorInjectsButTheUsvsIdentityDoes) {
  const TestPki pki;
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  config.edit("sim_node.yaml", "  profile: loopback", pki.yaml());
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  ChildProcess sim({built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("secure_sim.log"));
  ASSERT_TRUE(wait_for_output(sim, "summary|scenario '", 15s)) << sim.output();
  const auto probe = [&](std::vector<std::string> extra, const std::string& log) {
    std::vector<std::string> argv{built_executable("tests/dds_probe"), "outsider", "--domain", d, "--for-s", "4"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = std::make_unique<ChildProcess>(argv, temp_path(log));
    p->wait(30s);
    return p;
  };
  // No security at all.
  auto plain = probe({}, "outsider_plain.log");
  EXPECT_EQ(plain->wait(1s), std::optional<int>(0)) << plain->output();
  // A complete PKI of its own, from a CA Tandem does not trust.
  auto rogue = probe({"--security-dir", pki.rogue_dir(), "--identity", "rogue"}, "outsider_rogue.log");
  EXPECT_EQ(rogue->wait(1s), std::optional<int>(0)) << rogue->output();
  // Control: the USV's identity is let in, reads the vessel's state and commands it.
  auto usv = probe({"--security-dir", pki.dir(), "--identity", "usv_node"}, "insider_usv.log");
  EXPECT_EQ(usv->wait(1s), std::optional<int>(1)) << usv->output();
  EXPECT_NE(usv->output().find("matched"), std::string::npos);
  EXPECT_EQ(sim.stop(10s), std::optional<int>(0)) << sim.output();
  // Only the USV's identity's commands reached the vessel (40 in its 4 s, at most).
  const std::string sim_log = sim.output();
  const auto summary = sim_log.find("summary:");
  ASSERT_NE(summary, std::string::npos) << sim_log;
  const std::string received = sim_log.substr(sim_log.find("received ", summary) + 9);
  const int commands = std::stoi(received);
  EXPECT_GT(commands, 0) << sim_log;
  EXPECT_LE(commands, 41) << "only the insider's; the outsiders' sent 80 more";
}

TEST(Security, TheUavsCertificateCannotPublishThrusterCommands) {
  const TestPki pki;
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  const auto try_writer = [&](const std::string& identity) {
    ChildProcess p({built_executable("tests/dds_probe"), "forbidden-writer", "--domain", d, "--security-dir", pki.dir(),
                    "--identity", identity},
                   temp_path("forbidden_" + identity + ".log"));
    const auto code = p.wait(30s);
    return std::make_pair(code, p.output());
  };
  const auto [uav_code, uav_log] = try_writer("uav_node");
  EXPECT_EQ(uav_code, std::optional<int>(0)) << uav_log;
  EXPECT_NE(uav_log.find("uav_node may not publish ThrusterCommand"), std::string::npos) << uav_log;
  const auto [usv_code, usv_log] = try_writer("usv_node");
  EXPECT_EQ(usv_code, std::optional<int>(1)) << "the USV's identity may: " << usv_log;
}

}  // namespace
}  // namespace tandem::testing
