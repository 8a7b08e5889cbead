// render_dataset: the segmentation network's labelled images, rendered with
// the simulator's own camera (sim/camera_renderer.hpp).
//
//   render_dataset --out DIR --split train|test --scenes N [--frames-per-scene K]
//                  [--seed S] [--width W --height H]
//
// Each scene is a terrain made up at random (seeded): concrete blocks, piers,
// a shoreline with banks and vegetation, and boats, in a 200 m x 200 m area,
// seen under a random sky (sun azimuth and elevation, clouds), water (colour,
// silt, waves, glare), exposure and sensor noise. The test split also renders
// the scenario files of config/scenarios/ (terrains the training split never
// shows) and uses its own seeds, disjoint from the training split's. Every
// frame is a nadir camera on a UAV at 15 to 60 m with up to 6 deg of roll and
// pitch sway and any yaw, rendered at the simulator's 640 x 480 and reduced
// to W x H (the network's input size): the RGB image by area averaging (what
// uav_node does), the label by nearest neighbour.
//
// Writes DIR/images/NNNNNN.png (RGB), DIR/labels/NNNNNN.png (0 water,
// 1 obstacle) and DIR/frames.csv (one line per frame: what it shows).
#include <CLI/CLI.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "sim/camera_renderer.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "tools/dataset_scenes.hpp"

namespace {

using namespace tandem;
constexpr double kPi = 3.14159265358979323846;

struct Options {
  std::string out;
  std::string split = "train";
  int scenes = 100;
  int frames_per_scene = 8;
  std::uint64_t seed = 1;
  int width = 320;
  int height = 240;
  std::string scenarios_dir;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"render_dataset: labelled downward camera images for the segmentation network"};
  app.add_option("--out", o.out, "output folder")->required();
  app.add_option("--split", o.split, "train or test (the test split also renders config/scenarios/)")
      ->check(CLI::IsMember({"train", "test"}));
  app.add_option("--scenes", o.scenes, "random terrains")->check(CLI::PositiveNumber);
  app.add_option("--frames-per-scene", o.frames_per_scene, "frames of each terrain")->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "base seed (the splits use disjoint seed ranges)");
  app.add_option("--width", o.width, "output width (the network's input)")->check(CLI::PositiveNumber);
  app.add_option("--height", o.height, "output height")->check(CLI::PositiveNumber);
  app.add_option("--scenarios", o.scenarios_dir, "scenario folder for the test split")->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);

  namespace fs = std::filesystem;
  fs::create_directories(fs::path(o.out) / "images");
  fs::create_directories(fs::path(o.out) / "labels");
  std::ofstream csv(fs::path(o.out) / "frames.csv");
  csv << "frame,split,terrain,altitude_m,roll_deg,pitch_deg,yaw_deg,sun_elevation_deg,obstacle_share\n";

  dataset::SplitSpec spec;
  spec.test = o.split == "test";
  spec.scenes = o.scenes;
  spec.frames_per_scene = o.frames_per_scene;
  spec.seed = o.seed;
  spec.width_px = o.width;
  spec.height_px = o.height;
  spec.scenarios_dir = o.scenarios_dir;
  int frame = 0;
  dataset::render_split(spec, [&](const dataset::LabelledFrame& f) {
    cv::Mat bgr;
    cv::cvtColor(f.rgb, bgr, cv::COLOR_RGB2BGR);
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", frame);
    cv::imwrite((fs::path(o.out) / "images" / name).string(), bgr);
    cv::imwrite((fs::path(o.out) / "labels" / name).string(), f.label);
    const double share = cv::mean(f.label)[0];
    csv << frame << ',' << o.split << ',' << f.terrain << ',' << f.camera.altitude_m << ','
        << f.camera.roll_rad * 180 / kPi << ',' << f.camera.pitch_rad * 180 / kPi << ',' << f.camera.yaw_rad * 180 / kPi
        << ',' << f.sun_elevation_rad * 180 / kPi << ',' << share << '\n';
    ++frame;
    if (f.last_of_terrain && ((f.terrain_index + 1) % 20 == 0 || f.terrain_index + 1 == f.terrain_count)) {
      std::printf("%s: %zu / %zu terrains, %d frames\n", o.split.c_str(), f.terrain_index + 1, f.terrain_count, frame);
      std::fflush(stdout);
    }
  });
  return 0;
}
