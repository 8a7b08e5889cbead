// Frame rate of the simulator's downward camera (sim/camera_renderer) on a
// world like the paper's: a 200 m x 100 m area with 40 box blocks (sides
// 3-10 m, heights 1-6 m, placed by a seeded std::mt19937), seen from 30 m.
// One frame per iteration, single-threaded; the camera steps through eight
// poses over the area so no one view decides the number. Items = frames:
// items_per_second is frames/s.
//
//   BM_Render640x480Depth        RGB + depth + label, no stereo
//   BM_Render640x480DepthStereo  ... plus the right image (0.3 m baseline)
//   BM_DirectRaycast640x480      reference: only WorldSnapshot::raycast for
//                                every pixel, no culling and no shading
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "sim/camera_renderer.hpp"

namespace {

using tandem::sim::CameraRenderer;
using tandem::sim::CameraRendererConfig;
using tandem::sim::World;

constexpr double kAltitude_m = 30.0;
constexpr int kBlocks = 40;
constexpr double kStereoBaseline_m = 0.3;

World paper_world() {
  World world;  // default area: 200 m x 100 m
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> x(world.area.x_min_m, world.area.x_max_m);
  std::uniform_real_distribution<double> y(world.area.y_min_m, world.area.y_max_m);
  std::uniform_real_distribution<double> side(3.0, 10.0), height(1.0, 6.0), yaw(0.0, 3.14159);
  std::uniform_int_distribution<int> channel(60, 200);
  for (int i = 0; i < kBlocks; ++i) {
    tandem::sim::Obstacle o;
    o.name = "block" + std::to_string(i);
    o.kind = tandem::sim::ObstacleKind::kBlock;
    const Eigen::Vector2d centre(x(rng), y(rng));
    const double length = side(rng), width = side(rng);
    o.footprint_m = tandem::sim::box_footprint(centre, length, width, yaw(rng));
    o.height_m = height(rng);
    for (auto& c : o.colour_rgb) c = static_cast<std::uint8_t>(channel(rng));
    world.obstacles.push_back(std::move(o));
  }
  return world;
}

std::vector<Eigen::Isometry3d> poses(const World& world) {
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < 8; ++i) {
    const double fx = (i + 0.5) / 8.0, fy = (i % 2 == 0) ? 0.3 : 0.7;
    const Eigen::Vector3d p(world.area.x_min_m + fx * (world.area.x_max_m - world.area.x_min_m),
                            world.area.y_min_m + fy * (world.area.y_max_m - world.area.y_min_m), -kAltitude_m);
    out.push_back(tandem::sim::nadir_camera_pose(p, 0.7 * i));
  }
  return out;
}

void render(benchmark::State& state, double baseline_m) {
  const World world = paper_world();
  CameraRendererConfig config;  // 640 x 480, fx = fy = 500
  config.stereo_baseline_m = baseline_m;
  const CameraRenderer renderer(config, 1);
  const auto views = poses(world);
  std::uint64_t frame = 0;
  double t_s = 0.0;
  for (auto _ : state) {
    const tandem::sim::WorldSnapshot snapshot = world.at(t_s);
    auto out = renderer.render(world, snapshot, views[frame % views.size()], t_s, frame);
    benchmark::DoNotOptimize(out.rgb.data);
    ++frame;
    t_s += 0.05;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_Render640x480Depth(benchmark::State& state) { render(state, 0.0); }
void BM_Render640x480DepthStereo(benchmark::State& state) { render(state, kStereoBaseline_m); }

void BM_DirectRaycast640x480(benchmark::State& state) {
  const World world = paper_world();
  const tandem::sim::PinholeIntrinsics k;
  const tandem::sim::WorldSnapshot snapshot = world.at(0.0);
  const auto views = poses(world);
  std::size_t frame = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& T = views[frame++ % views.size()];
    int obstacle_px = 0;
    for (int v = 0; v < k.height_px; ++v)
      for (int u = 0; u < k.width_px; ++u) {
        const auto hit = snapshot.raycast(T.translation(), tandem::sim::pixel_ray_world(k, T, u, v), 500.0);
        obstacle_px += hit && hit->obstacle >= 0;
      }
    benchmark::DoNotOptimize(obstacle_px);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK(BM_Render640x480Depth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Render640x480DepthStereo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirectRaycast640x480)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
