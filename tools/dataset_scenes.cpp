#include "tools/dataset_scenes.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace tandem::dataset {

namespace {

constexpr double kPi = 3.14159265358979323846;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
int uniform_int(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

std::array<std::uint8_t, 3> colour(Rng& rng, int r, int g, int b, int spread) {
  auto c = [&](int v) { return static_cast<std::uint8_t>(std::clamp(v + uniform_int(rng, -spread, spread), 0, 255)); };
  return {c(r), c(g), c(b)};
}

// A boat-shaped footprint: a rectangle with a pointed bow, along yaw.
std::vector<Eigen::Vector2d> boat_footprint(const Eigen::Vector2d& c, double length, double beam, double yaw) {
  const std::vector<Eigen::Vector2d> local = {{-0.5 * length, -0.5 * beam},
                                              {0.25 * length, -0.5 * beam},
                                              {0.5 * length, 0.0},
                                              {0.25 * length, 0.5 * beam},
                                              {-0.5 * length, 0.5 * beam}};
  std::vector<Eigen::Vector2d> out;
  const Eigen::Rotation2Dd rot(yaw);
  for (const auto& p : local) out.push_back(c + rot * p);
  return out;
}

}  // namespace

sim::World make_terrain(Rng& rng) {
  sim::World w;
  w.area = {0.0, 200.0, 0.0, 200.0};
  // A shoreline along one side, jagged, with a random depth into the area.
  if (uniform(rng, 0, 1) < 0.6) {
    const int side = uniform_int(rng, 0, 3);
    const double depth = uniform(rng, 15.0, 60.0);
    std::vector<Eigen::Vector2d> edge;
    for (double s = -20.0; s <= 220.0; s += uniform(rng, 6.0, 18.0)) {
      edge.emplace_back(s, depth + uniform(rng, -8.0, 8.0));
    }
    std::vector<Eigen::Vector2d> poly = edge;
    poly.emplace_back(220.0, -40.0);
    poly.emplace_back(-20.0, -40.0);
    std::reverse(poly.begin(), poly.end());  // keep a consistent winding
    for (auto& p : poly) {
      const Eigen::Vector2d q = p;
      switch (side) {
        case 0:
          p = q;
          break;  // along y = 0
        case 1:
          p = {q.x(), 200.0 - q.y()};
          break;  // along y = 200
        case 2:
          p = {q.y(), q.x()};
          break;  // along x = 0
        default:
          p = {200.0 - q.y(), q.x()};
          break;  // along x = 200
      }
    }
    sim::Obstacle o;
    o.name = "shore";
    o.kind = sim::ObstacleKind::kShoreline;
    o.footprint_m = poly;
    o.height_m = uniform(rng, 1.0, 4.0);
    o.colour_rgb = colour(rng, 120, 105, 80, 25);
    w.obstacles.push_back(o);
  }
  const int blocks = uniform_int(rng, 5, 40);
  for (int i = 0; i < blocks; ++i) {
    sim::Obstacle o;
    o.name = "block" + std::to_string(i);
    o.kind = sim::ObstacleKind::kBlock;
    const Eigen::Vector2d c(uniform(rng, 5, 195), uniform(rng, 5, 195));
    o.footprint_m = sim::box_footprint(c, uniform(rng, 1.5, 12.0), uniform(rng, 1.5, 12.0), uniform(rng, 0, kPi));
    o.height_m = uniform(rng, 0.5, 6.0);
    const int grey = uniform_int(rng, 70, 200);
    o.colour_rgb = colour(rng, grey + 10, grey, grey - 15, 20);
    w.obstacles.push_back(o);
  }
  const int piers = uniform_int(rng, 0, 4);
  for (int i = 0; i < piers; ++i) {
    sim::Obstacle o;
    o.name = "pier" + std::to_string(i);
    o.kind = sim::ObstacleKind::kPier;
    const Eigen::Vector2d c(uniform(rng, 10, 190), uniform(rng, 10, 190));
    o.footprint_m = sim::box_footprint(c, uniform(rng, 10.0, 40.0), uniform(rng, 1.5, 4.0), uniform(rng, 0, kPi));
    o.height_m = uniform(rng, 0.6, 1.8);
    o.colour_rgb = colour(rng, 130, 95, 60, 30);
    w.obstacles.push_back(o);
  }
  const int boats = uniform_int(rng, 0, 8);
  const std::array<std::array<int, 3>, 6> hulls = {
      {{230, 230, 225}, {180, 40, 35}, {40, 60, 140}, {240, 200, 60}, {60, 120, 70}, {30, 30, 35}}};
  for (int i = 0; i < boats; ++i) {
    sim::Obstacle o;
    o.name = "boat" + std::to_string(i);
    o.kind = sim::ObstacleKind::kBoat;
    const Eigen::Vector2d c(uniform(rng, 10, 190), uniform(rng, 10, 190));
    const double length = uniform(rng, 3.0, 14.0);
    o.footprint_m = boat_footprint(c, length, length * uniform(rng, 0.3, 0.45), uniform(rng, 0, 2 * kPi));
    o.height_m = uniform(rng, 0.6, 2.5);
    const auto& h = hulls[static_cast<std::size_t>(uniform_int(rng, 0, 5))];
    o.colour_rgb = colour(rng, h[0], h[1], h[2], 20);
    w.obstacles.push_back(o);
  }
  return w;
}

sim::Appearance random_appearance(Rng& rng) {
  sim::Appearance a;
  a.sun_azimuth_rad = uniform(rng, 0, 2 * kPi);
  a.sun_elevation_rad = uniform(rng, 0.3, 1.5);
  const double sun = uniform(rng, 0.6, 1.2);
  a.sun_rgb = {sun, sun * uniform(rng, 0.9, 1.0), sun * uniform(rng, 0.8, 0.95)};
  const double amb = uniform(rng, 0.2, 0.45);
  a.ambient_rgb = {amb * 0.85, amb * 0.95, amb * 1.1};
  a.water_rgb = {uniform(rng, 0.03, 0.15), uniform(rng, 0.12, 0.3), uniform(rng, 0.15, 0.32)};
  a.water_alt_rgb = {uniform(rng, 0.08, 0.2), uniform(rng, 0.15, 0.25), uniform(rng, 0.08, 0.15)};
  a.water_alt_mix = uniform(rng, 0.0, 0.7);
  a.water_texture_strength = uniform(rng, 0.1, 0.4);
  a.wave_length_m = uniform(rng, 1.0, 5.0);
  a.wave_slope = uniform(rng, 0.03, 0.25);
  a.wave_direction_rad = uniform(rng, 0, 2 * kPi);
  a.glare_strength = uniform(rng, 0.5, 3.5);
  a.glare_shininess = uniform(rng, 100.0, 600.0);
  a.brightness = uniform(rng, 0.7, 1.3);
  a.cloud_cover = uniform(rng, 0.0, 0.8);
  a.cloud_shadow_strength = uniform(rng, 0.1, 0.5);
  a.vignetting = uniform(rng, 0.1, 0.35);
  a.noise_stddev = uniform(rng, 1.0, 5.0);
  a.cast_shadows = uniform(rng, 0, 1) < 0.9;
  return a;
}

Eigen::Isometry3d swayed_nadir_pose(const Eigen::Vector3d& position_ned_m, double yaw_rad, double roll_rad,
                                    double pitch_rad) {
  return sim::nadir_camera_pose(position_ned_m, yaw_rad) * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX());
}

