#include "usv_node/planning/dubins_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {

namespace ob = ompl::base;

namespace {
// OMPL's tolerances: a start and goal this close (in radii and radians) are
// one pose; angles within half of it of 2 pi wrap to 0; a square-root
// argument down to kDubinsZero is rounding (a pure arc gives exactly 0 and
// computes to either side of it) and counts as 0.
constexpr double kDubinsEps = 1e-6;
constexpr double kDubinsZero = -1e-7;

double mod2pi(double x) {
  if (x < 0.0 && x > kDubinsZero) return 0.0;
  double m = x - kTwoPi * std::floor(x / kTwoPi);
  if (kTwoPi - m < 0.5 * kDubinsEps) m = 0.0;
  return m;
}

struct Trig {
  double ca, sa, cb, sb;
};

// The six words (Shkel & Lumelsky 2001, as OMPL writes them). A word exists
// when its square-root (or arc-cosine) argument is in range.
DubinsWord lsl(double d, double alpha, double beta, const Trig& c) {
  const double tmp = 2.0 + d * d - 2.0 * (c.ca * c.cb + c.sa * c.sb - d * (c.sa - c.sb));
  if (tmp < kDubinsZero) return {};
  const double theta = std::atan2(c.cb - c.ca, d + c.sa - c.sb);
  return {0, mod2pi(-alpha + theta), std::sqrt(std::max(tmp, 0.0)), mod2pi(beta - theta)};
}
DubinsWord rsr(double d, double alpha, double beta, const Trig& c) {
  const double tmp = 2.0 + d * d - 2.0 * (c.ca * c.cb + c.sa * c.sb - d * (c.sb - c.sa));
  if (tmp < kDubinsZero) return {};
  const double theta = std::atan2(c.ca - c.cb, d - c.sa + c.sb);
  return {1, mod2pi(alpha - theta), std::sqrt(std::max(tmp, 0.0)), mod2pi(-beta + theta)};
}
DubinsWord rsl(double d, double alpha, double beta, const Trig& c) {
  const double tmp = d * d - 2.0 + 2.0 * (c.ca * c.cb + c.sa * c.sb - d * (c.sa + c.sb));
  if (tmp < kDubinsZero) return {};
  const double p = std::sqrt(std::max(tmp, 0.0));
  const double theta = std::atan2(c.ca + c.cb, d - c.sa - c.sb) - std::atan2(2.0, p);
  return {2, mod2pi(alpha - theta), p, mod2pi(beta - theta)};
}
DubinsWord lsr(double d, double alpha, double beta, const Trig& c) {
  const double tmp = -2.0 + d * d + 2.0 * (c.ca * c.cb + c.sa * c.sb + d * (c.sa + c.sb));
  if (tmp < kDubinsZero) return {};
  const double p = std::sqrt(std::max(tmp, 0.0));
  const double theta = std::atan2(-c.ca - c.cb, d + c.sa + c.sb) - std::atan2(-2.0, p);
  return {3, mod2pi(-alpha + theta), p, mod2pi(-beta + theta)};
}
DubinsWord rlr(double d, double alpha, double beta, const Trig& c) {
  const double tmp = 0.125 * (6.0 - d * d + 2.0 * (c.ca * c.cb + c.sa * c.sb + d * (c.sa - c.sb)));
  if (std::abs(tmp) >= 1.0) return {};
  const double p = kTwoPi - std::acos(tmp);
  const double theta = std::atan2(c.ca - c.cb, d - c.sa + c.sb);
  const double t = mod2pi(alpha - theta + 0.5 * p);
  return {4, t, p, mod2pi(alpha - beta - t + p)};
}
DubinsWord lrl(double d, double alpha, double beta, const Trig& c) {
  const double tmp = 0.125 * (6.0 - d * d + 2.0 * (c.ca * c.cb + c.sa * c.sb - d * (c.sa - c.sb)));
  if (std::abs(tmp) >= 1.0) return {};
  const double p = kTwoPi - std::acos(tmp);
  const double theta = std::atan2(-c.ca + c.cb, d + c.sa - c.sb);
  const double t = mod2pi(-alpha + theta + 0.5 * p);
  return {5, t, p, mod2pi(beta - alpha - t + p)};
}

double segment_rate(ob::DubinsStateSpace::DubinsPathSegmentType type, double radius_m) {
  switch (type) {
    case ob::DubinsStateSpace::DUBINS_LEFT:
      return 1.0 / radius_m;
    case ob::DubinsStateSpace::DUBINS_RIGHT:
      return -1.0 / radius_m;
    default:
      return 0.0;
  }
}
}  // namespace

