// gap_study: how wide the USV's map makes a gap between two walls, against
// its true width, from the UAV's camera (about 15 s on the 2-core machine).
//   build/bench/perception/gap_study [--frames N] [--widths 3,4,5,6,8] [--altitudes 20,30,40,50]
//       [--offset M] [--expansion-margin M] [--hit L] [--miss L] [--threshold L] [--no-misses]
// A world of two concrete walls (blocks 4 m along the passage, 25 m across
// it, 2.5 m high, like the harbour's breakwater) leaving a gap of w metres.
// For each gap width and UAV altitude the simulator's camera renders
// N frames (8 by default) as the UAV flies over the gap along the passage
// (from 6 m before it to 6 m past it, up to 0.6 m off the passage line, yaw
// within 6 deg of the passage, up to 2.5 deg of roll and pitch); each frame
// goes the way it goes in flight: CameraFrame message (image + depth) ->
// uav_node's PerceptionPipeline (network from models/segmenter.onnx when the
// file is there, and the classical baseline) -> ObstacleCloud ->
// usv_node's cloud input -> ObstacleMap (defaults of PerceptionConfig and
// MapConfig, which config/uav_node.yaml and config/usv_node.yaml mirror).
// Measured on the fused map, camera only (no range scans):
//  - mapped width: the longest free run of the gap's cells across the gap,
//    the narrowest over the walls' length along the passage (the true map:
//    w; the gap's edges lie on cell boundaries, --offset moves them);
//  - clearance: the distance field's largest value across the gap, the
//    smallest over the walls' length: the hull's centre passes where it
//    exceeds half-width + safety margin (0.54 + 1.0 m), "passable";
//  - wall recall: the share of the wall cells the camera saw (the cell's
//    top projects into a frame) that the map has occupied; false area:
//    occupied cells the camera saw that are not wall, within 1 m of a wall
//    (the walls' edges grown) and farther (false obstacles), in m^2.
// --expansion-margin, --hit, --miss and --threshold replace the defaults
// (perception.expansion_margin_m; the map's log-odds per hit and miss and
// its occupancy threshold), for comparisons; --no-misses fuses the clouds
// without their observed regions (hits only).
// Prints the true map's rows and one markdown table per segmenter.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sim/camera_renderer.hpp"
#include "sim/sim_messages.hpp"
#include "sim/world.hpp"
#include "sim/world_raster.hpp"
#include "tools/dataset_scenes.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/perception/perception_pipeline.hpp"
#include "usv_node/map_fusion.hpp"
#include "usv_node/usv_messages.hpp"

using namespace tandem;

namespace {

const std::string kSource = TANDEM_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInflationM = 0.54 + 1.0;  // planning.hull_half_width_m + planning.safety_margin_m
constexpr double kWallAlongM = 4.0;         // the walls' extent along the passage (x)
constexpr double kWallAcrossM = 25.0;       // ... and across it (y), each
constexpr double kWallHeightM = 2.5;
// The gap's centre: on a cell boundary, and so are the gap's edges
// (--offset moves it across the passage by a part of a cell).
Eigen::Vector2d g_gap_centre(30.0, 30.0);

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stod(item));
  return out;
}

sim::World gap_world(double gap_m) {
  sim::World w;
  w.area = {0.0, 60.0, 0.0, 60.0};
  for (int side : {-1, 1}) {
    sim::Obstacle o;
    o.name = side < 0 ? "wall_west" : "wall_east";
    o.kind = sim::ObstacleKind::kBlock;
    const Eigen::Vector2d c = g_gap_centre + Eigen::Vector2d(0.0, side * (0.5 * gap_m + 0.5 * kWallAcrossM));
    o.footprint_m = sim::box_footprint(c, kWallAlongM, kWallAcrossM, 0.0);
    o.height_m = kWallHeightM;
    o.colour_rgb = {150, 140, 130};
    w.obstacles.push_back(o);
  }
  return w;
}

