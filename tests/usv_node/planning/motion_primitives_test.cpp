#include "usv_node/planning/motion_primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "usv_node/planning/path.hpp"

namespace tandem::usv {
namespace {

TEST(MotionPrimitives, TurnWholeBinsAtTheHullsRadius) {
  const double radius = 5.416;
  const LatticeConfig config;
  const MotionPrimitiveSet set(radius, config, false);
  EXPECT_EQ(set.heading_bins(), 72);
  ASSERT_EQ(set.primitives().size(), 5u);  // straight, 2 tight, 2 gentle
  for (const MotionPrimitive& p : set.primitives()) {
    EXPECT_EQ(p.direction, Direction::kForward);
    EXPECT_LE(std::abs(p.heading_rate_1pm), 1.0 / radius + 1e-12);
    EXPECT_NEAR(p.heading_rate_1pm * p.length_m, p.heading_bins * set.bin_width_rad(), 1e-12);
    EXPECT_NEAR(p.length_m, set.step_length_m(), 1e-12);
    // Its end pose turns exactly that many bins.
    const Pose2 end = advance(Pose2{}, p.length_m, p.heading_rate_1pm, p.direction);
    EXPECT_NEAR(end.psi_rad, wrap_angle(p.heading_bins * set.bin_width_rad()), 1e-12);
  }
  // The tight turn is at exactly the radius, the step close to the target.
  EXPECT_NEAR(set.primitives()[1].heading_rate_1pm, 1.0 / radius, 1e-12);
  EXPECT_NEAR(set.step_length_m(), config.step_length_m, 0.5 * radius * set.bin_width_rad() + 1e-9);
}

TEST(MotionPrimitives, ReedsSheppAddsAsternTwins) {
  const MotionPrimitiveSet set(5.0, LatticeConfig{}, true);
  ASSERT_EQ(set.primitives().size(), 10u);
  int astern = 0;
  for (const auto& p : set.primitives()) astern += p.direction == Direction::kReverse;
  EXPECT_EQ(astern, 5);
  EXPECT_EQ(set.heading_rates().size(), 5u);
}

}  // namespace
}  // namespace tandem::usv
