// Shortest Dubins curves (ahead only, bounded curvature), with the words and
// tolerances of OMPL 1.5.2 (lengths in units of the radius, LEFT =
// increasing yaw = starboard in Tandem's frame) but without its asserts.
// OMPL rounds as it must (a square-root argument down to -1e-7 counts as 0:
// a pure arc computes to either side of 0; an angle within 5e-7 of 2 pi
// counts as 0) and then asserts that the rounded curve closes on the target
// to 2e-6 radii, which it does not always do; Debian's build keeps the
// asserts, so a long search or an RRT* run aborts sooner or later (seen
// here: dubinsLSR at d ~ 10 radii, reproduced in dubins_curve_test). The
// rounded curves miss by micrometres: here they are simply used.
//
// RobustDubinsStateSpace is OMPL's DubinsStateSpace with distance() and
// interpolate() routed through this solver, so OMPL's own planners run on it
// too. (OMPL's non-virtual DubinsStateSpace::dubins() still is the original:
// do not call it.)
#pragma once

#include <ompl/base/spaces/DubinsStateSpace.h>

#include "usv_node/planning/path.hpp"

namespace tandem::usv {

struct DubinsWord {
  int type = -1;                     // index into ompl::base::DubinsStateSpace::dubinsPathType; -1: none
  double t = 0.0, p = 0.0, q = 0.0;  // segment lengths in radii
  double length() const;             // t + p + q, infinite when there is no word
};

// The shortest of the six words for OMPL's normalised inputs: d the distance
// in radii, alpha and beta the start and goal headings relative to the line
// joining them.
DubinsWord shortest_dubins_word(double d, double alpha, double beta);
DubinsWord shortest_dubins_word(const Pose2& from, const Pose2& to, double radius_m);
double dubins_length(const Pose2& from, const Pose2& to, double radius_m);
// The curve as path segments (ahead).
Path dubins_path(const Pose2& from, const Pose2& to, double radius_m);

class RobustDubinsStateSpace : public ompl::base::DubinsStateSpace {
 public:
  explicit RobustDubinsStateSpace(double turning_radius_m);
  using ompl::base::DubinsStateSpace::interpolate;
  double distance(const ompl::base::State* state1, const ompl::base::State* state2) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t, bool& first_time,
                   DubinsPath& path, ompl::base::State* state) const override;
  double turning_radius_m() const { return rho_; }
};

}  // namespace tandem::usv