// The UAV's camera poses over the gap: along the passage (x), as in flight.
std::vector<Eigen::Isometry3d> flight_poses(double altitude_m, int frames) {
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < frames; ++i) {
    const double s = frames > 1 ? static_cast<double>(i) / (frames - 1) : 0.5;  // 0..1
    const double along = -6.0 + 12.0 * s;
    const double across = 0.6 * std::sin(2.0 * kPi * s);
    const double yaw = (6.0 * std::cos(3.0 * kPi * s)) * kPi / 180.0;  // passage heading is north (0)
    const double roll = 2.5 * std::sin(5.0 * s + 0.3) * kPi / 180.0;
    const double pitch = 2.5 * std::cos(4.0 * s + 1.1) * kPi / 180.0;
    out.push_back(dataset::swayed_nadir_pose(
        Eigen::Vector3d(g_gap_centre.x() + along, g_gap_centre.y() + across, -altitude_m), yaw, roll, pitch));
  }
  return out;
}

struct GapResult {
  double width_m = 0.0;      // the longest free run of the gap's cells across it, the narrowest along the walls
  double clearance_m = 0.0;  // the largest distance across the gap, the smallest along the walls
  double recall = 0.0;
  double false_area_m2 = 0.0;      // occupied, not wall, within 1 m of a wall (the margin and edges)
  double false_far_area_m2 = 0.0;  // ... farther (false obstacles)
  bool passable() const { return clearance_m > kInflationM; }
};

// Measures the map (occupancy and distance field) against the true walls.
GapResult measure(const core::OccupancyGrid& grid, const core::DistanceField& field, const core::OccupancyGrid& truth,
                  const std::vector<std::uint8_t>& seen, const std::vector<std::uint8_t>& near_wall, double gap_m) {
  const core::GridGeometry& g = grid.geometry();
  GapResult r;
  const int ix0 = g.cell_x(g_gap_centre.x() - 0.5 * kWallAlongM + 1e-6);
  const int ix1 = g.cell_x(g_gap_centre.x() + 0.5 * kWallAlongM - 1e-6);
  // The cells whose centres lie in the gap (the true map's free cells).
  const int iy_lo = g.cell_y(g_gap_centre.y() - 0.5 * gap_m - 0.5 * g.resolution_m) + 1;
  const int iy_hi = g.cell_y(g_gap_centre.y() + 0.5 * gap_m - 0.5 * g.resolution_m);
  r.width_m = 1e9;
  r.clearance_m = 1e9;
  for (int ix = ix0; ix <= ix1; ++ix) {
    int run = 0, longest = 0;
    for (int iy = iy_lo; iy <= iy_hi; ++iy) {
      run = grid.occupied(ix, iy) ? 0 : run + 1;
      longest = std::max(longest, run);
    }
    r.width_m = std::min(r.width_m, longest * g.resolution_m);
    double best = 0.0;
    for (int iy = iy_lo; iy <= iy_hi; ++iy) best = std::max(best, static_cast<double>(field.cell_distance(ix, iy)));
    r.clearance_m = std::min(r.clearance_m, best);
  }
  int wall = 0, wall_hit = 0, false_near = 0, false_far = 0;
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      if (!seen[g.index(ix, iy)]) continue;
      const bool t = truth.occupied(ix, iy), m = grid.occupied(ix, iy);
      wall += t;
      wall_hit += t && m;
      if (!t && m) ++(near_wall[g.index(ix, iy)] ? false_near : false_far);
    }
  }
  r.recall = wall > 0 ? static_cast<double>(wall_hit) / wall : 0.0;
  r.false_area_m2 = false_near * g.resolution_m * g.resolution_m;
  r.false_far_area_m2 = false_far * g.resolution_m * g.resolution_m;
  return r;
}

