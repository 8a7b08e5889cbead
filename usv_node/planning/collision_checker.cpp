#include "usv_node/planning/collision_checker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tandem::usv {

namespace {
// Lipschitz constant of the bilinear interpolation of an exact EDT.
constexpr double kFieldLipschitz = 1.41421356237309505;
}  // namespace

GridCollisionChecker::GridCollisionChecker(const core::DistanceField& field, double inflation_radius_m,
                                           double min_step_m)
    : field_(&field), radius_m_(inflation_radius_m), min_half_step_m_(0.5 * min_step_m) {
  if (!(inflation_radius_m > 0.0) || !(min_step_m > 0.0)) {
    throw std::invalid_argument("GridCollisionChecker: radius and step must be positive");
  }
  const core::GridGeometry& g = field.geometry();
  x_max_m_ = g.origin_x_m + g.size_x * g.resolution_m;
  y_max_m_ = g.origin_y_m + g.size_y * g.resolution_m;
}

bool GridCollisionChecker::inside(double x_m, double y_m) const {
  const core::GridGeometry& g = geometry();
  return x_m >= g.origin_x_m && y_m >= g.origin_y_m && x_m < x_max_m_ && y_m < y_max_m_;
}

double GridCollisionChecker::edge_distance(double x_m, double y_m) const {
  const core::GridGeometry& g = geometry();
  return std::min(std::min(x_m - g.origin_x_m, x_max_m_ - x_m), std::min(y_m - g.origin_y_m, y_max_m_ - y_m));
}

double GridCollisionChecker::clearance(double x_m, double y_m) const {
  if (!inside(x_m, y_m)) return -radius_m_;
  return field_->distance(x_m, y_m) - radius_m_;
}

bool GridCollisionChecker::segment_valid(const PathSegment& segment, double* min_clearance_m) const {
  // Each look-up at s with clearance c covers [s - r, s + r], r = c / sqrt(2)
  // (and no further than the map's edge): the next look-up goes to s + r, so
  // the covered stretches overlap; r must stay above min_half_step.
  double lowest = radius_m_ * 1e9;
  double s = 0.0;
  for (;;) {
    const Pose2 p = segment.pose_at(s);
    if (!inside(p.x_m, p.y_m)) return false;
    const double c = field_->distance(p.x_m, p.y_m) - radius_m_;
    lowest = std::min(lowest, c);
    const double reach = std::min(c / kFieldLipschitz, edge_distance(p.x_m, p.y_m));
    if (reach < min_half_step_m_) return false;
    if (s + reach >= segment.length_m) break;
    s += reach;
  }
  if (min_clearance_m) *min_clearance_m = lowest;
  return true;
}

bool GridCollisionChecker::path_valid(const Path& path) const {
  for (const auto& seg : path.segments()) {
    if (!segment_valid(seg)) return false;
  }
  return true;
}

}  // namespace tandem::usv
