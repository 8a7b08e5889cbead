#include "usv_node/input_validation.hpp"

#include <cmath>

namespace tandem::usv {

namespace {

bool inside(const OperatingArea& a, double x, double y, double margin) {
  return x >= a.x_min_m - margin && x <= a.x_max_m + margin && y >= a.y_min_m - margin && y <= a.y_max_m + margin;
}

}  // namespace

const char* check_cloud(const CloudView& cloud, const InputLimits& limits, const OperatingArea& area,
                        std::int64_t now_ns) {
  if (cloud.frame_id != limits.frame_id) return "wrong_frame";
  if (cloud.xyz_count % 3 != 0) return "malformed";
  if (cloud.xyz_count / 3 > limits.max_cloud_points) return "too_many_points";
  for (std::size_t i = 0; i < cloud.xyz_count; i += 3) {
    const float x = cloud.xyz[i], y = cloud.xyz[i + 1], z = cloud.xyz[i + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return "non_finite";
    if (!inside(area, x, y, limits.area_margin_m)) return "outside_area";
  }
  // Compared as doubles: a stamp from a hostile peer may be any 64-bit value.
  const double age_s = (static_cast<double>(now_ns) - static_cast<double>(cloud.stamp_ns)) * 1e-9;
  if (age_s > limits.max_cloud_age_s) return "stale";
  if (age_s < -limits.max_future_s) return "future";
  return nullptr;
}

const char* check_goal(const std::string& frame_id, double x_m, double y_m, double psi_rad, double tolerance_m,
                       double cruise_speed_mps, const InputLimits& limits, const OperatingArea& area) {
  if (frame_id != limits.frame_id) return "wrong_frame";
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(psi_rad) || !std::isfinite(tolerance_m) ||
      !std::isfinite(cruise_speed_mps)) {
    return "non_finite";
  }
  if (!inside(area, x_m, y_m, 0.0)) return "outside_area";
  return nullptr;
}

const char* check_area(const OperatingArea& a, double map_bytes, double max_map_bytes) {
  if (!std::isfinite(a.x_min_m) || !std::isfinite(a.x_max_m) || !std::isfinite(a.y_min_m) ||
      !std::isfinite(a.y_max_m) || a.x_max_m <= a.x_min_m || a.y_max_m <= a.y_min_m) {
    return "bad_area";
  }
  if (!(map_bytes <= max_map_bytes)) return "area_too_large";
  return nullptr;
}

const std::vector<std::string>& cloud_refusal_reasons() {
  static const std::vector<std::string> reasons = {"wrong_frame",  "malformed", "too_many_points", "non_finite",
                                                   "outside_area", "stale",     "future"};
  return reasons;
}

const std::vector<std::string>& goal_refusal_reasons() {
  static const std::vector<std::string> reasons = {"wrong_frame", "non_finite", "outside_area", "bad_area",
                                                   "area_too_large"};
  return reasons;
}

}  // namespace tandem::usv
