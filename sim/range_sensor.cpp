#include "sim/range_sensor.hpp"

#include <cmath>
#include <limits>

namespace tandem::sim {

RangeSensor::RangeSensor(const RangeSensorConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed), noise_(0.0, config.range_noise_stddev_m) {}

RangeScanData RangeSensor::scan(const WorldSnapshot& world, const core::HullState& vessel) {
  RangeScanData scan;
  const double psi = vessel(2);
  scan.origin_x_m = vessel(0) + config_.forward_offset_m * std::cos(psi);
  scan.origin_y_m = vessel(1) + config_.forward_offset_m * std::sin(psi);
  scan.height_m = config_.height_m;
  scan.heading_rad = psi;
  scan.angle_min_rad = -0.5 * config_.field_of_view_rad;
  scan.angle_increment_rad = config_.beams > 1 ? config_.field_of_view_rad / (config_.beams - 1) : 0.0;
  scan.range_min_m = config_.range_min_m;
  scan.range_max_m = config_.range_max_m;
  scan.ranges_m.assign(static_cast<std::size_t>(config_.beams), std::numeric_limits<float>::infinity());

  const Eigen::Vector3d origin(scan.origin_x_m, scan.origin_y_m, -config_.height_m);
  for (int i = 0; i < config_.beams; ++i) {
    const double a = psi + scan.angle_min_rad + i * scan.angle_increment_rad;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    const auto hit = world.raycast_obstacles(origin, dir, config_.range_max_m);
    if (!hit) continue;
    const double r = hit->distance_m + (config_.range_noise_stddev_m > 0 ? noise_(rng_) : 0.0);
    if (r >= config_.range_min_m && r <= config_.range_max_m) {
      scan.ranges_m[static_cast<std::size_t>(i)] = static_cast<float>(r);
    }
  }
  return scan;
}

}  // namespace tandem::sim