CameraDraw random_camera(Rng& rng, const sim::Area& a, double altitude_min_m, double altitude_max_m,
                         double max_sway_rad) {
  CameraDraw d;
  d.altitude_m = uniform(rng, altitude_min_m, altitude_max_m);
  d.roll_rad = uniform(rng, -max_sway_rad, max_sway_rad);
  d.pitch_rad = uniform(rng, -max_sway_rad, max_sway_rad);
  d.yaw_rad = uniform(rng, -kPi, kPi);
  const Eigen::Vector3d pos(uniform(rng, a.x_min_m + 10, a.x_max_m - 10), uniform(rng, a.y_min_m + 10, a.y_max_m - 10),
                            -d.altitude_m);
  d.T_world_camera = swayed_nadir_pose(pos, d.yaw_rad, d.roll_rad, d.pitch_rad);
  return d;
}

void render_split(const SplitSpec& spec, const std::function<void(const LabelledFrame&)>& sink) {
  namespace fs = std::filesystem;
  const std::uint64_t base = spec.seed * 1000000ULL + (spec.test ? 500000ULL : 0ULL);
  std::vector<std::pair<std::string, sim::World>> terrains;
  for (int s = 0; s < spec.scenes; ++s) {
    Rng rng(base + static_cast<std::uint64_t>(s));
    terrains.emplace_back("random" + std::to_string(base + static_cast<std::uint64_t>(s)), make_terrain(rng));
  }
  if (spec.test && !spec.scenarios_dir.empty()) {
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(spec.scenarios_dir)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
    }
    std::vector<std::pair<std::string, sim::World>> scenario_terrains;
    for (const auto& f : files) {
      const sim::Scenario sc = sim::load_scenario(f);
      scenario_terrains.emplace_back("scenario:" + sc.name, sc.world);
    }
    std::sort(scenario_terrains.begin(), scenario_terrains.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    terrains.insert(terrains.end(), scenario_terrains.begin(), scenario_terrains.end());
  }
  for (std::size_t t = 0; t < terrains.size(); ++t) {
    const sim::World& world = terrains[t].second;
    Rng rng(base + 100000ULL + t);
    sim::CameraRendererConfig cfg;
    cfg.appearance = random_appearance(rng);
    const sim::CameraRenderer renderer(cfg, base + 200000ULL + t);
    const double time_s = std::uniform_real_distribution<double>(0.0, 100.0)(rng);
    const sim::WorldSnapshot snapshot = world.at(time_s);
    for (int f = 0; f < spec.frames_per_scene; ++f) {
      LabelledFrame out;
      out.camera = random_camera(rng, world.area, 15.0, 60.0, 6.0 * kPi / 180.0);
      out.time_s = time_s + 0.1 * f;
      const sim::RenderedFrame r =
          renderer.render(world, snapshot, out.camera.T_world_camera, out.time_s, static_cast<std::uint64_t>(f));
      cv::resize(r.rgb, out.rgb, cv::Size(spec.width_px, spec.height_px), 0, 0, cv::INTER_AREA);
      cv::resize(r.label, out.label, cv::Size(spec.width_px, spec.height_px), 0, 0, cv::INTER_NEAREST);
      out.intrinsics = cfg.intrinsics;
      out.world = &world;
      out.terrain = terrains[t].first;
      out.sun_elevation_rad = cfg.appearance.sun_elevation_rad;
      out.terrain_index = t;
      out.terrain_count = terrains.size();
      out.last_of_terrain = f + 1 == spec.frames_per_scene;
      sink(out);
    }
  }
}

}  // namespace tandem::dataset
