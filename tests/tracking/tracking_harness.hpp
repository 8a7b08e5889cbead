// Scenario runs for the tracker, in process: the simulator's World, a
// camera footprint that moves the way the UAV's does over a USV sailing its
// route (sim_node's follow mode: 30 m up, 10 m ahead of the USV, turned with
// its heading, the camera looking straight down), the true obstacles inside
// it as oracle clouds (sim::oracle_cloud, cluster id = obstacle index) at
// 2 Hz, optionally the USV's range scans, and the tracks scored against the
// truth (TrackScorer). Shared by tests/tracking and bench/tracking.
//
// The scenes other than crossing_vessels are built here, in code (not under
// config/scenarios/, whose files the dataset tools also render).
#pragma once

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "shared/tracking/gospa.hpp"
#include "shared/tracking/measurements.hpp"
#include "shared/tracking/polygon.hpp"
#include "shared/tracking/tracker.hpp"
#include "sim/camera_renderer.hpp"
#include "sim/obstacle_oracle.hpp"
#include "sim/range_sensor.hpp"
#include "sim/scenario.hpp"

#ifndef TANDEM_SOURCE_DIR
#error "TANDEM_SOURCE_DIR must name the source tree"
#endif

namespace tandem::tracking::harness {

// The USV sailing straight from start to goal at a constant speed (then
// holding there), and the UAV's camera over it.
struct Carrier {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
  double speed_mps = 1.9;                // usv_node's default cruise speed
  double heading_rad = 0.0;              // when start == goal
  double altitude_m = 30.0;              // sim_node's follow_altitude_m
  double lead_m = 10.0;                  // sim_node's follow_lead_distance_m
  core::PinholeIntrinsics intrinsics{};  // sim_node's camera (640 x 480, f = 500 px)
  double max_range_m = 500.0;

