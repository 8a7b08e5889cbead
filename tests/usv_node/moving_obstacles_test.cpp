// What moves stays out of the static map: the vessels of crossing_vessels,
// seen from above every 0.5 s, are tracked as moving and leave no trail of
// occupied cells behind them; their footprints (swept ahead) are kept out of
// in the distance field instead; the beacon, which stands still, is mapped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "sim/obstacle_oracle.hpp"
#include "sim/scenario.hpp"
#include "usv_node/planning_worker.hpp"

namespace tandem::usv {
namespace {

constexpr double kFramePeriodS = 0.5;
constexpr double kDurationS = 20.0;
constexpr std::uint64_t kEpochNs = 1'700'000'000'000'000'000ull;

// The oracle's cloud of `world` at t_s inside `region`, with its cluster ids.
CloudInput oracle_cloud_at(const sim::World& world, const std::vector<Eigen::Vector2d>& region, double t_s) {
  const sim::OracleCloud oracle = sim::oracle_cloud(world.at(t_s), region, 0.25);
  CloudInput cloud;
  for (std::size_t i = 0; i < oracle.points_m.size(); ++i) {
    cloud.points_m.emplace_back(oracle.points_m[i].x(), oracle.points_m[i].y());
    cloud.cluster_ids.push_back(oracle.cluster_ids[i]);
  }
  cloud.observed_region_m = region;
  cloud.stamp_ns = kEpochNs + static_cast<std::uint64_t>(std::llround(t_s * 1e9));
  return cloud;
}

// crossing_vessels, and a worker's configuration for its area, unoptimised.
sim::Scenario crossing_vessels() {
  return sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/crossing_vessels.yaml");
}

PlanningWorkerConfig worker_config_for(const sim::Scenario& scenario) {
  const auto& a = scenario.world.area;
  PlanningWorkerConfig c;
  c.area = {a.x_min_m, a.x_max_m, a.y_min_m, a.y_max_m};
  c.optimise = false;
  return c;
}

struct Flight {
  sim::Scenario scenario;
  std::unique_ptr<PlanningWorker> worker;
};

// Clouds of every true obstacle over the whole area, with their cluster
// ids, every 0.5 s for 20 s; the vessel far from the traffic.
Flight fly(bool track_moving, bool predict = true) {
  static const core::OtterModel model;
  Flight run{sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/crossing_vessels.yaml"), nullptr};
  const auto& a = run.scenario.world.area;
  PlanningWorkerConfig c;
  c.area = {a.x_min_m, a.x_max_m, a.y_min_m, a.y_max_m};
  c.optimise = false;
  c.moving.enabled = track_moving;
  c.moving.keep_apart = track_moving;
  c.moving.predict = predict;
  run.worker = PlanningWorker::synchronous(c, model);
  run.worker->update_vessel({15.0, 50.0, 0.0}, 0.0);
  const std::vector<Eigen::Vector2d> region{
      {a.x_min_m, a.y_min_m}, {a.x_max_m, a.y_min_m}, {a.x_max_m, a.y_max_m}, {a.x_min_m, a.y_max_m}};
  for (double t = 0.0; t <= kDurationS + 1e-9; t += kFramePeriodS) {
    run.worker->add_cloud(oracle_cloud_at(run.scenario.world, region, t));
    run.worker->step();
  }
  return run;
}

// Occupied cells of the static grid where `name`'s centre was in the last
// few seconds, outside the footprint it has now: its wake of cells.
int trail_cells(const Flight& run, const std::string& name) {
  const core::OccupancyGrid& grid = run.worker->map().grid();
  const core::GridGeometry& g = grid.geometry();
  const sim::WorldSnapshot now = run.scenario.world.at(kDurationS);
  int occupied = 0;
  for (const auto& prism : now.prisms()) {
    if (run.scenario.world.obstacles[static_cast<std::size_t>(prism.obstacle)].name != name) continue;
    for (double t = kDurationS - 8.0; t <= kDurationS - 1.0; t += 0.25) {
      const sim::WorldSnapshot then = run.scenario.world.at(t);
      for (const auto& p : then.prisms()) {
        if (p.obstacle != prism.obstacle) continue;
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        for (const auto& v : p.vertices_m) centre += v / static_cast<double>(p.vertices_m.size());
        if (sim::point_in_polygon(prism.vertices_m, centre) ||
            sim::distance_to_polygon(prism.vertices_m, centre) < 1.0) {
          continue;  // still under the vessel
        }
        occupied += grid.occupied(g.cell_x(centre.x()), g.cell_y(centre.y())) ? 1 : 0;
      }
    }
  }
  return occupied;
}

TEST(MovingObstacles, AVesselCrossingLeavesNoTrailInTheStaticMap) {
  const Flight tracked = fly(true);
  const Flight burnt = fly(false);
  for (const char* vessel : {"ferry", "fishing_boat", "tug"}) {
    SCOPED_TRACE(vessel);
    std::printf("%-12s wake cells occupied: %d burnt in, %d tracked\n", vessel, trail_cells(burnt, vessel),
                trail_cells(tracked, vessel));
    EXPECT_GT(trail_cells(burnt, vessel), 3) << "without tracking the vessel's track is burnt in";
    EXPECT_EQ(trail_cells(tracked, vessel), 0);
  }
  // The beacon stands still: mapped either way.
  const core::OccupancyGrid& grid = tracked.worker->map().grid();
  const core::GridGeometry& g = grid.geometry();
  EXPECT_TRUE(grid.occupied(g.cell_x(90.0), g.cell_y(46.0)));
}

// The vessels are moving tracks at their speeds. Predicted (the default),
// they go to the planner as its traffic, each where it is, and the distance
// field holds only what stands still; without the prediction their
// footprints are kept out of in the distance field instead.
TEST(MovingObstacles, TheVesselsAreMovingTracksAndThePlannersTrafficOrKeptOutInTheMap) {
  const Flight predicted = fly(true);
  const Flight run = fly(true, /*predict=*/false);
  PlanGoal goal;
  goal.pose = {175.0, 50.0, 0.0};
  predicted.worker->set_goal(1, goal);
  predicted.worker->step();
  const std::optional<PlanUpdate> plan = predicted.worker->take_plan();
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->vessels.size(), 3u);
  const TrackSnapshot snapshot = run.worker->tracks();
  ASSERT_GT(snapshot.version, 0u);
  const WorkerStats stats = run.worker->stats();
  EXPECT_EQ(stats.moving_tracks, 3u);
  EXPECT_GT(stats.moving_points, 0u);
  const sim::WorldSnapshot now = run.scenario.world.at(kDurationS);
  for (const auto& prism : now.prisms()) {
    const sim::Obstacle& o = run.scenario.world.obstacles[static_cast<std::size_t>(prism.obstacle)];
    SCOPED_TRACE(o.name);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& v : prism.vertices_m) centre += v / static_cast<double>(prism.vertices_m.size());
    // A confirmed track on it, moving exactly when the obstacle moves, at its speed.
    const tracking::Track* on = nullptr;
    for (const auto& t : snapshot.tracks) {
      if (t.confirmed && (t.position_m - centre).norm() < 2.0) on = &t;
    }
    ASSERT_NE(on, nullptr);
    EXPECT_EQ(on->moving, o.moving());
    if (o.moving()) {
      EXPECT_NEAR(on->speed_mps(), o.speed_mps, 0.3);
    }
    // Kept out of in the distance field where it is (its centre), moving or not.
    EXPECT_LT(run.worker->map().distance_field().distance(centre.x(), centre.y()), 0.5);
    // Predicted, a vessel is the planner's, where it is; the beacon the map's.
    const double in_map = predicted.worker->map().distance_field().distance(centre.x(), centre.y());
    if (o.moving()) {
      EXPECT_GT(in_map, 0.5);
      double nearest = std::numeric_limits<double>::infinity();
      for (const PredictedVessel& v : plan->vessels) nearest = std::min(nearest, (v.position_m - centre).norm());
      EXPECT_LT(nearest, 2.0);
    } else {
      EXPECT_LT(in_map, 0.5);
    }
  }
}

// A camera that follows the ferry closely (its box and 3 m around it):
// the cells it leaves are soon out of view, so what it mapped before the
// tracker flagged it moving stays, unless the flag frees it.
int trail_behind_a_followed_ferry(double forget_history_s) {
  static const core::OtterModel model;
  const sim::Scenario scenario = crossing_vessels();
  PlanningWorkerConfig c = worker_config_for(scenario);
  c.moving.forget_history_s = forget_history_s;
  // The flag as late as for a vessel entering the view a sliver at a time
  // (9 s for the ferry in crossing_vessels): its first positions have left
  // the camera's view by then.
  c.moving.tracker.moving_evidence_s = 8.0;
  c.moving.tracker.moving_evidence_window_s = 10.0;
  auto worker = PlanningWorker::synchronous(c, model);
  worker->update_vessel({15.0, 50.0, 0.0}, 0.0);
  int ferry = -1;
  for (std::size_t i = 0; i < scenario.world.obstacles.size(); ++i) {
    if (scenario.world.obstacles[i].name == "ferry") ferry = static_cast<int>(i);
  }
  EXPECT_GE(ferry, 0);
  const auto ferry_prism = [&](double t) {
    const sim::WorldSnapshot snapshot = scenario.world.at(t);
    for (const auto& p : snapshot.prisms()) {
      if (p.obstacle == ferry) return p.vertices_m;
    }
    return std::vector<Eigen::Vector2d>{};
  };
  const auto centre_of = [](const std::vector<Eigen::Vector2d>& poly) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& v : poly) centre += v / static_cast<double>(poly.size());
    return centre;
  };
  for (double t = 0.0; t <= kDurationS + 1e-9; t += kFramePeriodS) {
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto& v : ferry_prism(t)) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    lo -= Eigen::Vector2d(3.0, 3.0);
    hi += Eigen::Vector2d(3.0, 3.0);
    const std::vector<Eigen::Vector2d> region{{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
    worker->add_cloud(oracle_cloud_at(scenario.world, region, t));
    worker->step();
  }
  EXPECT_GE(worker->stats().moving_tracks, 1u);
  const core::OccupancyGrid& grid = worker->map().grid();
  const core::GridGeometry& g = grid.geometry();
  const std::vector<Eigen::Vector2d> now = ferry_prism(kDurationS);
  int occupied = 0;
  for (double t = 0.0; t <= kDurationS - 1.0; t += 0.25) {
    const Eigen::Vector2d centre = centre_of(ferry_prism(t));
    if (sim::point_in_polygon(now, centre) || sim::distance_to_polygon(now, centre) < 1.0) continue;
    occupied += grid.occupied(g.cell_x(centre.x()), g.cell_y(centre.y())) ? 1 : 0;
  }
  return occupied;
}

