#include "sim/uav_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::sim {
namespace {

TEST(UavPlant, FliesToItsSetpointWithinItsLimits) {
  UavPlantConfig config;
  config.sway_stddev_rad = 0.0;
  UavPlant uav(config, 1);
  UavSetpointCommand sp;
  sp.position_ned_m = Eigen::Vector3d(100, 0, -30);
  uav.set_setpoint(sp);
  double max_speed = 0.0;
  for (int i = 0; i < 400; ++i) {
    uav.advance(0.1);
    max_speed = std::max(max_speed, uav.velocity_ned_mps().head<2>().norm());
  }
  EXPECT_LT((uav.position_ned_m() - sp.position_ned_m).norm(), 0.5);
  EXPECT_LE(max_speed, config.max_horizontal_speed_mps + 1e-6);
  EXPECT_GT(max_speed, 0.9 * config.max_horizontal_speed_mps);
}

TEST(UavPlant, TiltsToAccelerateAndSwaysWhenDisturbed) {
  UavPlantConfig calm;
  calm.sway_stddev_rad = 0.0;
  UavPlant uav(calm, 1);
  UavSetpointCommand sp;
  sp.position_ned_m = Eigen::Vector3d(50, 0, -30);
  uav.set_setpoint(sp);
  uav.advance(0.5);
  // Accelerating north: the nose pitches down (negative pitch in FRD).
  const Eigen::Vector3d forward = uav.attitude() * Eigen::Vector3d::UnitX();
  EXPECT_GT(forward.z(), 0.05);

  UavPlantConfig gusty;
  UavPlant hovering(gusty, 7);
  double max_tilt = 0.0;
  for (int i = 0; i < 100; ++i) {
    hovering.advance(0.1);
    const Eigen::Vector3d down = hovering.attitude() * Eigen::Vector3d::UnitZ();
    max_tilt = std::max(max_tilt, std::acos(std::clamp(down.z(), -1.0, 1.0)));
  }
  EXPECT_GT(max_tilt, 0.005);  // never perfectly nadir
  EXPECT_LT(max_tilt, 0.2);
  UavPlant again(gusty, 7);
  for (int i = 0; i < 100; ++i) again.advance(0.1);
  EXPECT_TRUE(again.attitude().isApprox(hovering.attitude()));
}

TEST(UavPlant, DownwardCameraLooksDownWithImageTopForward) {
  const Eigen::Isometry3d mount = downward_camera_mount();
  EXPECT_TRUE((mount.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((mount.linear() * -Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(mount.linear().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace tandem::sim
