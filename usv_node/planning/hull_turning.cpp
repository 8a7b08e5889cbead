#include "usv_node/planning/hull_turning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tandem::usv {

double SteadyMotion::speed_mps() const { return std::hypot(surge_mps, sway_mps); }

double SteadyMotion::radius_m() const {
  const double r = std::abs(yaw_rate_radps);
  return r > 0.0 ? speed_mps() / r : std::numeric_limits<double>::infinity();
}

double SteadyMotion::sideslip_rad() const { return std::atan2(sway_mps, surge_mps); }

double max_yaw_moment_nm(const core::OtterModel& model, double tau_u_n) {
  // tau_r = (T_port - T_stbd) l with T_port + T_stbd = tau_u: the port thrust
  // as high as its limit and the starboard one's allow.
  const double t_max = model.max_thrust_n();
  const double t_min = model.min_thrust_n();
  const double port = std::min(t_max, tau_u_n - t_min);
  const double starboard = tau_u_n - port;
  if (starboard > t_max || port < t_min) return 0.0;  // tau_u beyond the propellers
  return (port - starboard) * model.params().lever_arm_m;
}

SteadyMotion simulate_steady_motion(const core::OtterModel& model, const core::HullControl& tau,
                                    const TurnDerivationConfig& config) {
  core::HullState x = core::HullState::Zero();
  const double dt = config.simulation_step_s;
  const int steps = static_cast<int>(std::ceil(config.max_settle_time_s / dt));
  for (int k = 0; k < steps; ++k) {
    const core::HullState next = model.step(x, tau, dt);
    const double rate = (next.tail<3>() - x.tail<3>()).norm() / dt;
    x = next;
    if (rate < config.steady_rate_tolerance) {
      SteadyMotion m;
      m.surge_mps = x(3);
      m.sway_mps = x(4);
      m.yaw_rate_radps = x(5);
      m.tau_u_n = tau(0);
      m.tau_r_nm = tau(1);
      return m;
    }
  }
  throw std::runtime_error("simulate_steady_motion: no steady state within " +
                           std::to_string(config.max_settle_time_s) + " s");
}

SteadyMotion tightest_steady_turn(const core::OtterModel& model, double speed_mps, const TurnDerivationConfig& config) {
  auto turn_at = [&](double tau_u) {
    const double tau_r = config.yaw_moment_fraction * max_yaw_moment_nm(model, tau_u);
    return simulate_steady_motion(model, core::HullControl(tau_u, tau_r), config);
  };
  // The steady speed grows with the surge force (more force and, past the
  // port propeller's limit, less yaw moment): bisect on the force.
  double lo = 0.0;
  double hi = 2.0 * model.max_thrust_n();
  if (turn_at(hi).speed_mps() < speed_mps) {
    throw std::invalid_argument("tightest_steady_turn: " + std::to_string(speed_mps) +
                                " m/s is beyond the hull's top speed");
  }
  SteadyMotion best = turn_at(lo);
  if (best.speed_mps() >= speed_mps) return best;
  for (int i = 0; i < config.max_bisection_steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    best = turn_at(mid);
    if (std::abs(best.speed_mps() - speed_mps) < config.speed_tolerance_mps) break;
    (best.speed_mps() < speed_mps ? lo : hi) = mid;
  }
  return best;
}

SteadyStateSolver::SteadyStateSolver(const core::OtterModel& model, double max_sideslip_rad, int iterations)
    : model_(model), max_sideslip_rad_(max_sideslip_rad), iterations_(iterations) {}

Eigen::Vector3d SteadyStateSolver::forces(double u, double v, double r) const {
  core::HullState x = core::HullState::Zero();
  x(3) = u;
  x(4) = v;
  x(5) = r;
  // With tau = 0 the model gives nu' = -M^-1 n(nu).
  const Eigen::Vector3d nu_dot = model_.derivative(x, core::HullControl::Zero()).tail<3>();
  return -(model_.params().mass_matrix * nu_dot);
}

SteadyMotion SteadyStateSolver::solve(double speed_mps, double curvature_1pm, Direction direction) const {
  SteadyMotion m;
  if (!(speed_mps > 0.0)) return m;
  const double sign = direction_sign(direction);
  const double r = curvature_1pm * speed_mps;
  auto surge = [&](double v) { return sign * std::sqrt(std::max(0.0, speed_mps * speed_mps - v * v)); };
  auto sway_force = [&](double v) { return forces(surge(v), v, r)(1); };
  // The sway force grows with v (linear damping and cross-flow drag dominate):
  // bisect within the sideslip bracket.
  double lo = -speed_mps * std::sin(max_sideslip_rad_);
  double hi = -lo;
  const double f_lo = sway_force(lo);
  if (f_lo * sway_force(hi) > 0.0) {
    throw std::runtime_error("SteadyStateSolver: no sway balance within the sideslip bracket");
  }
  const bool rising = f_lo < 0.0;
  for (int i = 0; i < iterations_; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((sway_force(mid) < 0.0) == rising ? lo : hi) = mid;
  }
  const double v = 0.5 * (lo + hi);
  const Eigen::Vector3d n = forces(surge(v), v, r);
  m.surge_mps = surge(v);
  m.sway_mps = v;
  m.yaw_rate_radps = r;
  m.tau_u_n = n(0);
  m.tau_r_nm = n(2);
  return m;
}

}  // namespace tandem::usv
