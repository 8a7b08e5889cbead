#include "usv_node/map_fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::usv {
namespace {

std::vector<Eigen::Vector2d> square(double x, double y, double half) {
  return {{x - half, y - half}, {x + half, y - half}, {x + half, y + half}, {x - half, y + half}};
}

CloudInput block_cloud(double cx, double cy, double half_size, double view_x, double view_y) {
  CloudInput c;
  for (double x = cx - half_size; x <= cx + half_size; x += 0.2) {
    for (double y = cy - half_size; y <= cy + half_size; y += 0.2) c.points_m.emplace_back(x, y);
  }
  c.observed_region_m = square(view_x, view_y, 15.0);
  return c;
}

bool occupied_at(const ObstacleMap& map, double x, double y) {
  const auto& g = map.grid().geometry();
  return map.grid().occupied(g.cell_x(x), g.cell_y(y));
}

TEST(ObstacleMap, CloudPointsBecomeObstaclesAndTheDistanceFieldFollows) {
  ObstacleMap map(0, 100, 0, 50, MapConfig{});
  map.add_cloud(block_cloud(30, 20, 1.0, 30, 20));
  EXPECT_TRUE(occupied_at(map, 30, 20));
  EXPECT_FALSE(occupied_at(map, 35, 20));
  EXPECT_TRUE(map.update_distance_field());
  EXPECT_FALSE(map.update_distance_field());  // nothing changed since
  EXPECT_NEAR(map.distance_field().distance(35.0, 20.0), 4.0, 0.3);
}

TEST(ObstacleMap, AMovingObstacleClearsBehindItself) {
  ObstacleMap map(0, 100, 0, 50, MapConfig{});
  for (int i = 0; i < 5; ++i) map.add_cloud(block_cloud(30, 20, 1.0, 35, 20));
  ASSERT_TRUE(occupied_at(map, 30, 20));
  // The block moved 8 m; the UAV keeps seeing the whole region.
  int clouds = 0;
  while (occupied_at(map, 30, 20) && clouds < 20) {
    map.add_cloud(block_cloud(38, 20, 1.0, 35, 20));
    ++clouds;
  }
  EXPECT_FALSE(occupied_at(map, 30, 20));
  EXPECT_LE(clouds, 10);
  EXPECT_TRUE(occupied_at(map, 38, 20));
}

TEST(ObstacleMap, ScansMarkHitsAndClearAlongTheBeams) {
  ObstacleMap map(0, 100, 0, 50, MapConfig{});
  map.mutable_grid().set_occupied(map.grid().geometry().cell_x(15), map.grid().geometry().cell_y(10), true);
  ScanInput scan;
  scan.origin_m = Eigen::Vector2d(10, 10);
  scan.heading_rad = 0.0;
  scan.angle_min_rad = 0.0;
  scan.angle_increment_rad = 0.0;
  scan.range_max_m = 30.0;
  scan.ranges_m = {20.0f};  // one beam along +x, hitting at x = 30
  for (int i = 0; i < 8; ++i) map.add_scan(scan);
  EXPECT_TRUE(occupied_at(map, 30.01, 10.01));
  EXPECT_FALSE(occupied_at(map, 15, 10));  // the beam passed through: cleared
  scan.ranges_m = {std::numeric_limits<float>::infinity()};
  for (int i = 0; i < 12; ++i) map.add_scan(scan);
  EXPECT_FALSE(occupied_at(map, 30.01, 10.01));  // nothing there any more
}

TEST(ObstacleMap, TheAreaEdgeIsAnObstacle) {
  // The geofence (the default): everything outside the area counts as
  // occupied, so the distance inside is measured to the area's edge.
  ObstacleMap fenced(0, 100, 0, 50, MapConfig{});
  fenced.update_distance_field();
  EXPECT_NEAR(fenced.distance_field().distance(50, 3.0), 3.0, 0.3);
  EXPECT_NEAR(fenced.distance_field().distance(50, -2.0), 0.0, 1e-6);
  // Without it the grid extends 5 m beyond the area and only its edge counts.
  MapConfig open;
  open.geofence = false;
  ObstacleMap unfenced(0, 100, 0, 50, open);
  unfenced.update_distance_field();
  EXPECT_NEAR(unfenced.distance_field().distance(50, -4.0), 1.0, 0.2);
}

}  // namespace
}  // namespace tandem::usv
