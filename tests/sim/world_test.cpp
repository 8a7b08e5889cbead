#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::sim {
namespace {

World one_block() {
  World w;
  Obstacle o;
  o.footprint_m = box_footprint(Eigen::Vector2d(10, 0), 4, 2, 0.0);  // x 8..12, y -1..1
  o.height_m = 3.0;
  w.obstacles.push_back(o);
  return w;
}

TEST(World, RayHitsTheWallFacingIt) {
  const auto snap = one_block().at(0.0);
  const auto hit = snap.raycast_obstacles(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0), 50);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 8.0, 1e-9);
  EXPECT_EQ(hit->obstacle, 0);
  EXPECT_FALSE(hit->top);
  EXPECT_NEAR(hit->normal.x(), -1.0, 1e-9);
}

TEST(World, RayAboveTheBlockMissesAndADownwardRayHitsTopOrWater) {
  const auto snap = one_block().at(0.0);
  EXPECT_FALSE(snap.raycast_obstacles(Eigen::Vector3d(0, 0, -3.5), Eigen::Vector3d(1, 0, 0), 50));
  const auto top = snap.raycast(Eigen::Vector3d(10, 0, -30), Eigen::Vector3d(0, 0, 1), 100);
  ASSERT_TRUE(top);
  EXPECT_TRUE(top->top);
  EXPECT_NEAR(top->distance_m, 27.0, 1e-9);
  const auto water = snap.raycast(Eigen::Vector3d(20, 0, -30), Eigen::Vector3d(0, 0, 1), 100);
  ASSERT_TRUE(water);
  EXPECT_EQ(water->obstacle, -1);
  EXPECT_NEAR(water->distance_m, 30.0, 1e-9);
  // A slanted ray that passes the top edge and meets the wall below it.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, 0.1).normalized();
  const auto wall = snap.raycast(Eigen::Vector3d(0, 0, -2), d, 100);
  ASSERT_TRUE(wall);
  EXPECT_EQ(wall->obstacle, 0);
  EXPECT_NEAR(wall->point_m.x(), 8.0, 1e-9);
}

TEST(World, DistanceAndInsideQueries) {
  const auto snap = one_block().at(0.0);
  EXPECT_EQ(snap.obstacle_at(Eigen::Vector2d(10, 0.5)), 0);
  EXPECT_EQ(snap.obstacle_at(Eigen::Vector2d(13, 0)), -1);
  EXPECT_NEAR(snap.distance_to_obstacles(Eigen::Vector2d(15, 0)), 3.0, 1e-9);
  EXPECT_NEAR(snap.distance_to_obstacles(Eigen::Vector2d(10, 0)), 0.0, 1e-12);
}

TEST(World, BoatsMoveAlongTheirPathAndTurnWithIt) {
  World w;
  Obstacle boat;
  boat.kind = ObstacleKind::kBoat;
  boat.path_m = {Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(10, 10)};
  boat.footprint_m = box_footprint(boat.path_m[0], 4, 2, 0.0);
  boat.speed_mps = 2.0;
  boat.loop = false;
  w.obstacles.push_back(boat);
  const auto at2 = w.at(2.0);  // 4 m along the first leg
  EXPECT_EQ(at2.obstacle_at(Eigen::Vector2d(4, 0)), 0);
  EXPECT_EQ(at2.obstacle_at(Eigen::Vector2d(0, 0)), -1);
  EXPECT_NEAR(at2.prisms()[0].velocity_mps.x(), 2.0, 1e-9);
  const auto at7 = w.at(7.0);  // 14 m: 4 m up the second leg, turned north->east
  EXPECT_EQ(at7.obstacle_at(Eigen::Vector2d(10, 4)), 0);
  EXPECT_EQ(at7.obstacle_at(Eigen::Vector2d(11.5, 4)), -1);  // now 2 m wide across x
  EXPECT_EQ(at7.obstacle_at(Eigen::Vector2d(10, 5.8)), 0);   // and 4 m long along y
  const auto end = w.at(100.0);                              // stops at the last waypoint
  EXPECT_EQ(end.obstacle_at(Eigen::Vector2d(10, 10)), 0);
  EXPECT_NEAR(end.prisms()[0].velocity_mps.norm(), 0.0, 1e-12);
}

