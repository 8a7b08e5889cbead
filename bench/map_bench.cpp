// The USV's map: fusing one obstacle cloud or one range scan, and redoing the
// distance field, on the 200 x 100 m area at 0.25 m (a 840 x 440 grid with
// its margin).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "usv_node/map_fusion.hpp"

namespace tandem::usv {
namespace {

CloudInput camera_like_cloud(int points, std::mt19937& rng) {
  // A 38 x 29 m footprint (30 m altitude) with obstacle points in it.
  std::uniform_real_distribution<double> x(80, 118), y(35, 64);
  CloudInput c;
  for (int i = 0; i < points; ++i) c.points_m.emplace_back(x(rng), y(rng));
  c.observed_region_m = {{80, 35}, {118, 35}, {118, 64}, {80, 64}};
  return c;
}

void BM_AddCloud(benchmark::State& state) {
  ObstacleMap map(0, 200, 0, 100, MapConfig{});
  std::mt19937 rng(1);
  const CloudInput cloud = camera_like_cloud(static_cast<int>(state.range(0)), rng);
  for (auto _ : state) map.add_cloud(cloud);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AddCloud)->Arg(1000)->Arg(20000)->Unit(benchmark::kMicrosecond);

void BM_AddScan(benchmark::State& state) {
  ObstacleMap map(0, 200, 0, 100, MapConfig{});
  ScanInput scan;
  scan.origin_m = Eigen::Vector2d(50, 50);
  scan.angle_min_rad = -M_PI / 2;
  scan.angle_increment_rad = M_PI / 180;
  scan.range_max_m = 40;
  scan.ranges_m.assign(181, std::numeric_limits<float>::infinity());
  for (int i = 60; i < 120; ++i) scan.ranges_m[i] = 25.0f;
  for (auto _ : state) map.add_scan(scan);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AddScan)->Unit(benchmark::kMicrosecond);

void BM_DistanceField(benchmark::State& state) {
  ObstacleMap map(0, 200, 0, 100, MapConfig{});
  std::mt19937 rng(2);
  for (int i = 0; i < 5; ++i) map.add_cloud(camera_like_cloud(20000, rng));
  core::DistanceField field(map.grid().geometry(), 30.0, true);
  const auto mask = map.grid().occupancy_mask();
  for (auto _ : state) field.compute(mask);
  state.counters["cells"] = static_cast<double>(map.grid().geometry().cells());
}
BENCHMARK(BM_DistanceField)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tandem::usv

BENCHMARK_MAIN();