// Cells the camera saw: the cell's centre on the true surface there (a
// wall's top, else the water) projects into the image.
void mark_seen(const core::GridGeometry& g, const core::OccupancyGrid& truth, const core::PinholeIntrinsics& k,
               const Eigen::Isometry3d& T_world_camera, std::vector<std::uint8_t>& seen) {
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      const Eigen::Vector2d c = g.centre(ix, iy);
      const double z = truth.occupied(ix, iy) ? -kWallHeightM : 0.0;
      const auto uv = core::project_to_pixel(k, T_world_camera, Eigen::Vector3d(c.x(), c.y(), z));
      if (uv && uv->x() >= 0.0 && uv->y() >= 0.0 && uv->x() <= k.width_px - 1.0 && uv->y() <= k.height_px - 1.0) {
        seen[g.index(ix, iy)] = 1;
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 8;
  std::vector<double> widths = {3, 4, 5, 6, 8};
  std::vector<double> altitudes = {20, 30, 40, 50};
  usv::MapConfig map_config;
  double margin_override = -1.0;
  bool no_misses = false;
  const char* usage =
      "usage: gap_study [--frames N] [--widths 3,4,...] [--altitudes 20,30,...] [--offset M] "
      "[--expansion-margin M] [--hit L] [--miss L] [--threshold L] [--no-misses]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-misses") {
      no_misses = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s", usage);
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--frames") {
      frames = std::max(1, std::stoi(v));
    } else if (a == "--widths") {
      widths = parse_list(v);
    } else if (a == "--altitudes") {
      altitudes = parse_list(v);
    } else if (a == "--offset") {
      g_gap_centre.y() += std::stod(v);
    } else if (a == "--expansion-margin") {
      margin_override = std::stod(v);
    } else if (a == "--hit") {
      map_config.log_odds.hit = std::stof(v);
    } else if (a == "--miss") {
      map_config.log_odds.miss = std::stof(v);
    } else if (a == "--threshold") {
      map_config.log_odds.occupied_threshold = std::stof(v);
    } else {
      std::fprintf(stderr, "%s", usage);
      return 2;
    }
  }
  const auto t_start = std::chrono::steady_clock::now();
  uav::PerceptionConfig base;
  base.segmenter.model_config = kSource + "/models/segmenter.yaml";
  base.segmenter.classical_config = kSource + "/models/classical_segmenter.yaml";
  if (margin_override >= 0.0) base.expansion_margin_m = margin_override;
  std::vector<std::string> kinds;
  if (std::filesystem::exists(base.segmenter.model_config)) {
    kinds.push_back("network");
  } else {
    std::printf("(no %s: the network is left out)\n\n", base.segmenter.model_config.c_str());
  }
  kinds.push_back("classical");
  std::vector<std::unique_ptr<uav::PerceptionPipeline>> pipelines;
  for (const std::string& kind : kinds) {
    uav::PerceptionConfig pc = base;
    pc.segmenter.kind = kind;
    pipelines.push_back(std::make_unique<uav::PerceptionPipeline>(pc));
  }
  std::printf(
      "Gap between two walls (%.0f m along the passage, %.1f m high), %d frames per row over the gap; "
      "perception: expansion_margin_m %.2f, min_cluster_px %d, voxel_m %.2f; map: hit %.2f, miss %.2f, "
      "threshold %.2f, clamp [%.1f, %.1f]; passable: clearance > %.2f m\n\n",
      kWallAlongM, kWallHeightM, frames, base.expansion_margin_m, base.min_cluster_px, base.voxel_m,
      map_config.log_odds.hit, map_config.log_odds.miss, map_config.log_odds.occupied_threshold,
      map_config.log_odds.min, map_config.log_odds.max, kInflationM);

  sim::CameraRendererConfig rc;
  const sim::CameraRenderer renderer(rc, 7);
  // results[kind][width][altitude]
  std::vector<std::vector<std::vector<GapResult>>> results(
      kinds.size(), std::vector<std::vector<GapResult>>(widths.size(), std::vector<GapResult>(altitudes.size())));
  std::vector<GapResult> truth_rows(widths.size());
  for (std::size_t wi = 0; wi < widths.size(); ++wi) {
    const sim::World world = gap_world(widths[wi]);
    const sim::WorldSnapshot snap = world.at(0.0);
    for (std::size_t hi = 0; hi < altitudes.size(); ++hi) {
      std::vector<std::unique_ptr<usv::ObstacleMap>> maps;
      for (std::size_t k = 0; k < kinds.size(); ++k) {
        maps.push_back(std::make_unique<usv::ObstacleMap>(world.area.x_min_m, world.area.x_max_m, world.area.y_min_m,
                                                          world.area.y_max_m, map_config));
      }
      const core::GridGeometry& g = maps.front()->grid().geometry();
      const core::OccupancyGrid truth = sim::rasterize_obstacles(snap, g);
      std::vector<std::uint8_t> seen(g.cells(), 0);
      const auto poses = flight_poses(altitudes[hi], frames);
      for (const auto& T : poses) mark_seen(g, truth, rc.intrinsics, T, seen);
      std::vector<std::uint8_t> near_wall(g.cells(), 0);
      for (int iy = 0; iy < g.size_y; ++iy) {
        for (int ix = 0; ix < g.size_x; ++ix)
          near_wall[g.index(ix, iy)] = snap.distance_to_obstacles(g.centre(ix, iy)) <= 1.0;
      }
      for (std::size_t f = 0; f < poses.size(); ++f) {
        const sim::RenderedFrame r = renderer.render(world, snap, poses[f], 0.1 * f, f);
        msg::CameraFrame m;
        sim::fill_camera_frame(r, rc, poses[f], true, m);
        uav::Frame frame;
        if (const auto why = uav::frame_from_message(m, frame)) {
          std::fprintf(stderr, "frame refused: %s\n", why->c_str());
          return 1;
        }
        for (std::size_t k = 0; k < kinds.size(); ++k) {
          const uav::PerceptionResult res = pipelines[k]->process(frame);
          msg::ObstacleCloud cloud;
          uav::fill_cloud(res, base.voxel_m, cloud);
          usv::CloudInput in = usv::cloud_input_of(cloud, map_config.min_point_height_m);
          if (no_misses) in.observed_region_m.clear();
          maps[k]->add_cloud(in);
        }
      }
      for (std::size_t k = 0; k < kinds.size(); ++k) {
        maps[k]->update_distance_field();
        results[k][wi][hi] = measure(maps[k]->grid(), maps[k]->distance_field(), truth, seen, near_wall, widths[wi]);
      }
      if (hi == 0) {
        core::DistanceField field(g, map_config.max_distance_m, true);
        field.compute(truth);
        truth_rows[wi] = measure(truth, field, truth, seen, near_wall, widths[wi]);
      }
    }
  }

  std::printf("True obstacles (the map a perfect sensor gives)\n\n| gap | mapped width | clearance | passable |\n");
  std::printf("|---|---|---|---|\n");
  for (std::size_t wi = 0; wi < widths.size(); ++wi) {
    const GapResult& r = truth_rows[wi];
    std::printf("| %.0f m | %.2f m | %.2f m | %s |\n", widths[wi], r.width_m, r.clearance_m,
                r.passable() ? "yes" : "no");
  }
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    std::printf("\n%s segmenter\n\n", kinds[k].c_str());
    std::printf(
        "| gap | altitude | mapped width | clearance | passable | wall recall | false area, <= 1 m of a wall | "
        "false area, farther |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    double recall_sum = 0.0, false_sum = 0.0, far_sum = 0.0;
    int n = 0;
    for (std::size_t wi = 0; wi < widths.size(); ++wi) {
      for (std::size_t hi = 0; hi < altitudes.size(); ++hi) {
        const GapResult& r = results[k][wi][hi];
        std::printf("| %.0f m | %.0f m | %.2f m | %.2f m | %s | %.3f | %.1f m² | %.1f m² |\n", widths[wi],
                    altitudes[hi], r.width_m, r.clearance_m, r.passable() ? "yes" : "**no**", r.recall, r.false_area_m2,
                    r.false_far_area_m2);
        recall_sum += r.recall;
        false_sum += r.false_area_m2;
        far_sum += r.false_far_area_m2;
        ++n;
      }
    }
    std::printf("\n%s: mean wall recall %.3f, mean false area %.1f m² within 1 m of a wall, %.1f m² farther\n",
                kinds[k].c_str(), recall_sum / n, false_sum / n, far_sum / n);
  }
  std::printf("\n(%.1f s)\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return 0;
}
