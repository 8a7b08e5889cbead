// From path to initial trajectory: the path of arcs and lines,
// time-parameterised every dt (0.05 s) with a speed profile the hull can
// follow, and the full state X = [x, y, psi, u, v, r] filled consistently:
// the paper's X_ref for the trajectory optimisation.
//
// Speed profile (along the arc length s): at most the planning speed ahead
// (the reverse speed astern) and a segment's own speed (slow turns, pivots);
// on arcs at most (1 - yaw_rate_headroom) *
// max_yaw_rate / curvature, max_yaw_rate being the yaw rate of the hull's
// tightest steady turn at the planning speed (its turn-rate limit);
// accelerating at most max_acceleration and slowing at most max_deceleration
// (forward then backward pass). It starts at the vessel's speed, stops at
// every change between ahead and astern and ends at end_speed_mps.
//
// State: (x, y) on the path. In a steady turn the Otter slides: its velocity
// points atan2(v, u) off its bow (about 6 degrees at 1.6 m/s in the tightest
// turn). The heading is the path's direction of travel plus an offset that
// follows the steady sideslip at the sample's speed and curvature
// (SteadyStateSolver) through a first-order lag of the sway time constant
// M22 / D22, and never so fast that |psi'| passes the turn-rate limit (the
// headroom above is what lets it build up in the tightest turns). So the
// heading is continuous where the curvature jumps, |r| <= max_yaw_rate, and
// u, v are the path velocity in that body frame and r the rate of the heading
// (central differences): x' = u cos psi - v sin psi, y' = u sin psi + v cos
// psi and psi' = r hold.
//
// Feed-forward tau = the steady-state surge force and yaw moment at the
// sample's speed and curvature, plus M11 du/dt, clamped to the propellers'
// limits. Samples after the end of the path (the last one lands on a whole
// dt) repeat the end state.
#pragma once

#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/hull_turning.hpp"
#include "usv_node/planning/path.hpp"
#include "usv_node/planning/planner_config.hpp"

namespace tandem::usv {

struct TrajectoryPoint {
  double t_s = 0.0;
  double s_m = 0.0;  // arc length along the path
  double x_m = 0.0;
  double y_m = 0.0;
  double psi_rad = 0.0;
  double u_mps = 0.0;
  double v_mps = 0.0;
  double r_radps = 0.0;
  double tau_u_n = 0.0;
  double tau_r_nm = 0.0;
};
using Trajectory = std::vector<TrajectoryPoint>;

// The limits the speed profile respects, derived from the hull model.
struct HullLimits {
  double ahead_speed_mps = 0.0;
  double astern_speed_mps = 0.0;
  double max_acceleration_mps2 = 0.0;
  double max_deceleration_mps2 = 0.0;
  double max_yaw_rate_radps = 0.0;
};

class TrajectoryBuilder {
 public:
  // design_turn: the tightest steady turn at the planning speed (its yaw
  // rate is the turn-rate limit); heading_rates: the curvatures the paths
  // use (the motion primitives'), whose steady states are tabulated here.
  TrajectoryBuilder(const core::OtterModel& model, const PlannerConfig& config, const SteadyMotion& design_turn,
                    const std::vector<double>& heading_rates);

  // The trajectory along `path` starting at `start_speed_mps` (>= 0, the
  // vessel's speed along its heading; 0 from rest), sailing no faster than
  // `max_speed_mps` (below the planning speed: slower everywhere, on the same
  // path). An empty path gives an empty trajectory.
  Trajectory build(const Path& path, double start_speed_mps,
                   double max_speed_mps = std::numeric_limits<double>::infinity()) const;
  const HullLimits& limits() const { return limits_; }

 private:
  // The steady motion at a speed and heading rate, from the table
  // (interpolated in speed) or, for a rate not in it, from the solver.
  SteadyMotion steady(double speed_mps, double heading_rate_1pm, Direction direction) const;

  const core::OtterModel& model_;
  TrajectoryConfig config_;
  HullLimits limits_;
  SteadyStateSolver solver_;
  double sway_time_constant_s_;
  double table_top_speed_mps_;
  // (heading rate, direction) -> steady motions at speeds 0, step, 2 step, ...
  std::map<std::pair<double, int>, std::vector<SteadyMotion>> table_;
};

}  // namespace tandem::usv
