// What a perfect perception would publish: the true obstacles inside the
// camera's footprint on the water, sampled on a regular grid, each point
// tagged with the obstacle it belongs to. Used to run the USV side before
// (or instead of) the trained segmentation, and as the reference when
// evaluating it.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "sim/camera_renderer.hpp"
#include "sim/world.hpp"

namespace tandem::sim {

struct OracleCloud {
  std::vector<Eigen::Vector3f> points_m;           // world NED, at the obstacle's top
  std::vector<std::uint32_t> cluster_ids;          // obstacle index
  std::vector<Eigen::Vector2d> observed_region_m;  // the camera footprint on the water
};

// The camera's footprint on the water (shared with the perception).
using core::camera_footprint;

OracleCloud oracle_cloud(const WorldSnapshot& world, const std::vector<Eigen::Vector2d>& region, double spacing_m);

}  // namespace tandem::sim
