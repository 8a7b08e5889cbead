#include "usv_node/control/nmpc_tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "shared/core/config_reader.hpp"
#include "usv_node/control/reference_sampler.hpp"

namespace tandem::usv {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

bool all_non_negative(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double w) { return std::isfinite(w) && w >= 0.0; });
}

nlopt_algorithm algorithm_of(const std::string& name) {
  if (name == "slsqp") return NLOPT_LD_SLSQP;
  if (name == "lbfgs") return NLOPT_LD_LBFGS;
  if (name == "mma") return NLOPT_LD_MMA;
  if (name == "ccsaq") return NLOPT_LD_CCSAQ;
  throw std::invalid_argument("NmpcConfig.algorithm: expected one of slsqp, lbfgs, mma, ccsaq, got '" + name + "'");
}

}  // namespace

void NmpcConfig::validate() const {
  auto fail = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("NmpcConfig." + field + ": expected " + what);
  };
  if (horizon_steps < 2) fail("horizon_steps", "an integer >= 2");
  if (!(step_s > 0.0)) fail("step_s", "a positive number");
  if (!(control_period_s > 0.0)) fail("control_period_s", "a positive number");
  const double hold = control_period_s / step_s;
  if (std::abs(hold - std::round(hold)) > 1e-6 || std::round(hold) < 1.0 || std::round(hold) > horizon_steps)
    fail("control_period_s", "a whole multiple of step_s, at most horizon_steps * step_s");
  if (state_weights.size() != 6 || !all_non_negative(state_weights)) fail("state_weights", "6 numbers >= 0");
  if (control_weights.size() != 2 || !all_non_negative(control_weights)) fail("control_weights", "2 numbers >= 0");
  if (control_rate_weights.size() != 2 || !all_non_negative(control_rate_weights))
    fail("control_rate_weights", "2 numbers >= 0");
  algorithm_of(algorithm);
  if (max_evaluations < 1) fail("max_evaluations", "an integer >= 1");
  if (!(current_adaptation_min_speed_mps >= 0.0)) fail("current_adaptation_min_speed_mps", "a number >= 0");
  if (!(max_solve_time_s > 0.0)) fail("max_solve_time_s", "a positive number");
  if (!(relative_tolerance >= 0.0)) fail("relative_tolerance", "a number >= 0");
  if (max_consecutive_failures < 1) fail("max_consecutive_failures", "an integer >= 1");
  if (!(fallback_heading_kp_nm_per_rad >= 0.0)) fail("fallback_heading_kp_nm_per_rad", "a number >= 0");
  if (!(fallback_heading_kd_nms_per_rad >= 0.0)) fail("fallback_heading_kd_nms_per_rad", "a number >= 0");
  if (!(fallback_brake_n_per_mps >= 0.0)) fail("fallback_brake_n_per_mps", "a number >= 0");
  if (!(fallback_stop_speed_mps >= 0.0)) fail("fallback_stop_speed_mps", "a number >= 0");
  if (!(traffic_weight >= 0.0)) fail("traffic_weight", "a number >= 0");
  if (!(traffic_buffer_m >= 0.0)) fail("traffic_buffer_m", "a number >= 0");
}

