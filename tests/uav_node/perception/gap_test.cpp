// A 4 m gap between two walls, seen by the UAV's camera from 30 and 50 m,
// stays open in the USV's map: the simulator's renderer, uav_node's
// perception with the shipped configuration (config/uav_node.yaml), the
// cloud as usv_node takes it, and usv_node's ObstacleMap. The true map
// leaves the hull's centre a 0.9 m corridor through it; the fused map must
// too (clearance above half-width + safety margin), and must still hold the
// walls. bench/perception/gap_study measures the same over more widths and
// altitudes (docs/perception.md, "Gaps and recall").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "shared/core/config_reader.hpp"
#include "sim/camera_renderer.hpp"
#include "sim/sim_messages.hpp"
#include "sim/world.hpp"
#include "sim/world_raster.hpp"
#include "tools/dataset_scenes.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/perception/perception_pipeline.hpp"
#include "usv_node/map_fusion.hpp"
#include "usv_node/usv_messages.hpp"

namespace tandem::uav {
namespace {

const std::string kSource = TANDEM_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;
constexpr double kGapM = 4.0;
constexpr double kInflationM = 0.54 + 1.0;  // planning.hull_half_width_m + planning.safety_margin_m
constexpr double kWallAlongM = 4.0;
constexpr double kWallHeightM = 2.5;
const Eigen::Vector2d kCentre(30.0, 30.0);  // the gap's edges on cell boundaries
// Share of the wall cells the camera saw that the map must hold. Measured
// 0.993 to 1.000 at these altitudes with either segmenter (gap_study).
constexpr double kMinRecall = 0.97;

sim::World gap_world() {
  sim::World w;
  w.area = {0.0, 60.0, 0.0, 60.0};
  for (int side : {-1, 1}) {
    sim::Obstacle o;
    o.kind = sim::ObstacleKind::kBlock;
    o.footprint_m =
        sim::box_footprint(kCentre + Eigen::Vector2d(0.0, side * (0.5 * kGapM + 12.5)), kWallAlongM, 25.0, 0.0);
    o.height_m = kWallHeightM;
    o.colour_rgb = {150, 140, 130};
    w.obstacles.push_back(o);
  }
  return w;
}

PerceptionConfig shipped_config(const std::string& kind) {
  auto reader = core::ConfigReader::from_file(kSource + "/config/uav_node.yaml");
  auto section = reader.section("perception");
  PerceptionConfig pc;
  read_perception_config(section, kSource + "/config", pc);
  pc.segmenter.kind = kind;
  return pc;
}

struct Outcome {
  double clearance_m = 1e9;  // narrowest, over the walls' length, of the largest distance across the gap
  double recall = 0.0;
};

// Eight frames over the gap along the passage, with sway, fused into a fresh map.
Outcome fly_over(const std::string& kind, double altitude_m) {
  const sim::World world = gap_world();
  const sim::WorldSnapshot snap = world.at(0.0);
  sim::CameraRendererConfig rc;
  const sim::CameraRenderer renderer(rc, 7);
  const PerceptionConfig pc = shipped_config(kind);
  PerceptionPipeline pipeline(pc);
  EXPECT_EQ(pipeline.segmenter().name(), kind) << pipeline.segmenter_note();
  const usv::MapConfig mc;
  usv::ObstacleMap map(world.area.x_min_m, world.area.x_max_m, world.area.y_min_m, world.area.y_max_m, mc);
  const core::GridGeometry& g = map.grid().geometry();
  const core::OccupancyGrid truth = sim::rasterize_obstacles(snap, g);
  std::vector<std::uint8_t> seen(g.cells(), 0);
  constexpr int kFrames = 8;
  for (int i = 0; i < kFrames; ++i) {
    const double s = static_cast<double>(i) / (kFrames - 1);
    const Eigen::Isometry3d T = dataset::swayed_nadir_pose(
        Eigen::Vector3d(kCentre.x() - 6.0 + 12.0 * s, kCentre.y() + 0.6 * std::sin(2.0 * kPi * s), -altitude_m),
        6.0 * std::cos(3.0 * kPi * s) * kPi / 180.0, 2.5 * std::sin(5.0 * s + 0.3) * kPi / 180.0,
        2.5 * std::cos(4.0 * s + 1.1) * kPi / 180.0);
    const sim::RenderedFrame r = renderer.render(world, snap, T, 0.1 * i, static_cast<std::uint64_t>(i));
    msg::CameraFrame m;
    sim::fill_camera_frame(r, rc, T, true, m);
    Frame frame;
    const auto refused = frame_from_message(m, frame);
    EXPECT_FALSE(refused.has_value()) << refused.value_or("");
    msg::ObstacleCloud cloud;
    fill_cloud(pipeline.process(frame), pc.voxel_m, cloud);
    map.add_cloud(usv::cloud_input_of(cloud, mc.min_point_height_m));
    // The cells whose top (a wall's, else the water) this frame shows.
    for (int iy = 0; iy < g.size_y; ++iy) {
      for (int ix = 0; ix < g.size_x; ++ix) {
        const Eigen::Vector2d c = g.centre(ix, iy);
        const auto uv = core::project_to_pixel(
            rc.intrinsics, T, Eigen::Vector3d(c.x(), c.y(), truth.occupied(ix, iy) ? -kWallHeightM : 0.0));
        if (uv && uv->x() >= 0.0 && uv->y() >= 0.0 && uv->x() <= rc.intrinsics.width_px - 1.0 &&
            uv->y() <= rc.intrinsics.height_px - 1.0) {
          seen[g.index(ix, iy)] = 1;
        }
      }
    }
  }
  map.update_distance_field();
  Outcome out;
  const int iy_lo = g.cell_y(kCentre.y() - 0.5 * kGapM + 1e-6), iy_hi = g.cell_y(kCentre.y() + 0.5 * kGapM - 1e-6);
  for (int ix = g.cell_x(kCentre.x() - 0.5 * kWallAlongM + 1e-6);
       ix <= g.cell_x(kCentre.x() + 0.5 * kWallAlongM - 1e-6); ++ix) {
    double widest = 0.0;
    for (int iy = iy_lo; iy <= iy_hi; ++iy) {
      widest = std::max(widest, static_cast<double>(map.distance_field().cell_distance(ix, iy)));
    }
    out.clearance_m = std::min(out.clearance_m, widest);
  }
  int wall = 0, held = 0;
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      if (!seen[g.index(ix, iy)] || !truth.occupied(ix, iy)) continue;
      ++wall;
      held += map.grid().occupied(ix, iy);
    }
  }
  out.recall = wall > 0 ? static_cast<double>(held) / wall : 0.0;
  return out;
}

