#include "uav_node/overhead_guidance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::uav {
namespace {

TEST(OverheadGuidance, FliesAheadOfTheVesselAtAltitude) {
  OverheadGuidanceConfig config;
  config.altitude_m = 25.0;
  config.lead_distance_m = 8.0;
  const auto target = overhead_target(config, Eigen::Vector2d(10.0, 5.0), M_PI / 2,
                                      Eigen::Vector2d(0.0, 1.6));
  EXPECT_NEAR(target.position_ned_m.x(), 10.0, 1e-12);
  EXPECT_NEAR(target.position_ned_m.y(), 13.0, 1e-12);  // heading east: 8 m further east
  EXPECT_NEAR(target.position_ned_m.z(), -25.0, 1e-12);  // NED: up is negative
  EXPECT_NEAR(target.velocity_ff_ned_mps.y(), 1.6, 1e-12);
  EXPECT_NEAR(target.yaw_rad, M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace tandem::uav
