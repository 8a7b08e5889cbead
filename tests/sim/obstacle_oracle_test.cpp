#include "sim/obstacle_oracle.hpp"

#include <gtest/gtest.h>

namespace tandem::sim {
namespace {

TEST(ObstacleOracle, NadirFootprintIsTheImageOnTheWater) {
  PinholeIntrinsics k;  // 640 x 480, f = 500
  const auto pose = nadir_camera_pose(Eigen::Vector3d(50, 20, -30), 0.0);
  const auto fp = camera_footprint(k, pose, 500.0);
  ASSERT_EQ(fp.size(), 4u);
  Eigen::AlignedBox2d box;
  for (const auto& p : fp) box.extend(p);
  // 30 m up, 640 px at f = 500: 38.3 m across; 480 px: 28.7 m.
  EXPECT_NEAR(box.sizes().maxCoeff(), 30.0 * 639.0 / 500.0, 0.05);
  EXPECT_NEAR(box.sizes().minCoeff(), 30.0 * 479.0 / 500.0, 0.05);
  EXPECT_NEAR(box.center().x(), 50.0, 1e-6);
  EXPECT_NEAR(box.center().y(), 20.0, 1e-6);
}

TEST(ObstacleOracle, SamplesOnlyTheObstaclesInView) {
  World w;
  Obstacle seen, unseen;
  seen.footprint_m = box_footprint(Eigen::Vector2d(50, 20), 4, 2, 0.0);
  seen.height_m = 3.0;
  unseen.footprint_m = box_footprint(Eigen::Vector2d(150, 20), 4, 2, 0.0);
  w.obstacles = {seen, unseen};
  const auto fp = camera_footprint(PinholeIntrinsics{}, nadir_camera_pose(Eigen::Vector3d(50, 20, -30), 0.0), 500);
  const auto cloud = oracle_cloud(w.at(0.0), fp, 0.25);
  EXPECT_NEAR(static_cast<double>(cloud.points_m.size()), 4 * 2 / (0.25 * 0.25), 20.0);
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    EXPECT_EQ(cloud.cluster_ids[i], 0u);
    EXPECT_FLOAT_EQ(cloud.points_m[i].z(), -3.0f);
  }
  EXPECT_EQ(cloud.observed_region_m.size(), 4u);
}

}  // namespace
}  // namespace tandem::sim