void expect_open_with_walls(const std::string& kind) {
  for (double altitude : {30.0, 50.0}) {
    const Outcome o = fly_over(kind, altitude);
    std::printf("%s from %.0f m: clearance %.2f m (needs > %.2f), wall recall %.3f\n", kind.c_str(), altitude,
                o.clearance_m, kInflationM, o.recall);
    EXPECT_GT(o.clearance_m, kInflationM) << kind << " from " << altitude << " m: the 4 m gap is closed";
    EXPECT_GE(o.recall, kMinRecall) << kind << " from " << altitude << " m";
  }
}

TEST(Gap, TheClassicalSegmentersMapKeepsAFourMetreGapOpenAndTheWalls) { expect_open_with_walls("classical"); }

TEST(Gap, TheNetworksMapKeepsAFourMetreGapOpenAndTheWalls) {
  if (!std::filesystem::exists(kSource + "/models/segmenter.onnx")) GTEST_SKIP() << "no models/segmenter.onnx";
  expect_open_with_walls("network");
}

TEST(Gap, TheCodeDefaultsAreTheShippedConfiguration) {
  const PerceptionConfig shipped = shipped_config("auto");
  const PerceptionConfig defaults;
  EXPECT_EQ(shipped.expansion_margin_m, defaults.expansion_margin_m);
  EXPECT_EQ(shipped.min_cluster_px, defaults.min_cluster_px);
  EXPECT_EQ(shipped.voxel_m, defaults.voxel_m);
}

}  // namespace
}  // namespace tandem::uav