TEST(MovingObstacles, WhatAVesselLeftBeforeItWasFlaggedMovingIsFreed) {
  const int forgotten = trail_behind_a_followed_ferry(15.0);
  const int kept = trail_behind_a_followed_ferry(0.0);
  std::printf("cells on the ferry's track occupied: %d without freeing, %d with\n", kept, forgotten);
  EXPECT_GT(kept, 3) << "the camera left the ferry's first positions mapped";
  EXPECT_EQ(forgotten, 0);
}

// A failed attempt does not end the watch for vessels: the plan kept after
// it is still checked against each frame's tracks, and a vessel on it
// brings another attempt (from closer, the next may get round it). Here
// every search runs out of its time budget; only the first plan, the
// direct curve made before any vessel was tracked, needs none.
TEST(MovingObstacles, AVesselOnThePathIsPlannedForAgainAfterAFailedAttempt) {
  static const core::OtterModel model;
  const sim::Scenario scenario = crossing_vessels();
  const auto& a = scenario.world.area;
  PlanningWorkerConfig c = worker_config_for(scenario);
  c.planner.time_budget_s = 1e-4;
  auto worker = PlanningWorker::synchronous(c, model);
  worker->update_vessel({15.0, 50.0, 0.0}, 1.9);
  PlanGoal goal;
  goal.pose = {175.0, 50.0, 0.0};
  goal.heading_free = true;
  worker->set_goal(1, goal);
  const std::vector<Eigen::Vector2d> region{
      {a.x_min_m, a.y_min_m}, {a.x_max_m, a.y_min_m}, {a.x_max_m, a.y_max_m}, {a.x_min_m, a.y_max_m}};
  int plans = 0, failed_for_a_vessel = 0;
  for (double t = 0.0; t <= 15.0 + 1e-9; t += kFramePeriodS) {
    worker->add_cloud(oracle_cloud_at(scenario.world, region, t));
    worker->step();
    while (auto update = worker->take_plan()) {
      if (update->result.ok()) ++plans;
      if (!update->result.ok() && update->trigger == "vessel on path") ++failed_for_a_vessel;
    }
  }
  std::printf("%d plans, %d failed attempts for a vessel on the path\n", plans, failed_for_a_vessel);
  EXPECT_EQ(plans, 1);
  EXPECT_GE(failed_for_a_vessel, 3) << "after the first failure the vessels on the kept plan were no longer checked";
}