void read_nmpc_config(core::ConfigReader& r, NmpcConfig& c) {
  auto sized = [](std::size_t n) {
    return core::Check<std::vector<double>>{
        [n](const std::vector<double>& v) { return v.size() == n && all_non_negative(v); },
        "a list of " + std::to_string(n) + " numbers >= 0"};
  };
  r.read("horizon_steps", c.horizon_steps);  // range: validate()
  r.read("step_s", c.step_s, core::positive<double>());
  r.read("state_weights", c.state_weights, sized(6));
  r.read("control_weights", c.control_weights, sized(2));
  r.read("control_rate_weights", c.control_rate_weights, sized(2));
  r.read("tau_u_scale_n", c.tau_u_scale_n);
  r.read("tau_r_scale_nm", c.tau_r_scale_nm);
  r.read("algorithm", c.algorithm, core::one_of({"slsqp", "lbfgs", "mma", "ccsaq"}));
  r.read("max_evaluations", c.max_evaluations, core::in_range(1, 100000));
  r.read("max_solve_time_s", c.max_solve_time_s, core::positive<double>());
  r.read("relative_tolerance", c.relative_tolerance, core::non_negative<double>());
  r.read("adapt_reference_to_current", c.adapt_reference_to_current);
  r.read("current_adaptation_min_speed_mps", c.current_adaptation_min_speed_mps, core::non_negative<double>());
  r.read("max_consecutive_failures", c.max_consecutive_failures, core::in_range(1, 1000));
  r.read("fallback_heading_kp_nm_per_rad", c.fallback_heading_kp_nm_per_rad, core::non_negative<double>());
  r.read("fallback_heading_kd_nms_per_rad", c.fallback_heading_kd_nms_per_rad, core::non_negative<double>());
  r.read("fallback_brake_n_per_mps", c.fallback_brake_n_per_mps, core::non_negative<double>());
  r.read("fallback_stop_speed_mps", c.fallback_stop_speed_mps, core::non_negative<double>());
  r.read("traffic_weight", c.traffic_weight, core::non_negative<double>());
  r.read("traffic_buffer_m", c.traffic_buffer_m, core::non_negative<double>());
  try {
    c.validate();  // the rules that tie several keys together (and to the control period)
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError(r.file() + ": nmpc: " + e.what());
  }
}

