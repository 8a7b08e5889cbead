#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::sim {
namespace {

Scenario paper() {
  return load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
}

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

}  // namespace
}  // namespace tandem::sim