  double heading() const {
    const Eigen::Vector2d d = goal_m - start_m;
    return d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : heading_rad;
  }
  Eigen::Vector2d usv_at(double t_s) const {
    const Eigen::Vector2d d = goal_m - start_m;
    const double len = d.norm();
    if (len < 1e-9) return start_m;
    return start_m + std::min(speed_mps * std::max(t_s, 0.0), len) / len * d;
  }
  bool usv_moving_at(double t_s) const { return speed_mps * t_s < (goal_m - start_m).norm(); }
  Eigen::Isometry3d camera_at(double t_s) const {
    const double psi = heading();
    const Eigen::Vector2d uav = usv_at(t_s) + lead_m * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    return sim::nadir_camera_pose(Eigen::Vector3d(uav.x(), uav.y(), -altitude_m), psi);
  }
  std::vector<Eigen::Vector2d> footprint_at(double t_s) const {
    return sim::camera_footprint(intrinsics, camera_at(t_s), max_range_m);
  }
};

struct Scene {
  std::string name;
  sim::World world;
  Carrier carrier;
  double duration_s = 60.0;
  // The scene's 10 s without clouds (for the runs "with a dropout").
  double dropout_from_s = 20.0;
  double dropout_to_s = 30.0;
};

inline sim::Obstacle boat(const std::string& name, double length_m, double width_m,
                          const std::vector<Eigen::Vector2d>& path, double speed_mps, bool loop) {
  sim::Obstacle o;
  o.name = name;
  o.kind = sim::ObstacleKind::kBoat;
  const Eigen::Vector2d d = path.size() >= 2 ? Eigen::Vector2d(path[1] - path[0]) : Eigen::Vector2d::UnitX();
  o.footprint_m = sim::box_footprint(path.front(), length_m, width_m, std::atan2(d.y(), d.x()));
  o.height_m = 2.0;
  if (path.size() >= 2) {
    o.path_m = path;
    o.speed_mps = speed_mps;
    o.loop = loop;
  }
  return o;
}

inline sim::Obstacle block(const std::string& name, const Eigen::Vector2d& centre, double size_m) {
  sim::Obstacle o;
  o.name = name;
  o.kind = sim::ObstacleKind::kBlock;
  o.footprint_m = sim::box_footprint(centre, size_m, size_m, 0.0);
  o.height_m = 2.0;
  return o;
}

inline sim::World open_water(double x_max_m, double y_max_m) {
  sim::World w;
  w.area = sim::Area{0.0, x_max_m, 0.0, y_max_m};
  return w;
}

// config/scenarios/crossing_vessels.yaml: the ferry, the fishing boat and
// the tug crossing the route, and the beacon block beside it.
inline Scene crossing_vessels() {
  const sim::Scenario s =
      sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/crossing_vessels.yaml");
  Scene scene;
  scene.name = "crossing_vessels";
  scene.world = s.world;
  scene.carrier.start_m = Eigen::Vector2d(s.start.x_m, s.start.y_m);
  scene.carrier.goal_m = Eigen::Vector2d(s.goal.pose.x_m, s.goal.pose.y_m);
  scene.duration_s = 90.0;      // the route (160 m at 1.9 m/s) and a few seconds at the goal
  scene.dropout_from_s = 14.0;  // while the ferry crosses the view
  scene.dropout_to_s = 24.0;
  return scene;
}

// Two boats (8 x 3 m) meeting head on in lanes 4.5 m apart (1.5 m of water
// between their sides), under a USV sailing slowly north.
inline Scene passing() {
  Scene scene;
  scene.name = "tracking_passing";
  scene.world = open_water(100.0, 100.0);
  scene.world.obstacles = {
      boat("eastbound", 8.0, 3.0, {{40.0, 20.0}, {40.0, 90.0}}, 2.0, false),
      boat("westbound", 8.0, 3.0, {{44.5, 80.0}, {44.5, 10.0}}, 2.0, false),
  };
  scene.carrier.start_m = Eigen::Vector2d(20.0, 50.0);
  scene.carrier.goal_m = Eigen::Vector2d(60.0, 50.0);
  scene.carrier.speed_mps = 0.5;
  scene.duration_s = 30.0;
  scene.dropout_from_s = 10.0;  // they meet at 15 s, in the dark
  scene.dropout_to_s = 20.0;
  return scene;
}

// A boat (8 x 3 m) circling at 1.5 m/s on a radius of 12 m (0.125 rad/s, a
// lap in 50 s; the path a 36-gon), under the USV holding nearly still; the
// UAV 40 m up so the whole circle is in view.
inline Scene turning() {
  Scene scene;
  scene.name = "tracking_turning";
  scene.world = open_water(120.0, 100.0);
  std::vector<Eigen::Vector2d> circle;
  for (int i = 0; i < 36; ++i) {
    const double a = 2.0 * M_PI * i / 36.0;
    circle.emplace_back(60.0 + 12.0 * std::cos(a), 50.0 + 12.0 * std::sin(a));
  }
  scene.world.obstacles = {boat("circler", 8.0, 3.0, circle, 1.5, true), block("buoy", {75.0, 30.0}, 2.0)};
  scene.carrier.start_m = Eigen::Vector2d(47.0, 50.0);
  scene.carrier.goal_m = Eigen::Vector2d(53.0, 50.0);
  scene.carrier.speed_mps = 0.1;
  scene.carrier.altitude_m = 40.0;
  scene.duration_s = 100.0;
  scene.dropout_from_s = 40.0;
  scene.dropout_to_s = 50.0;
  return scene;
}

// A boat (10 x 4 m) sailing north at 1.5 m/s that stops at (55, 40) after
// 16.7 s and stays, a moored boat beside its stop and a block; the USV
// follows and holds at (50, 50) from 30 s.
inline Scene stopping() {
  Scene scene;
  scene.name = "tracking_stopping";
  scene.world = open_water(100.0, 100.0);
  scene.world.obstacles = {
      boat("stopper", 10.0, 4.0, {{30.0, 40.0}, {55.0, 40.0}}, 1.5, false),
      boat("moored", 9.0, 3.0, {{62.0, 58.0}}, 0.0, false),
      block("block", {45.0, 62.0}, 4.0),
  };
  scene.carrier.start_m = Eigen::Vector2d(20.0, 50.0);
  scene.carrier.goal_m = Eigen::Vector2d(50.0, 50.0);
  scene.carrier.speed_mps = 1.0;
  scene.duration_s = 70.0;
  scene.dropout_from_s = 12.0;  // the stop happens in the dark
  scene.dropout_to_s = 22.0;
  return scene;
}

// A boat (12 x 4 m) overtaking the USV slowly on a parallel course 10 m to
// starboard (2.1 against 1.9 m/s), in view for about a minute, and a block
// passed on the way.
inline Scene escort() {
  Scene scene;
  scene.name = "tracking_escort";
  scene.world = open_water(200.0, 100.0);
  scene.world.obstacles = {boat("escort", 12.0, 4.0, {{30.0, 60.0}, {195.0, 60.0}}, 2.1, false),
                           block("block", {100.0, 38.0}, 3.0)};
  scene.carrier.start_m = Eigen::Vector2d(20.0, 50.0);
  scene.carrier.goal_m = Eigen::Vector2d(180.0, 50.0);
  scene.duration_s = 60.0;
  scene.dropout_from_s = 20.0;
  scene.dropout_to_s = 30.0;
  return scene;
}

inline std::vector<Scene> all_scenes() { return {crossing_vessels(), passing(), turning(), stopping(), escort()}; }

struct RunOptions {
  double period_s = 0.5;    // clouds at 2 Hz
  double spacing_m = 0.25;  // sim_node's ground_truth_obstacles spacing_m
  bool dropout = false;     // no clouds in [scene.dropout_from_s, scene.dropout_to_s)
  bool camera = true;       // the oracle clouds (false: scans only)
  bool scans = false;       // also the USV's range scans (10 Hz)
  double scan_period_s = 0.1;
  // Every cloud's points shifted together by a random offset (per axis,
  // Gaussian): the projection error of the UAV's attitude (sim_node's sway
  // of 0.03 rad at 30 m is about 0.9 m). 0: the exact oracle.
  double shift_stddev_m = 0.0;
  std::uint64_t seed = 1;
  // Another camera instead of the oracle (e.g. the simulator's rendering
  // through uav_node's network): the cloud it makes of `snapshot` seen
  // from `T_world_camera` at t_s. The truth is still what the oracle sees
  // in the footprint. Empty: the oracle clouds.
  std::function<Cloud(const sim::World& world, const sim::WorldSnapshot& snapshot,
                      const Eigen::Isometry3d& T_world_camera, double t_s)>
      camera_cloud;
};

// A true object is under way above this speed (the scorer's moving truths).
constexpr double kUnderWayMps = 0.05;

// The true centroid of a prism's footprint (area-weighted).
inline Eigen::Vector2d centroid(const std::vector<Eigen::Vector2d>& poly) {
  double a2 = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    const double cross = p.x() * q.y() - q.x() * p.y();
    a2 += cross;
    c += cross * (p + q);
  }
  if (std::abs(a2) < 1e-12) {
    for (const auto& p : poly) c += p;
    return c / static_cast<double>(std::max<std::size_t>(poly.size(), 1));
  }
  return c / (3.0 * a2);
}