TEST(World, AnObstacleIsInTheSnapshotOnlyWhileItIsPresent) {
  World w = one_block();
  w.obstacles[0].appears_at_s = 5.0;
  w.obstacles[0].disappears_at_s = 10.0;
  const Eigen::Vector3d origin(0, 0, -1), east(1, 0, 0);
  for (double t : {0.0, 4.99, 10.0 - 1e-12, 10.0, 30.0}) {  // to rounding, 10 s is 10 s
    SCOPED_TRACE(t);
    const auto snap = w.at(t);
    EXPECT_TRUE(snap.prisms().empty());
    EXPECT_FALSE(snap.raycast_obstacles(origin, east, 50));
    EXPECT_EQ(snap.obstacle_at(Eigen::Vector2d(10, 0.5)), -1);
    EXPECT_TRUE(std::isinf(snap.distance_to_obstacles(Eigen::Vector2d(15, 0))));
    // A downward ray onto the block's top meets the water instead.
    const auto down = snap.raycast(Eigen::Vector3d(10, 0, -30), Eigen::Vector3d(0, 0, 1), 100);
    ASSERT_TRUE(down);
    EXPECT_EQ(down->obstacle, -1);
    EXPECT_NEAR(down->distance_m, 30.0, 1e-9);
  }
  for (double t : {5.0 - 1e-12, 5.0, 7.5, 9.99}) {
    SCOPED_TRACE(t);
    const auto snap = w.at(t);
    const auto hit = snap.raycast_obstacles(origin, east, 50);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->distance_m, 8.0, 1e-9);
    EXPECT_EQ(snap.obstacle_at(Eigen::Vector2d(10, 0.5)), 0);
    EXPECT_NEAR(snap.distance_to_obstacles(Eigen::Vector2d(15, 0)), 3.0, 1e-9);
  }
  EXPECT_FALSE(w.obstacles[0].always_present());
  EXPECT_TRUE(one_block().obstacles[0].always_present());
  EXPECT_TRUE(one_block().obstacles[0].present_at(-1.0));  // the default: there at every time
}

TEST(World, ObstaclesKeepTheirIndexWhenAnEarlierOneIsAbsent) {
  World w = one_block();
  w.obstacles[0].appears_at_s = 20.0;
  Obstacle far;
  far.footprint_m = box_footprint(Eigen::Vector2d(30, 0), 2, 2, 0.0);  // x 29..31
  w.obstacles.push_back(far);
  const auto before = w.at(0.0);
  ASSERT_EQ(before.prisms().size(), 1u);
  EXPECT_EQ(before.prisms()[0].obstacle, 1);
  const auto hit = before.raycast_obstacles(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0), 50);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->obstacle, 1);  // behind the absent block, and still named by its index
  EXPECT_NEAR(hit->distance_m, 29.0, 1e-9);
  EXPECT_EQ(before.obstacle_at(Eigen::Vector2d(30, 0)), 1);
  const auto after = w.at(20.0);
  ASSERT_EQ(after.prisms().size(), 2u);
  EXPECT_EQ(after.obstacle_at(Eigen::Vector2d(10, 0)), 0);
  EXPECT_EQ(after.raycast_obstacles(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0), 50)->obstacle, 0);
}

TEST(World, ABoatThatAppearsLaterSetsOffWhenItAppears) {
  World w;
  Obstacle boat;
  boat.kind = ObstacleKind::kBoat;
  boat.path_m = {Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 0)};
  boat.footprint_m = box_footprint(boat.path_m[0], 4, 2, 0.0);
  boat.speed_mps = 2.0;
  boat.loop = false;
  boat.appears_at_s = 10.0;
  w.obstacles.push_back(boat);
  EXPECT_TRUE(w.at(9.0).prisms().empty());
  EXPECT_EQ(w.at(10.0).obstacle_at(Eigen::Vector2d(0, 0)), 0);  // at path_m[0]
  const auto later = w.at(13.0);                                // 6 m along
  EXPECT_EQ(later.obstacle_at(Eigen::Vector2d(6, 0)), 0);
  EXPECT_EQ(later.obstacle_at(Eigen::Vector2d(0, 0)), -1);
}

}  // namespace
}  // namespace tandem::sim