const char* to_string(NmpcStatus s) {
  switch (s) {
    case NmpcStatus::kConverged:
      return "converged";
    case NmpcStatus::kIterationLimit:
      return "iteration_limit";
    case NmpcStatus::kTimeLimit:
      return "time_limit";
    case NmpcStatus::kSolverFailure:
      return "solver_failure";
    case NmpcStatus::kFallback:
      return "fallback";
    case NmpcStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

NmpcTracker::NmpcTracker(const core::OtterModel& model, const NmpcConfig& config) : model_(model), config_(config) {
  config_.validate();
  n_ = config_.horizon_steps;
  hold_ = static_cast<int>(std::lround(config_.control_period_s / config_.step_s));
  blocks_ = n_ - hold_ + 1;
  num_vars_ = 2 * blocks_;
  lever_ = model_.params().lever_arm_m;
  for (int k = 0; k < 6; ++k) wx_(k) = config_.state_weights[static_cast<std::size_t>(k)];
  wtau_ = Eigen::Vector2d(config_.control_weights[0], config_.control_weights[1]);
  wu_ = Eigen::Vector2d(config_.control_rate_weights[0], config_.control_rate_weights[1]);
  const double su = config_.tau_u_scale_n > 0.0 ? config_.tau_u_scale_n : 2.0 * model_.max_thrust_n();
  const double sr =
      config_.tau_r_scale_nm > 0.0 ? config_.tau_r_scale_nm : (model_.max_thrust_n() - model_.min_thrust_n()) * lever_;
  scale_inv_ = Eigen::Vector2d(1.0 / su, 1.0 / sr);

  const auto n = static_cast<std::size_t>(n_);
  xref_.assign(n + 1, core::HullState::Zero());
  tauref_.assign(n, core::HullControl::Zero());
  xs_.assign(n + 1, core::HullState::Zero());
  a_.assign(n, core::HullStateJacobian::Zero());
  b_.assign(n, core::HullControlJacobian::Zero());
  tau_.assign(n, core::HullControl::Zero());
  gtau_.assign(n, core::HullControl::Zero());
  const auto nv = static_cast<std::size_t>(num_vars_);
  vars_.assign(nv, 0.0);
  prev_vars_.assign(nv, 0.0);
  best_vars_.assign(nv, 0.0);
  lower_.assign(nv, model_.min_thrust_n());
  upper_.assign(nv, model_.max_thrust_n());
  x0_.setZero();

  opt_ = nlopt_create(algorithm_of(config_.algorithm), static_cast<unsigned>(num_vars_));
  if (!opt_) throw std::runtime_error("NmpcTracker: nlopt_create failed");
  nlopt_set_lower_bounds(opt_, lower_.data());
  nlopt_set_upper_bounds(opt_, upper_.data());
  nlopt_set_min_objective(opt_, &NmpcTracker::nlopt_objective, this);
  set_limits(config_.max_evaluations, config_.max_solve_time_s, config_.relative_tolerance);
}

NmpcTracker::~NmpcTracker() { nlopt_destroy(opt_); }

void NmpcTracker::set_limits(int max_evaluations, double max_solve_time_s, double relative_tolerance) {
  config_.max_evaluations = max_evaluations;
  config_.max_solve_time_s = max_solve_time_s;
  config_.relative_tolerance = relative_tolerance;
  nlopt_set_maxeval(opt_, max_evaluations);
  nlopt_set_maxtime(opt_, max_solve_time_s);
  nlopt_set_ftol_rel(opt_, relative_tolerance);
}

void NmpcTracker::reset() {
  have_prev_ = false;
  failures_ = 0;
  in_fallback_ = false;
  prev_tau_.setZero();
  ref_hint_ = 0;
}

void NmpcTracker::adapt_to_current(core::HullState& xref) const {
  const double psi = xref(2), u = xref(3), v = xref(4);
  const double c = std::cos(psi), s = std::sin(psi);
  const Eigen::Vector2d ground(u * c - v * s, u * s + v * c);
  const Eigen::Vector2d water = ground - current_;
  const double water_speed = water.norm();
  if (water_speed < config_.current_adaptation_min_speed_mps || std::hypot(u, v) < 1e-6) return;
  const double sideslip = std::atan2(v, u);
  const double heading = psi + wrap_angle(std::atan2(water.y(), water.x()) - sideslip - psi);
  const double ch = std::cos(heading), sh = std::sin(heading);
  xref(2) = heading;
  xref(3) = water_speed * std::cos(sideslip) + current_.x() * ch + current_.y() * sh;
  xref(4) = water_speed * std::sin(sideslip) - current_.x() * sh + current_.y() * ch;
}

int NmpcTracker::block_of_step(int i) const { return std::max(0, i - hold_ + 1); }
int NmpcTracker::first_step_of_block(int b) const { return b == 0 ? 0 : b + hold_ - 1; }

void NmpcTracker::prepare(const core::HullState& x, double t_s, const Trajectory& ref,
                          const core::HullControl& previous_tau) {
  if (ref.empty()) throw std::invalid_argument("NmpcTracker: empty reference trajectory");
  x0_ = x;
  prev_tau_ = previous_tau;
  traffic_floor_m_ = traffic_ != nullptr ? std::min(0.0, traffic_->margin_m(x.head<2>(), traffic_t_s_)) : 0.0;
  if (ref_hint_ >= ref.size()) ref_hint_ = 0;
  std::size_t hint = ref_hint_;
  for (int i = 0; i <= n_; ++i) {
    const TrajectoryPoint p = sample_trajectory(ref, t_s + i * config_.step_s, &hint);
    if (i == 0) ref_hint_ = hint;
    const auto k = static_cast<std::size_t>(i);
    xref_[k] << p.x_m, p.y_m, p.psi_rad, p.u_mps, p.v_mps, p.r_radps;
    if (config_.adapt_reference_to_current && current_.squaredNorm() > 0.0) adapt_to_current(xref_[k]);
    if (i < n_) tauref_[k] = core::HullControl(p.tau_u_n, p.tau_r_nm);
  }
}

double NmpcTracker::cost(const double* v, double* grad) {
  const double dt = config_.step_s;
  double j = 0.0;
  xs_[0] = x0_;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto b = static_cast<std::size_t>(block_of_step(i));
    const double tp = v[2 * b], ts = v[2 * b + 1];
    tau_[k] = core::HullControl(tp + ts, (tp - ts) * lever_);
    xs_[k + 1] = model_.step_with_jacobians(xs_[k], tau_[k], dt, current_, a_[k], b_[k]);
  }
  // State cost and its adjoint pass.
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = n_ - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    Eigen::Matrix<double, 6, 1> e = xs_[k + 1] - xref_[k + 1];
    e(2) = wrap_angle(e(2));
    Eigen::Matrix<double, 6, 1> we = wx_.cwiseProduct(e);
    j += 0.5 * e.dot(we);
    if (traffic_ != nullptr && config_.traffic_weight > 0.0) {
      Eigen::Vector2d gm;
      const double m = traffic_->margin_m(xs_[k + 1].head<2>(), traffic_t_s_ + (i + 1) * dt, &gm);
      const double h = traffic_floor_m_ + config_.traffic_buffer_m - m;
      if (h > 0.0) {
        j += 0.5 * config_.traffic_weight * h * h;
        we.head<2>() -= config_.traffic_weight * h * gm;
      }
    }
    if (grad) {
      g += we;  // dJ/dX_{i+1}
      gtau_[k] = b_[k].transpose() * g;
      g = a_[k].transpose() * g;
    }
  }
  // Control and control-rate cost, in normalised units.
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector2d tn = tau_[k].cwiseProduct(scale_inv_);
    const Eigen::Vector2d dref = tn - tauref_[k].cwiseProduct(scale_inv_);
    const Eigen::Vector2d prev = (i == 0 ? prev_tau_ : tau_[k - 1]).cwiseProduct(scale_inv_);
    const Eigen::Vector2d drate = tn - prev;
    j += 0.5 * (dref.dot(wtau_.cwiseProduct(dref)) + drate.dot(wu_.cwiseProduct(drate)));
    if (grad) {
      Eigen::Vector2d gn = wtau_.cwiseProduct(dref) + wu_.cwiseProduct(drate);
      if (i + 1 < n_) gn -= wu_.cwiseProduct(tau_[k + 1].cwiseProduct(scale_inv_) - tn);
      gtau_[k] += gn.cwiseProduct(scale_inv_);
    }
  }
  if (grad) {
    std::fill(grad, grad + num_vars_, 0.0);
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const auto b = static_cast<std::size_t>(block_of_step(i));
      grad[2 * b] += gtau_[k](0) + lever_ * gtau_[k](1);
      grad[2 * b + 1] += gtau_[k](0) - lever_ * gtau_[k](1);
    }
  }
  return j;
}