// One sensor frame of a run, after the tracker's update.
struct Frame {
  double t_s = 0.0;
  bool camera = true;  // a cloud (else a scan)
  std::vector<Eigen::Vector2d> region;
  std::vector<Measurement> measurements;
  UpdateResult result;
  std::vector<TruthObject> truth;  // camera frames: the obstacles with a point in the cloud (id = obstacle index)
  const MultiTargetTracker* tracker = nullptr;
  const sim::WorldSnapshot* snapshot = nullptr;
};

struct RunSummary {
  TrackScores scores;
  std::uint64_t tracks_started = 0, tracks_confirmed = 0;
  std::uint64_t tracker_rejections = 0, measurement_rejections = 0;
  std::size_t camera_frames = 0, scan_frames = 0;
};

// The confirmed tracks the tracker claims are in the camera's view: those
// the cloud's measurements went to (`result`, the cloud's update), and those
// inside its region.
inline std::vector<EstimatedObject> estimates_in_view(const MultiTargetTracker& tracker,
                                                      const std::vector<Eigen::Vector2d>& region,
                                                      const UpdateResult& result) {
  std::set<std::uint64_t> measured;
  for (const auto& e : result.measurements) {
    if (e.outcome == UpdateResult::Outcome::kAssigned) measured.insert(e.track_id);
  }
  std::vector<EstimatedObject> out;
  for (const Track& k : tracker.tracks()) {
    if (!k.confirmed) continue;
    if (measured.count(k.id) == 0 && !inside_polygon(region, k.position_m)) continue;
    out.push_back({k.id, k.position_m, k.velocity_mps, k.moving});
  }
  return out;
}

