// The tracker's time per cloud: oracle clouds (0.25 m spacing) of N boats
// sailing back and forth in lanes inside one 140 x 140 m observed region, at
// 2 Hz for 200 s; the clouds are made first, then each is timed through
// MeasurementExtractor::from_cloud, MultiTargetTracker::update and
// moving_cluster_ids. Prints a table (per cloud: median, 95th percentile and
// largest time, in ms) for 5, 20 and 50 boats and both filters.
//
//   build/bench/tracking/tracker_bench
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "shared/tracking/measurements.hpp"
#include "shared/tracking/tracker.hpp"
#include "sim/obstacle_oracle.hpp"
#include "sim/world.hpp"

namespace {

using namespace tandem;
using Clock = std::chrono::steady_clock;

struct Stats {
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
};

Stats stats(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  Stats s;
  if (ms.empty()) return s;
  s.median_ms = ms[ms.size() / 2];
  s.p95_ms = ms[std::min(ms.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(ms.size())))];
  s.max_ms = ms.back();
  return s;
}

// N boats (8 x 3 m) in lanes 6 m apart, alternately north- and eastbound,
// 1 to 3 m/s, back and forth across the region.
sim::World boats(int n) {
  sim::World w;
  w.area = sim::Area{0.0, 160.0, 0.0, 160.0};
  for (int i = 0; i < n; ++i) {
    sim::Obstacle o;
    o.name = "boat_" + std::to_string(i);
    o.kind = sim::ObstacleKind::kBoat;
    const double lane = 20.0 + 6.0 * (i / 2) + (i % 2 == 0 ? 0.0 : 3.0);
    const double phase = 10.0 * (i % 7);
    const Eigen::Vector2d a = i % 2 == 0 ? Eigen::Vector2d(20.0 + phase, lane) : Eigen::Vector2d(lane, 20.0 + phase);
    const Eigen::Vector2d b = i % 2 == 0 ? Eigen::Vector2d(140.0, lane) : Eigen::Vector2d(lane, 140.0);
    const Eigen::Vector2d d = b - a;
    o.footprint_m = sim::box_footprint(a, 8.0, 3.0, std::atan2(d.y(), d.x()));
    o.path_m = {a, b};
    o.speed_mps = 1.0 + 0.1 * (i % 21);
    o.loop = true;
    w.obstacles.push_back(o);
  }
  return w;
}

}  // namespace

int main() {
  const std::vector<Eigen::Vector2d> region = {{10.0, 10.0}, {150.0, 10.0}, {150.0, 150.0}, {10.0, 150.0}};
  std::printf("per cloud, ms (median / 95th percentile / max), 400 clouds at 2 Hz, 0.25 m spacing\n");
  std::printf("%-5s %-5s %7s %7s %9s   %-20s %-20s %-20s\n", "boats", "model", "points", "tracks", "confirmed",
              "extract", "update", "total");
  for (const int n : {5, 20, 50}) {
    const sim::World world = boats(n);
    std::vector<tracking::Cloud> clouds;
    for (int k = 0; k < 400; ++k) {
      const double t = 0.5 * k;
      const sim::OracleCloud o = sim::oracle_cloud(world.at(t), region, 0.25);
      tracking::Cloud c;
      c.t_s = t;
      c.source = tracking::Source::kGroundTruth;
      for (const auto& p : o.points_m) c.points_m.emplace_back(p.x(), p.y());
      c.cluster_ids = o.cluster_ids;
      c.observed_region_m = o.observed_region_m;
      clouds.push_back(std::move(c));
    }
    for (const auto model : {tracking::MotionModel::kConstantVelocity, tracking::MotionModel::kImm}) {
      tracking::TrackerConfig config;
      config.motion.model = model;
      tracking::MultiTargetTracker tracker(config);
      tracking::MeasurementExtractor extractor;
      std::vector<double> extract_ms, update_ms, total_ms;
      std::size_t points = 0, tracks = 0, confirmed = 0, moving_ids = 0;
      for (const auto& c : clouds) {
        const auto t0 = Clock::now();
        const auto measurements = extractor.from_cloud(c);
        const auto t1 = Clock::now();
        const auto result = tracker.update(measurements, c.t_s, c.observed_region_m);
        moving_ids += tracker.moving_cluster_ids(measurements, result).size();
        const auto t2 = Clock::now();
        extract_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        update_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        total_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
        points += c.points_m.size();
        tracks += tracker.tracks().size();
        confirmed += tracker.confirmed_tracks().size();
      }
      const double frames = static_cast<double>(clouds.size());
      const Stats e = stats(extract_ms), u = stats(update_ms), a = stats(total_ms);
      std::printf("%-5d %-5s %7.0f %7.1f %9.1f   %5.3f/%5.3f/%6.3f    %5.3f/%5.3f/%6.3f    %5.3f/%5.3f/%6.3f\n", n,
                  model == tracking::MotionModel::kImm ? "imm" : "cv", static_cast<double>(points) / frames,
                  static_cast<double>(tracks) / frames, static_cast<double>(confirmed) / frames, e.median_ms, e.p95_ms,
                  e.max_ms, u.median_ms, u.p95_ms, u.max_ms, a.median_ms, a.p95_ms, a.max_ms);
      if (moving_ids == 0) std::printf("  (no cluster was ever on a moving track)\n");
    }
  }
  return 0;
}