// Bad input for the tracker is counted by reason (usv_node's NodeStatus
// carries the counts): every reason from the start, at zero; a cluster
// longer than any vessel; a cloud older than the one before.
TEST(MovingObstacles, TheTrackersRefusalsAreCountedByReason) {
  static const core::OtterModel model;
  PlanningWorkerConfig c;
  c.area = {0.0, 200.0, 0.0, 100.0};
  c.optimise = false;
  auto worker = PlanningWorker::synchronous(c, model);
  worker->update_vessel({15.0, 50.0, 0.0}, 0.0);
  WorkerStats stats = worker->stats();
  EXPECT_EQ(stats.measurements_refused.size(), tracking::MeasurementExtractor::rejection_reasons().size());
  EXPECT_EQ(stats.tracker_refused.size(), tracking::MultiTargetTracker::rejection_reasons().size());
  for (const auto& [why, n] : stats.measurements_refused) EXPECT_EQ(n, 0u) << why;
  for (const auto& [why, n] : stats.tracker_refused) EXPECT_EQ(n, 0u) << why;

  const std::vector<Eigen::Vector2d> region{{0.0, 0.0}, {500.0, 0.0}, {500.0, 100.0}, {0.0, 100.0}};
  auto cloud_at = [&region](std::uint64_t stamp_ns, double length_m) {
    CloudInput cloud;
    for (double x = 10.0; x <= 10.0 + length_m; x += 0.25) {
      cloud.points_m.emplace_back(x, 50.0);
      cloud.cluster_ids.push_back(1);
    }
    cloud.observed_region_m = region;
    cloud.stamp_ns = stamp_ns;
    return cloud;
  };
  worker->add_cloud(cloud_at(kEpochNs + 2'000'000'000ull, 450.0));  // no vessel is 450 m long
  worker->step();
  worker->add_cloud(cloud_at(kEpochNs + 1'000'000'000ull, 8.0));  // older than the last
  worker->step();
  stats = worker->stats();
  EXPECT_EQ(stats.measurements_refused.at("cluster_too_large"), 1u);
  EXPECT_EQ(stats.tracker_refused.at("out_of_order_time"), 1u);
  EXPECT_EQ(stats.tracks, 0u);
}

}  // namespace
}  // namespace tandem::usv
