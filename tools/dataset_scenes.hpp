// The labelled scenes the segmentation network is trained and tested on:
// random terrains (blocks, piers, a shoreline, boats) under random looks
// (sky, sun, clouds, water, waves, glare, exposure, noise), seen by a nadir
// camera on a swaying UAV. Shared by render_dataset (the data set), the
// perception benchmark and the tests, so all of them see the same kind of
// frames; the seeds decide which.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <random>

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

}  // namespace tandem::dataset