inline RunSummary run(const Scene& scene, const RunOptions& options, const TrackerConfig& tracker_config,
                      const MeasurementConfig& measurement_config = MeasurementConfig{},
                      const std::function<void(const Frame&)>& on_frame = {}) {
  MultiTargetTracker tracker(tracker_config);
  MeasurementExtractor extractor(measurement_config);
  TrackScorer scorer;
  RunSummary summary;
  sim::RangeSensor range_sensor(sim::RangeSensorConfig{}, options.seed);
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> shift_noise(0.0, std::max(options.shift_stddev_m, 1e-9));
  const int camera_every = std::max(1, static_cast<int>(std::lround(options.period_s / options.scan_period_s)));
  const double step = options.scans ? options.scan_period_s : options.period_s;
  const int steps = static_cast<int>(std::floor(scene.duration_s / step + 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * step;
    const bool camera_due = !options.scans || k % camera_every == 0;
    const sim::WorldSnapshot snapshot = scene.world.at(t);
    if (options.scans) {
      Frame f;
      f.t_s = t;
      f.camera = false;
      const double psi = scene.carrier.heading();
      const Eigen::Vector2d p = scene.carrier.usv_at(t);
      core::HullState x;
      x << p.x(), p.y(), psi, scene.carrier.usv_moving_at(t) ? scene.carrier.speed_mps : 0.0, 0.0, 0.0;
      const sim::RangeScanData d = range_sensor.scan(snapshot, x);
      Scan scan;
      scan.t_s = t;
      scan.origin_m = Eigen::Vector2d(d.origin_x_m, d.origin_y_m);
      scan.heading_rad = d.heading_rad;
      scan.angle_min_rad = d.angle_min_rad;
      scan.angle_increment_rad = d.angle_increment_rad;
      scan.range_min_m = d.range_min_m;
      scan.range_max_m = d.range_max_m;
      scan.ranges_m = d.ranges_m;
      f.measurements = extractor.from_scan(scan);
      f.region = scan_observed_region(scan);
      f.result = tracker.update(f.measurements, t, f.region);
      f.tracker = &tracker;
      f.snapshot = &snapshot;
      ++summary.scan_frames;
      if (on_frame) on_frame(f);
    }
    if (!camera_due || !options.camera) continue;
    if (options.dropout && t + 1e-9 >= scene.dropout_from_s && t + 1e-9 < scene.dropout_to_s) continue;
    Frame f;
    f.t_s = t;
    f.region = scene.carrier.footprint_at(t);
    const sim::OracleCloud oracle = sim::oracle_cloud(snapshot, f.region, options.spacing_m);
    Cloud cloud;
    if (options.camera_cloud) {
      cloud = options.camera_cloud(scene.world, snapshot, scene.carrier.camera_at(t), t);
    } else {
      cloud.t_s = t;
      cloud.source = Source::kGroundTruth;
      cloud.points_m.reserve(oracle.points_m.size());
      const Eigen::Vector2d shift =
          options.shift_stddev_m > 0.0 ? Eigen::Vector2d(shift_noise(rng), shift_noise(rng)) : Eigen::Vector2d::Zero();
      for (const auto& p : oracle.points_m) cloud.points_m.emplace_back(Eigen::Vector2d(p.x(), p.y()) + shift);
      cloud.cluster_ids = oracle.cluster_ids;
      cloud.observed_region_m = oracle.observed_region_m;
    }
    f.measurements = extractor.from_cloud(cloud);
    f.result = tracker.update(f.measurements, t, cloud.observed_region_m);
    const std::set<std::uint32_t> seen(oracle.cluster_ids.begin(), oracle.cluster_ids.end());
    for (const sim::Prism& prism : snapshot.prisms()) {
      if (seen.count(static_cast<std::uint32_t>(prism.obstacle)) == 0) continue;
      f.truth.push_back({static_cast<std::uint64_t>(prism.obstacle), centroid(prism.vertices_m), prism.velocity_mps,
                         prism.velocity_mps.norm() > kUnderWayMps});
    }
    scorer.add_frame(t, f.truth, estimates_in_view(tracker, f.region, f.result));
    f.tracker = &tracker;
    f.snapshot = &snapshot;
    ++summary.camera_frames;
    if (on_frame) on_frame(f);
  }
  summary.scores = scorer.scores();
  summary.tracks_started = tracker.tracks_started();
  summary.tracks_confirmed = tracker.tracks_confirmed();
  summary.tracker_rejections = tracker.rejections().total();
  summary.measurement_rejections = extractor.rejections().total();
  return summary;
}

// A track by id among the tracker's live ones (nullptr when gone).
inline const Track* find_track(const MultiTargetTracker& tracker, std::uint64_t id) {
  for (const Track& k : tracker.tracks()) {
    if (k.id == id) return &k;
  }
  return nullptr;
}

}  // namespace tandem::tracking::harness
