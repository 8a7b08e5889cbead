// The labelled scenes the segmentation network is trained and tested on:
// random terrains (blocks, piers, a shoreline, boats) under random looks
// (sky, sun, clouds, water, waves, glare, exposure, noise), seen by a nadir
// camera on a swaying UAV. Shared by render_dataset (the data set), the
// perception benchmark and the tests, so all of them see the same kind of
// frames; the seeds decide which.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "sim/camera_renderer.hpp"
#include "sim/world.hpp"

namespace tandem::dataset {

using Rng = std::mt19937_64;

// A random terrain in [0, 200] x [0, 200] m.
sim::World make_terrain(Rng& rng);
// A random sky, water and camera look.
sim::Appearance random_appearance(Rng& rng);

struct CameraDraw {
  double altitude_m = 30.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};
// A nadir camera over `area` (10 m inside its edges) at altitude in
// [altitude_min_m, altitude_max_m], roll and pitch up to max_sway_rad, any yaw.
CameraDraw random_camera(Rng& rng, const sim::Area& area, double altitude_min_m, double altitude_max_m,
                         double max_sway_rad);
// The camera at a given altitude and sway over a point.
Eigen::Isometry3d swayed_nadir_pose(const Eigen::Vector3d& position_ned_m, double yaw_rad, double roll_rad,
                                    double pitch_rad);

// A split of the data set. Disjoint seed ranges: the training split's
// terrains and looks come from seed * 1e6 + scene, the test split's from a
// range offset by 5e5; the test split also renders every scenario file of
// scenarios_dir (terrains training never shows). Frames are rendered at the
// simulator's 640 x 480 (a nadir camera at 15 to 60 m, up to 6 deg of roll
// and pitch, any yaw) and reduced to width x height: the image by area
// averaging (what uav_node does), the label by nearest neighbour.
struct SplitSpec {
  bool test = false;
  int scenes = 150;
  int frames_per_scene = 8;
  std::uint64_t seed = 1;
  int width_px = 320;
  int height_px = 240;
  std::string scenarios_dir;  // test split only; empty: none
};

struct LabelledFrame {
  cv::Mat rgb;                        // CV_8UC3 RGB at the split's size
  cv::Mat label;                      // CV_8UC1, 1 obstacle, 0 water, at the split's size
  sim::PinholeIntrinsics intrinsics;  // of the 640 x 480 render
  CameraDraw camera;
  const sim::World* world = nullptr;  // valid during the callback
  double time_s = 0.0;
  std::string terrain;  // "random<seed>" or "scenario:<name>"
  double sun_elevation_rad = 0.0;
  std::size_t terrain_index = 0;
  std::size_t terrain_count = 0;
  bool last_of_terrain = false;
};

// Renders the split, frame by frame, into `sink` (deterministic).
void render_split(const SplitSpec& spec, const std::function<void(const LabelledFrame&)>& sink);

}  // namespace tandem::dataset
