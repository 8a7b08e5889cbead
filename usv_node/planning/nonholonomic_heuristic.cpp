#include "usv_node/planning/nonholonomic_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "usv_node/planning/dubins_curve.hpp"
#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {

PointCurve cs_curve_to_point(const Pose2& from, double x_m, double y_m, double radius_m, int side) {
  // The point in the body frame of `from` (x ahead, y to starboard), mirrored
  // for a port turn so that the turn is always towards +y.
  const double c = std::cos(from.psi_rad), s = std::sin(from.psi_rad);
  const double dx = x_m - from.x_m, dy = y_m - from.y_m;
  const double bx = c * dx + s * dy;
  const double by = side * (-s * dx + c * dy);
  // Turning circle centre (0, R). On the circle the hull is at
  // centre + R (sin phi, -cos phi) heading phi; the tangent from there passes
  // through the point when angle(point - centre) = phi - atan2(R, t).
  const double ey = by - radius_m;
  const double d2 = bx * bx + ey * ey;
  PointCurve curve;
  if (d2 < radius_m * radius_m) return curve;
  const double t = std::sqrt(d2 - radius_m * radius_m);
  double phi = std::atan2(ey, bx) + std::atan2(radius_m, t);
  phi = std::fmod(phi, kTwoPi);
  if (phi < 0.0) phi += kTwoPi;
  curve.exists = true;
  curve.length_m = radius_m * phi + t;
  curve.final_heading_rad = wrap_angle(from.psi_rad + side * phi);
  return curve;
}

NonholonomicHeuristic::NonholonomicHeuristic(ompl::base::StateSpacePtr space, MotionModelKind kind, double radius_m)
    : space_(std::move(space)), kind_(kind), radius_m_(radius_m) {
  from_ = space_->allocState();
  to_ = space_->allocState();
}

NonholonomicHeuristic::~NonholonomicHeuristic() {
  space_->freeState(from_);
  space_->freeState(to_);
}

void NonholonomicHeuristic::set_goal(const PlanGoal& goal) { goal_ = goal; }

double NonholonomicHeuristic::curve_length(const Pose2& from, const Pose2& to) const {
  if (kind_ == MotionModelKind::kDubins) return dubins_length(from, to, radius_m_);
  to_state(from, from_);
  to_state(to, to_);
  return space_->distance(from_, to_);
}

double NonholonomicHeuristic::heading_free_bound(const Pose2& pose) const {
  const double gx = goal_.pose.x_m, gy = goal_.pose.y_m;
  const double tol = goal_.tolerance_m;
  const double straight = std::max(0.0, std::hypot(gx - pose.x_m, gy - pose.y_m) - tol);
  if (kind_ != MotionModelKind::kDubins || straight <= 0.0) return straight;
  // Both turning circles must leave the whole goal disc outside.
  const double c = std::cos(pose.psi_rad), s = std::sin(pose.psi_rad);
  for (int side : {1, -1}) {
    // Centre of the turning circle: R to the side of the hull (body y).
    const double cx = pose.x_m - side * s * radius_m_;
    const double cy = pose.y_m + side * c * radius_m_;
    if (std::hypot(gx - cx, gy - cy) < radius_m_ + tol) return straight;
  }
  const PointCurve starboard = cs_curve_to_point(pose, gx, gy, radius_m_, 1);
  const PointCurve port = cs_curve_to_point(pose, gx, gy, radius_m_, -1);
  const double shortest = std::min(starboard.length_m, port.length_m);
  return std::max(straight, shortest - tol);
}

double NonholonomicHeuristic::cost_to_go(const Pose2& pose) const {
  if (goal_.heading_free) return heading_free_bound(pose);
  return curve_length(pose, goal_.pose);
}

}  // namespace tandem::usv
