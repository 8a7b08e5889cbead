// The small value types every part of the planner shares: a pose in the plane
// and the goal of a planning request.
//
// Frames (as everywhere in Tandem): local NED-style plane, x north, y east, heading
// psi from x towards y. A positive heading rate turns the bow to starboard.
#pragma once

#include <cmath>

namespace tandem::usv {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double psi_rad = 0.0;
};

// Where a plan must end.
//  heading_free = true: the goal region is the disc of radius tolerance_m
//    around (x_m, y_m), any heading. The analytic expansion aims at the centre.
//  heading_free = false: the goal is the pose itself (the analytic expansion
//    ends exactly on it); a search node also counts as arrived when it lies
//    within tolerance_m and heading_tolerance_rad of it.
struct PlanGoal {
  Pose2 pose;
  bool heading_free = true;
  double tolerance_m = 2.0;
  double heading_tolerance_rad = 0.1;
};

// Motion along the hull's x axis: ahead or astern.
enum class Direction : int { kForward = 1, kReverse = -1 };

inline double direction_sign(Direction d) { return d == Direction::kForward ? 1.0 : -1.0; }

// What part of the hull's repertoire a motion is (motion_primitives.hpp):
// the cruise turns and lines at the planning speed, slow tight turns, turns
// (nearly) on the spot, motion astern, and slow ahead (a straight line below
// the planning speed, to let a vessel pass).
enum class Manoeuvre : int { kCruise = 0, kSlowTurn = 1, kPivot = 2, kAstern = 3, kSlowAhead = 4 };
inline constexpr int kManoeuvreKinds = 5;
const char* to_string(Manoeuvre m);

// Wraps an angle into [-pi, pi).
inline double wrap_angle(double a_rad) {
  a_rad = std::fmod(a_rad + kPi, kTwoPi);
  if (a_rad < 0.0) a_rad += kTwoPi;
  return a_rad - kPi;
}

inline double distance_m(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

}  // namespace tandem::usv