double DubinsWord::length() const { return type < 0 ? std::numeric_limits<double>::infinity() : t + p + q; }

DubinsWord shortest_dubins_word(double d, double alpha, double beta) {
  if (d < kDubinsEps && std::abs(alpha - beta) < kDubinsEps) return {0, 0.0, d, 0.0};
  const Trig c{std::cos(alpha), std::sin(alpha), std::cos(beta), std::sin(beta)};
  DubinsWord best;
  for (const DubinsWord& w : {lsl(d, alpha, beta, c), rsr(d, alpha, beta, c), rsl(d, alpha, beta, c),
                              lsr(d, alpha, beta, c), rlr(d, alpha, beta, c), lrl(d, alpha, beta, c)}) {
    if (w.length() < best.length()) best = w;
  }
  return best;
}

DubinsWord shortest_dubins_word(const Pose2& from, const Pose2& to, double radius_m) {
  const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
  const double d = std::sqrt(dx * dx + dy * dy) / radius_m;
  const double th = std::atan2(dy, dx);
  return shortest_dubins_word(d, mod2pi(from.psi_rad - th), mod2pi(to.psi_rad - th));
}

double dubins_length(const Pose2& from, const Pose2& to, double radius_m) {
  return radius_m * shortest_dubins_word(from, to, radius_m).length();
}

Path dubins_path(const Pose2& from, const Pose2& to, double radius_m) {
  const DubinsWord w = shortest_dubins_word(from, to, radius_m);
  Path path;
  if (w.type < 0) return path;
  const double lengths[3] = {w.t, w.p, w.q};
  Pose2 pose = from;
  for (int i = 0; i < 3; ++i) {
    PathSegment seg;
    seg.start = pose;
    seg.length_m = lengths[i] * radius_m;
    seg.heading_rate_1pm = segment_rate(ob::DubinsStateSpace::dubinsPathType[w.type][i], radius_m);
    if (!(seg.length_m > 0.0)) continue;
    path.append(seg);
    pose = seg.end();
  }
  return path;
}

RobustDubinsStateSpace::RobustDubinsStateSpace(double turning_radius_m)
    : ob::DubinsStateSpace(turning_radius_m, false) {
  setName("RobustDubins" + getName());
}

double RobustDubinsStateSpace::distance(const ob::State* state1, const ob::State* state2) const {
  return dubins_length(to_pose(state1), to_pose(state2), rho_);
}

void RobustDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const {
  bool first_time = true;
  DubinsPath path;
  interpolate(from, to, t, first_time, path, state);
}

void RobustDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, bool& first_time,
                                         DubinsPath& path, ob::State* state) const {
  if (first_time) {
    if (t >= 1.0) {
      if (to != state) copyState(state, to);
      return;
    }
    if (t <= 0.0) {
      if (from != state) copyState(state, from);
      return;
    }
    const DubinsWord w = shortest_dubins_word(to_pose(from), to_pose(to), rho_);
    path = w.type < 0 ? DubinsPath() : DubinsPath(dubinsPathType[w.type], w.t, w.p, w.q);
    first_time = false;
  }
  ob::DubinsStateSpace::interpolate(from, path, t, state);
}

}  // namespace tandem::usv
