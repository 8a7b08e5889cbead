// What the hull can fly: steady turns of the Otter model.
//
// Two questions, two tools:
//  - the planner's turning radius: the tightest steady turn at the planning
//    speed. tightest_steady_turn() finds it by simulation, as the Otter would
//    fly it: hold a surge force and the largest yaw moment the propellers
//    allow at that force (times a fraction), run the model to steady state,
//    R = U / r; the surge force is bisected until the steady speed U is the
//    planning speed.
//  - the trajectory's feed-forward: the steady motion at any speed along any
//    curvature. SteadyStateSolver solves the model's equilibrium directly
//    (no simulation): it finds the sway v that balances the sway equation and
//    reads the surge force and yaw moment off the other two.
#pragma once

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

// A steady motion of the hull: constant body velocities under constant forces.
struct SteadyMotion {
  double surge_mps = 0.0;
  double sway_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double tau_u_n = 0.0;
  double tau_r_nm = 0.0;

  double speed_mps() const;     // over ground, |(u, v)|
  double radius_m() const;      // U / |r|; infinite on a straight line
  double sideslip_rad() const;  // atan2(v, u): velocity direction in the body frame
};

// The largest yaw moment the two propellers make when they must also add up
// to the surge force tau_u (each thrust within the propeller limits).
double max_yaw_moment_nm(const core::OtterModel& model, double tau_u_n);

// Runs the model from rest with tau held until the body velocities settle.
// Throws std::runtime_error when they do not within config.max_settle_time_s.
SteadyMotion simulate_steady_motion(const core::OtterModel& model, const core::HullControl& tau,
                                    const TurnDerivationConfig& config);

// The tightest steady turn at `speed_mps` (see the file comment), turning to
// starboard (r > 0; the hull is symmetric, port is the mirror image). Throws
// std::invalid_argument when the speed is beyond what the propellers give.
SteadyMotion tightest_steady_turn(const core::OtterModel& model, double speed_mps, const TurnDerivationConfig& config);

class SteadyStateSolver {
 public:
  // max_sideslip_rad bounds the search for the sway; iterations of bisection.
  SteadyStateSolver(const core::OtterModel& model, double max_sideslip_rad, int iterations);

  // The steady motion at speed U over ground along a path of signed
  // curvature (heading change per metre travelled, > 0 to starboard), ahead
  // or astern: r = curvature * U, u and v with |(u, v)| = U, sign(u) the
  // direction, v such that the sway force balances; tau_u, tau_r what that
  // motion needs. No saturation: compare with the propeller limits yourself.
  SteadyMotion solve(double speed_mps, double curvature_1pm, Direction direction) const;

 private:
  // The hydrodynamic and Coriolis forces n(nu) of M nu' = tau - n(nu).
  Eigen::Vector3d forces(double u, double v, double r) const;

  const core::OtterModel& model_;
  double max_sideslip_rad_;
  int iterations_;
};

}  // namespace tandem::usv
