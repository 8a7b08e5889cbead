#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/obstacle_oracle.hpp"

namespace tandem::sim {
namespace {

Scenario paper() { return load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml"); }

SimulationConfig small_camera() {
  SimulationConfig c;
  c.camera.renderer.intrinsics = PinholeIntrinsics{160, 120, 125.0, 125.0, 79.5, 59.5};
  return c;
}

TEST(Simulation, StartsAtTheScenarioStartWithTheUavAbove) {
  const Scenario s = paper();
  const core::OtterModel model;
  Simulation sim(s, model, small_camera());
  EXPECT_EQ(sim.true_state()(0), s.start.x_m);
  EXPECT_EQ(sim.true_state()(1), s.start.y_m);
  EXPECT_NEAR(sim.uav().position_ned_m().z(), -30.0, 1e-9);
  EXPECT_GT(sim.clearance_m(), 1.0);
}

TEST(Simulation, TheUavFollowsTheUsvAheadUntilCommanded) {
  const core::OtterModel model;
  Simulation sim(paper(), model, small_camera());
  sim.command_thrust(core::HullControl(124.7, 0.0), 1e9);
  sim.advance(30.0);
  const auto& x = sim.true_state();
  const Eigen::Vector2d expected = x.head<2>() + 10.0 * Eigen::Vector2d(std::cos(x(2)), std::sin(x(2)));
  EXPECT_LT((sim.uav().position_ned_m().head<2>() - expected).norm(), 1.5);
  UavSetpointCommand hold;
  hold.position_ned_m = Eigen::Vector3d(0, 0, -40);
  sim.command_uav(hold);
  sim.advance(40.0);
  EXPECT_LT((sim.uav().position_ned_m() - hold.position_ned_m).norm(), 0.5);
}

TEST(Simulation, IsDeterministicInTheScenarioSeed) {
  const core::OtterModel model;
  Scenario s = paper();
  s.disturbances.wind.mean_speed_mps = 5.0;
  s.disturbances.wind.gust_stddev_mps = 1.0;
  auto run = [&](std::uint64_t seed) {
    s.seed = seed;
    Simulation sim(s, model, small_camera());
    sim.command_thrust(core::HullControl(120.0, 3.0), 1e9);
    sim.advance(10.0);
    return std::make_pair(sim.estimated_state(), sim.render_camera(3).rgb.clone());
  };
  const auto a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(cv::norm(a.second, b.second, cv::NORM_INF), 0.0);
  EXPECT_NE(a.first, c.first);
}

TEST(Simulation, NavigationEstimateIsNoisyButClose) {
  const core::OtterModel model;
  Simulation sim(paper(), model, small_camera());
  double sum_sq = 0.0;
  for (int i = 0; i < 200; ++i) {
    const auto e = sim.estimated_state();
    sum_sq += (e.head<2>() - sim.true_state().head<2>()).squaredNorm() / 2.0;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / 200), 0.02, 0.005);  // the configured 2 cm
}

TEST(Simulation, CollisionIsDetectedAgainstTheTrueObstacles) {
  const core::OtterModel model;
  Scenario s = paper();
  Obstacle wall;
  wall.footprint_m = box_footprint(Eigen::Vector2d(s.start.x_m + 8.0, s.start.y_m), 2, 20, 0.0);
  s.world.obstacles.push_back(wall);
  Simulation sim(s, model, small_camera());
  EXPECT_FALSE(sim.collided(1.0));
  sim.command_thrust(core::HullControl(124.7, 0.0), 1e9);  // straight on, into the wall
  bool hit = false;
  for (int i = 0; i < 100 && !hit; ++i) {
    sim.advance(0.1);
    hit = sim.collided(1.0);
  }
  EXPECT_TRUE(hit);
  EXPECT_NEAR(sim.true_state()(0), s.start.x_m + 8.0 - 1.0 - 1.0, 0.3);  // wall face minus radius
}

TEST(Simulation, ItsSensorsSeeAnObstacleOnlyOnceItHasAppeared) {
  const core::OtterModel model;
  Scenario s = paper();
  // A wall 6 m ahead of the bow (the start faces north), there from 10 s on.
  Obstacle wall;
  wall.footprint_m = box_footprint(Eigen::Vector2d(s.start.x_m + 6.0, s.start.y_m), 2, 4, 0.0);  // x 25..27
  wall.height_m = 3.0;
  wall.appears_at_s = 10.0;
  s.world.obstacles.push_back(wall);
  const int index = static_cast<int>(s.world.obstacles.size()) - 1;
  Simulation sim(s, model, small_camera());
  UavSetpointCommand above;  // the camera above the wall, settled there
  above.position_ned_m = Eigen::Vector3d(s.start.x_m + 6.0, s.start.y_m, -30.0);
  sim.command_uav(above);
  sim.advance(9.9);
  const double range_ahead_m = 25.0 - sim.scan().origin_x_m;  // from the sensor to the wall's face
  auto ahead = [&] {
    const RangeScanData scan = sim.scan();
    return scan.ranges_m[scan.ranges_m.size() / 2];  // the beam along the bow
  };
  auto label_at_wall = [&] {
    const RenderedFrame frame = sim.render_camera(1);
    const auto px = project_to_pixel(sim.camera_config().intrinsics, sim.T_world_camera(),
                                     Eigen::Vector3d(s.start.x_m + 6.0, s.start.y_m, -3.0));
    const int u = px ? static_cast<int>(std::lround(px->x())) : -1;
    const int v = px ? static_cast<int>(std::lround(px->y())) : -1;
    if (u < 0 || v < 0 || u >= frame.label.cols || v >= frame.label.rows) {
      ADD_FAILURE() << "the wall is not in the camera's view";
      return std::uint8_t{255};
    }
    return frame.label.at<std::uint8_t>(v, u);
  };
  auto truth_has_wall = [&] {  // the ground-truth cloud of the camera's view
    const auto region =
        camera_footprint(sim.camera_config().intrinsics, sim.T_world_camera(), sim.camera_config().max_range_m);
    const OracleCloud cloud = oracle_cloud(sim.snapshot(), region, 0.25);
    EXPECT_FALSE(cloud.points_m.empty());  // the paper's blocks nearby
    return std::count(cloud.cluster_ids.begin(), cloud.cluster_ids.end(), static_cast<std::uint32_t>(index)) > 0;
  };
  // Before: the beam reaches past (the paper's first block, 15 m on), the
  // camera sees water, the clearance is to the other obstacles.
  EXPECT_GT(ahead(), range_ahead_m + 5.0);
  EXPECT_EQ(label_at_wall(), kLabelWater);
  EXPECT_FALSE(truth_has_wall());
  EXPECT_GT(sim.clearance_m(), 8.0);
  EXPECT_EQ(sim.snapshot().obstacle_at(Eigen::Vector2d(s.start.x_m + 6.0, s.start.y_m)), -1);
  sim.advance(0.1);  // t = 10 s (to rounding): it is there
  EXPECT_NEAR(ahead(), range_ahead_m, 0.1);
  EXPECT_EQ(label_at_wall(), kLabelObstacle);
  EXPECT_TRUE(truth_has_wall());
  EXPECT_NEAR(sim.clearance_m(), 5.0, 0.05);
  EXPECT_EQ(sim.snapshot().obstacle_at(Eigen::Vector2d(s.start.x_m + 6.0, s.start.y_m)), index);
}

}  // namespace
}  // namespace tandem::sim
