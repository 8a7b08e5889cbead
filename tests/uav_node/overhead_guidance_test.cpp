#include "uav_node/overhead_guidance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tandem::uav {
namespace {

TEST(OverheadGuidance, FliesAheadOfTheVesselAtAltitude) {
  OverheadGuidanceConfig config;
  config.altitude_m = 25.0;
  config.lead_distance_m = 8.0;
  const auto target = overhead_target(config, Eigen::Vector2d(10.0, 5.0), M_PI / 2, Eigen::Vector2d(0.0, 1.6));
  EXPECT_NEAR(target.position_ned_m.x(), 10.0, 1e-12);
  EXPECT_NEAR(target.position_ned_m.y(), 13.0, 1e-12);   // heading east: 8 m further east
  EXPECT_NEAR(target.position_ned_m.z(), -25.0, 1e-12);  // NED: up is negative
  EXPECT_NEAR(target.velocity_ff_ned_mps.y(), 1.6, 1e-12);
  EXPECT_NEAR(target.yaw_rad, M_PI / 2, 1e-12);
}

TEST(OverheadGuidance, WithAPlanFliesAlongItRoundTheBend) {
  OverheadGuidanceConfig config;
  config.altitude_m = 30.0;
  config.lead_distance_m = 10.0;
  // North 20 m, then east 20 m; the vessel 4 m before the corner, heading north.
  std::vector<Eigen::Vector2d> plan;
  for (int i = 0; i <= 20; ++i) plan.emplace_back(i, 0.0);
  for (int i = 1; i <= 20; ++i) plan.emplace_back(20.0, i);
  const auto t = corridor_target(config, plan, Eigen::Vector2d(16.0, 0.3), Eigen::Vector2d(1.5, 0.0));
  EXPECT_NEAR(t.position_ned_m.x(), 20.0, 1e-9);  // round the corner: 6 m along the east leg
  EXPECT_NEAR(t.position_ned_m.y(), 6.0, 1e-9);
  EXPECT_NEAR(t.position_ned_m.z(), -30.0, 1e-12);
  EXPECT_NEAR(t.yaw_rad, M_PI / 2, 1e-9);                // looking along the plan there
  EXPECT_NEAR(t.velocity_ff_ned_mps.norm(), 0.0, 1e-9);  // the vessel's speed along that leg (east): 0
  // Heading guidance would have put it 10 m north of the vessel, off the plan.
  const auto h = overhead_target(config, Eigen::Vector2d(16.0, 0.3), 0.0, Eigen::Vector2d(1.5, 0.0));
  EXPECT_NEAR(h.position_ned_m.x(), 26.0, 1e-9);
  // Near the end it holds over the goal.
  const auto e = corridor_target(config, plan, Eigen::Vector2d(20.0, 15.0), Eigen::Vector2d(0.0, 1.5));
  EXPECT_NEAR(e.position_ned_m.y(), 20.0, 1e-9);
  EXPECT_NEAR(e.velocity_ff_ned_mps.norm(), 0.0, 1e-9);
}

// With a yaw offset the UAV flies the same point turned on its vertical
// axis: at 90 deg the camera's image width (its x, the UAV's starboard at
// yaw 0) lies along the course.
TEST(OverheadGuidance, TheYawOffsetTurnsTheUavNotItsPoint) {
  OverheadGuidanceConfig config;
  config.yaw_offset_rad = M_PI / 2;
  const auto ahead = overhead_target(config, Eigen::Vector2d(10.0, 5.0), 0.0, Eigen::Vector2d(1.6, 0.0));
  EXPECT_NEAR(ahead.position_ned_m.x(), 20.0, 1e-12);
  EXPECT_NEAR(ahead.yaw_rad, M_PI / 2, 1e-12);
  std::vector<Eigen::Vector2d> plan = {{0.0, 0.0}, {0.0, -40.0}};  // westwards
  const auto along = corridor_target(config, plan, Eigen::Vector2d(0.0, -5.0), Eigen::Vector2d(0.0, -1.5));
  EXPECT_NEAR(along.position_ned_m.y(), -15.0, 1e-9);
  EXPECT_NEAR(along.yaw_rad, 0.0, 1e-9);  // course -90 deg, plus 90
  config.yaw_offset_rad = M_PI;
  EXPECT_NEAR(std::abs(overhead_target(config, Eigen::Vector2d(0.0, 0.0), 0.5, Eigen::Vector2d::Zero()).yaw_rad),
              M_PI - 0.5, 1e-12);  // wrapped into [-pi, pi]
}

}  // namespace
}  // namespace tandem::uav