double NmpcTracker::nlopt_objective(unsigned /*n*/, const double* x, double* grad, void* data) {
  auto* self = static_cast<NmpcTracker*>(data);
  const double j = self->cost(x, grad);
  ++self->evaluations_;
  if (std::isfinite(j) && j < self->best_cost_) {
    self->best_cost_ = j;
    std::copy(x, x + self->num_vars_, self->best_vars_.begin());
  }
  if (now_s() - self->solve_start_s_ > self->config_.max_solve_time_s) {
    self->guard_tripped_ = true;
    nlopt_force_stop(self->opt_);
  }
  return j;
}

void NmpcTracker::warm_start(double t_s) {
  if (have_prev_) {
    const int shift = static_cast<int>(std::lround((t_s - prev_t_s_) / config_.step_s));
    for (int b = 0; b < blocks_; ++b) {
      const int old_step = std::clamp(first_step_of_block(b) + std::max(shift, 0), 0, n_ - 1);
      const auto ob = static_cast<std::size_t>(block_of_step(old_step));
      const auto nb = static_cast<std::size_t>(b);
      vars_[2 * nb] = prev_vars_[2 * ob];
      vars_[2 * nb + 1] = prev_vars_[2 * ob + 1];
    }
  } else {
    for (int b = 0; b < blocks_; ++b) {
      const auto nb = static_cast<std::size_t>(b);
      const core::PropellerThrusts t =
          model_.thrusts_from_tau(tauref_[static_cast<std::size_t>(first_step_of_block(b))]);
      vars_[2 * nb] = std::clamp(t.port_n, lower_[0], upper_[0]);
      vars_[2 * nb + 1] = std::clamp(t.starboard_n, lower_[0], upper_[0]);
    }
  }
}

