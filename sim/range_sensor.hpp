// The USV's own low-mounted range sensor (a small lidar or radar about 1 m
// above the water): horizontal beams ray-cast against the obstacles, so a
// near obstacle hides what is behind it and an obstacle lower than the
// sensor is not seen at all. What the USV sees without the UAV.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "shared/core/otter_model.hpp"
#include "sim/world.hpp"

namespace tandem::sim {

struct RangeSensorConfig {
  double height_m = 1.0;          // above the water
  double forward_offset_m = 0.5;  // ahead of the hull's origin
  double range_min_m = 0.5;
  double range_max_m = 40.0;
  double field_of_view_rad = M_PI;  // centred on the bow
  int beams = 181;
  double range_noise_stddev_m = 0.02;
};

struct RangeScanData {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double height_m = 0.0;
  double heading_rad = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;  // +inf: no return within range_max_m
};

class RangeSensor {
 public:
  RangeSensor(const RangeSensorConfig& config, std::uint64_t seed);
  RangeScanData scan(const WorldSnapshot& world, const core::HullState& vessel);

 private:
  RangeSensorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace tandem::sim
