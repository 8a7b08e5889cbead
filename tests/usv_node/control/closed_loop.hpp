// Closed-loop runs of a tracker against the simulator's plant (propeller
// dynamics, RK4 at 0.01 s, optional disturbances): the tracker is called
// every control period with the plant's state and its command is held until
// the next call. With `noise`, the tracker sees the state as the
// simulator's navigation estimate would give it (white noise, fixed seed).
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/hull_plant.hpp"
#include "sim/simulation.hpp"
#include "usv_node/control/current_estimator.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/reference_sampler.hpp"
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::usv::test {

struct ClosedLoopResult {
  double rmse_m = 0.0;  // position error against the reference at the same time
  double max_error_m = 0.0;
  double final_error_m = 0.0;
  double max_abs_tau_u_n = 0.0;
  double max_abs_tau_r_nm = 0.0;
  // Integrated squared rate of the propeller thrusts, sum over both (N^2/s).
  double thrust_rate_sq_n2ps = 0.0;
  bool finite = true;
  int steps = 0;
};

inline core::HullState reference_state(const TrajectoryPoint& p) {
  core::HullState x;
  x << p.x_m, p.y_m, p.psi_rad, p.u_mps, p.v_mps, p.r_radps;
  return x;
}

// `control(x, t)` returns the command (core::HullControl).
template <class Control>
ClosedLoopResult run_closed_loop(const core::OtterModel& model, const Trajectory& ref, Control&& control,
                                 const sim::DisturbanceConfig& disturbances = sim::DisturbanceConfig{},
                                 double period_s = 0.1, double stop_before_end_s = 3.0,
                                 const sim::NavigationNoise* noise = nullptr) {
  sim::HullPlantConfig cfg;
  cfg.initial_state = reference_state(ref.front());
  sim::HullPlant plant(model, cfg, disturbances, 7);
  plant.reset(cfg.initial_state);
  ClosedLoopResult res;
  double sum_sq = 0.0;
  int counted = 0;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  core::PropellerThrusts previous{0.0, 0.0};
  bool have_previous = false;
  // Stop a horizon before the reference's end: beyond it the last point is
  // held (a reference that stops dead), which no hull can track.
  const double t_end = ref.back().t_s - stop_before_end_s;
  for (double t = 0.0; t <= t_end + 1e-9; t += period_s) {
    const core::HullState& x = plant.state();
    const TrajectoryPoint p = sample_trajectory(ref, t);
    const double err = std::hypot(x(0) - p.x_m, x(1) - p.y_m);
    if (!std::isfinite(err)) {
      res.finite = false;
      break;
    }
    sum_sq += err * err;
    ++counted;
    res.max_error_m = std::max(res.max_error_m, err);
    res.final_error_m = err;
    core::HullState measured = x;
    if (noise != nullptr) {
      measured(0) += noise->position_stddev_m * normal(rng);
      measured(1) += noise->position_stddev_m * normal(rng);
      measured(2) += noise->heading_stddev_rad * normal(rng);
      measured(3) += noise->velocity_stddev_mps * normal(rng);
      measured(4) += noise->velocity_stddev_mps * normal(rng);
      measured(5) += noise->yaw_rate_stddev_radps * normal(rng);
    }
    const core::HullControl tau = control(measured, t);
    if (!tau.allFinite()) {
      res.finite = false;
      break;
    }
    const core::PropellerThrusts thrusts = model.thrusts_from_tau(tau);
    if (have_previous) {
      const double dp = thrusts.port_n - previous.port_n;
      const double ds = thrusts.starboard_n - previous.starboard_n;
      res.thrust_rate_sq_n2ps += (dp * dp + ds * ds) / period_s;
    }
    previous = thrusts;
    have_previous = true;
    res.max_abs_tau_u_n = std::max(res.max_abs_tau_u_n, std::abs(tau(0)));
    res.max_abs_tau_r_nm = std::max(res.max_abs_tau_r_nm, std::abs(tau(1)));
    plant.command(tau, t + 2.0 * period_s);
    plant.advance(period_s);
    ++res.steps;
  }
  res.rmse_m = counted > 0 ? std::sqrt(sum_sq / counted) : 0.0;
  return res;
}

// The NMPC as usv_node's mission controller runs it, as a control for
// run_closed_loop: the current estimator sees each state and the command
// chosen for it, the NMPC predicts with its estimate.
inline auto nmpc_with_current_estimate(NmpcTracker& nmpc, CurrentEstimator& current, const Trajectory& ref) {
  return [&nmpc, &current, &ref](const core::HullState& x, double t) {
    current.observe(x, t);
    nmpc.set_current_estimate(current.estimate());
    const core::HullControl tau = nmpc.step(x, t, ref).tau;
    current.apply(tau);
    return tau;
  };
}

}  // namespace tandem::usv::test