core::HullControl NmpcTracker::fallback(const core::HullState& x, NmpcStatus& status) {
  if (!x.allFinite() || std::abs(x(3)) < config_.fallback_stop_speed_mps) {
    status = NmpcStatus::kStopped;
    return core::HullControl::Zero();
  }
  status = NmpcStatus::kFallback;
  const core::HullControl tau(-config_.fallback_brake_n_per_mps * x(3),
                              config_.fallback_heading_kp_nm_per_rad * wrap_angle(fallback_heading_ - x(2)) -
                                  config_.fallback_heading_kd_nms_per_rad * x(5));
  return model_.saturate(tau);
}

NmpcOutput NmpcTracker::step(const core::HullState& x, double t_s, const Trajectory& ref) {
  if (ref.empty()) throw std::invalid_argument("NmpcTracker: empty reference trajectory");
  NmpcOutput out;
  const double start = now_s();
  if (!in_fallback_) {
    bool failed = !x.allFinite() || !std::isfinite(t_s);
    nlopt_result res = NLOPT_SUCCESS;
    if (!failed) {
      prepare(x, t_s, ref, prev_tau_);
      // No command yet: the reference's feed-forward is the previous one.
      if (!have_prev_) prev_tau_ = tauref_[0];
      warm_start(t_s);
      std::copy(vars_.begin(), vars_.end(), best_vars_.begin());
      best_cost_ = std::numeric_limits<double>::infinity();
      evaluations_ = 0;
      guard_tripped_ = false;
      nlopt_set_force_stop(opt_, 0);
      solve_start_s_ = start;
      double f = 0.0;
      res = nlopt_optimize(opt_, vars_.data(), &f);
      failed = (res < 0 && res != NLOPT_FORCED_STOP && res != NLOPT_ROUNDOFF_LIMITED) || !std::isfinite(best_cost_);
    }
    out.evaluations = evaluations_;
    if (!failed) {
      failures_ = 0;
      if (res == NLOPT_MAXEVAL_REACHED)
        out.status = NmpcStatus::kIterationLimit;
      else if (res == NLOPT_MAXTIME_REACHED || guard_tripped_ || res == NLOPT_FORCED_STOP)
        out.status = NmpcStatus::kTimeLimit;
      else
        out.status = NmpcStatus::kConverged;
      std::copy(best_vars_.begin(), best_vars_.end(), prev_vars_.begin());
      prev_t_s_ = t_s;
      have_prev_ = true;
      out.predicted_cost = best_cost_;
      out.tau = model_.tau_from_thrusts({best_vars_[0], best_vars_[1]});
      prev_tau_ = out.tau;
      out.solve_time_s = now_s() - start;
      return out;
    }
    if (++failures_ < config_.max_consecutive_failures) {
      out.status = NmpcStatus::kSolverFailure;
      out.predicted_cost = std::numeric_limits<double>::quiet_NaN();
      if (have_prev_ && std::isfinite(t_s)) {
        // The previous plan, shifted to now (warm_start's mapping, block 0).
        const int shift = static_cast<int>(std::lround((t_s - prev_t_s_) / config_.step_s));
        const auto ob = static_cast<std::size_t>(block_of_step(std::clamp(shift, 0, n_ - 1)));
        out.tau = model_.tau_from_thrusts({prev_vars_[2 * ob], prev_vars_[2 * ob + 1]});
      } else {
        const TrajectoryPoint p = sample_trajectory(ref, std::isfinite(t_s) ? t_s : 0.0);
        out.tau = model_.saturate(core::HullControl(p.tau_u_n, p.tau_r_nm));
      }
      if (!out.tau.allFinite()) out.tau.setZero();
      prev_tau_ = out.tau;
      out.solve_time_s = now_s() - start;
      return out;
    }
    in_fallback_ = true;
    fallback_heading_ = std::isfinite(x(2)) ? x(2) : 0.0;
  }
  out.tau = fallback(x, out.status);
  out.predicted_cost = std::numeric_limits<double>::quiet_NaN();
  prev_tau_ = out.tau;
  out.solve_time_s = now_s() - start;
  return out;
}

}  // namespace tandem::usv
