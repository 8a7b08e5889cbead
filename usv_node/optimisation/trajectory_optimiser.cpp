#include "usv_node/optimisation/trajectory_optimiser.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "shared/core/config_reader.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Uniform-dt check on X_ref's time stamps (s).
constexpr double kDtTolerance = 1e-6;
// Allocation round-trip slack of the thrust-bound check (N).
constexpr double kThrustSlackN = 1e-6;

core::HullState state_of(const TrajectoryPoint& p) {
  core::HullState x;
  x << p.x_m, p.y_m, p.psi_rad, p.u_mps, p.v_mps, p.r_radps;
  return x;
}

// The squared hinge w * max(0, v)^2 and its derivative in v.
inline double hinge(double v, double w, double& dv) {
  if (v <= 0.0) {
    dv = 0.0;
    return 0.0;
  }
  dv = 2.0 * w * v;
  return w * v * v;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const OptimiserAlgorithm kAllAlgorithms[] = {OptimiserAlgorithm::kLbfgs, OptimiserAlgorithm::kLbfgsFiniteDifference,
                                             OptimiserAlgorithm::kSubplex, OptimiserAlgorithm::kBobyqa};

}  // namespace

const char* to_string(OptimiserAlgorithm algorithm) {
  switch (algorithm) {
    case OptimiserAlgorithm::kLbfgs:
      return "lbfgs";
    case OptimiserAlgorithm::kLbfgsFiniteDifference:
      return "lbfgs_finite_difference";
    case OptimiserAlgorithm::kSubplex:
      return "subplex";
    case OptimiserAlgorithm::kBobyqa:
      return "bobyqa";
  }
  return "unknown";
}

const char* to_string(OptimiserStatus status) {
  switch (status) {
    case OptimiserStatus::kSuccess:
      return "success";
    case OptimiserStatus::kStoppedEarly:
      return "stopped_early";
    case OptimiserStatus::kInfeasible:
      return "infeasible";
    case OptimiserStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

void validate(const OptimiserConfig& c) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("OptimiserConfig: ") + what);
  };
  need(c.w_state.minCoeff() >= 0.0 && c.w_tau.minCoeff() >= 0.0 && c.w_tau_rate.minCoeff() >= 0.0,
       "weights must be >= 0");
  need(c.control_block_steps >= 1, "control_block_steps must be >= 1");
  need(c.feedback_along_gain_1ps >= 0.0 && c.feedback_surge_gain_1ps >= 0.0 && c.feedback_cross_gain_radpm >= 0.0 &&
           c.feedback_heading_gain_1ps2 >= 0.0 && c.feedback_yaw_rate_gain_1ps >= 0.0,
       "feedback gains must be >= 0");
  need(c.thrust_softening_n > 0.0, "thrust_softening_n must be > 0");
  need(c.thrust_reserve_n >= 0.0, "thrust_reserve_n must be >= 0");
  need(c.max_surge_speed_mps > c.min_surge_speed_mps, "max_surge_speed_mps must exceed min_surge_speed_mps");
  need(c.max_yaw_rate_radps > 0.0, "max_yaw_rate_radps must be > 0");
  need(c.terminal_position_tolerance_m > 0.0, "terminal_position_tolerance_m must be > 0");
  need(c.terminal_speed_tolerance_mps > 0.0, "terminal_speed_tolerance_mps must be > 0");
  need(c.clearance_penalty_weight > 0.0 && c.terminal_penalty_weight > 0.0 && c.speed_penalty_weight > 0.0,
       "penalty weights must be > 0");
  need(c.clearance_buffer_m >= 0.0 && c.speed_buffer >= 0.0, "buffers must be >= 0");
  need(c.terminal_buffer >= 0.0 && c.terminal_buffer < 1.0, "terminal_buffer must be in [0, 1)");
  need(c.penalty_growth >= 1.0, "penalty_growth must be >= 1");
  need(c.max_penalty_rounds >= 1, "max_penalty_rounds must be >= 1");
  need(c.max_time_s > 0.0, "max_time_s must be > 0");
  need(c.max_evaluations >= 1, "max_evaluations must be >= 1");
  need(c.relative_tolerance >= 0.0, "relative_tolerance must be >= 0");
  need(c.lbfgs_memory >= 1, "lbfgs_memory must be >= 1");
  need(c.finite_difference_step_n > 0.0, "finite_difference_step_n must be > 0");
  need(c.max_resimulation_error_m > 0.0, "max_resimulation_error_m must be > 0");
}

void read_optimiser_config(core::ConfigReader& reader, OptimiserConfig& c) {
  auto read_vector = [&reader](const std::string& key, auto& v) {
    if (!reader.has(key)) return;
    std::vector<double> values;
    reader.read(key, values);
    if (static_cast<Eigen::Index>(values.size()) != v.size()) {
      throw core::ConfigError(reader.path_of(key) + ": expected " + std::to_string(v.size()) + " numbers");
    }
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = values[static_cast<std::size_t>(i)];
  };
  read_vector("w_state", c.w_state);
  read_vector("w_tau", c.w_tau);
  read_vector("w_tau_rate", c.w_tau_rate);
  reader.read("control_block_steps", c.control_block_steps, core::positive<int>());
  reader.read("feedback_along_gain_1ps", c.feedback_along_gain_1ps, core::non_negative<double>());
  reader.read("feedback_surge_gain_1ps", c.feedback_surge_gain_1ps, core::non_negative<double>());
  reader.read("feedback_cross_gain_radpm", c.feedback_cross_gain_radpm, core::non_negative<double>());
  reader.read("feedback_heading_gain_1ps2", c.feedback_heading_gain_1ps2, core::non_negative<double>());
  reader.read("feedback_yaw_rate_gain_1ps", c.feedback_yaw_rate_gain_1ps, core::non_negative<double>());
  reader.read("thrust_softening_n", c.thrust_softening_n, core::positive<double>());
  reader.read("thrust_reserve_n", c.thrust_reserve_n, core::non_negative<double>());
  reader.read("max_surge_speed_mps", c.max_surge_speed_mps);
  reader.read("min_surge_speed_mps", c.min_surge_speed_mps);
  reader.read("max_yaw_rate_radps", c.max_yaw_rate_radps, core::positive<double>());
  reader.read("terminal_position_tolerance_m", c.terminal_position_tolerance_m, core::positive<double>());
  reader.read("terminal_speed_tolerance_mps", c.terminal_speed_tolerance_mps, core::positive<double>());
  reader.read("clearance_penalty_weight", c.clearance_penalty_weight, core::positive<double>());
  reader.read("clearance_buffer_m", c.clearance_buffer_m, core::non_negative<double>());
  reader.read("terminal_penalty_weight", c.terminal_penalty_weight, core::positive<double>());
  reader.read("terminal_buffer", c.terminal_buffer);  // range: validate()
  reader.read("speed_penalty_weight", c.speed_penalty_weight, core::positive<double>());
  reader.read("speed_buffer", c.speed_buffer, core::non_negative<double>());
  reader.read("penalty_growth", c.penalty_growth);  // range: validate()
  reader.read("max_penalty_rounds", c.max_penalty_rounds, core::positive<int>());
  if (reader.has("algorithm")) {
    std::string name;
    reader.read("algorithm", name, core::one_of({"lbfgs", "lbfgs_finite_difference", "subplex", "bobyqa"}));
    for (OptimiserAlgorithm a : kAllAlgorithms) {
      if (name == to_string(a)) c.algorithm = a;
    }
  }
  reader.read("max_time_s", c.max_time_s, core::positive<double>());
  reader.read("max_evaluations", c.max_evaluations, core::positive<int>());
  reader.read("relative_tolerance", c.relative_tolerance, core::non_negative<double>());
  reader.read("lbfgs_memory", c.lbfgs_memory, core::positive<int>());
  reader.read("finite_difference_step_n", c.finite_difference_step_n, core::positive<double>());
  reader.read("max_resimulation_error_m", c.max_resimulation_error_m, core::positive<double>());
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError(reader.file() + ": " + e.what());
  }
}

// ---------------------------------------------------------------------------

struct TrajectoryOptimiser::Evaluation {
  double paper_cost = 0.0;  // the paper's cost (no penalties, not normalised)
  double clearance = 0.0;   // sum of squared hinges of the tightened clearance constraints (m^2)
  double speed = 0.0;       // the same for the speed bounds ((m/s)^2, (rad/s)^2)
  double terminal = 0.0;    // the same for the goal, normalised by the tolerances
  double value = 0.0;       // the weighted sum asked for
  double violation = 0.0;   // sum of the true constraints' violations (0: feasible)
  bool feasible = false;
};

TrajectoryOptimiser::TrajectoryOptimiser(const core::OtterModel& model, const OptimiserConfig& config)
    : model_(model), config_(config) {
  validate(config_);
  if (thrust_hi() - thrust_lo() <= 4.0 * config_.thrust_softening_n) {
    throw std::invalid_argument(
        "OptimiserConfig: thrust_softening_n or thrust_reserve_n too large for the propellers' range");
  }
}

int TrajectoryOptimiser::variable_count(const Trajectory& x_ref) const {
  const int steps = static_cast<int>(x_ref.size()) - 1;
  if (steps < 1) return 0;
  const int blocks = (steps + config_.control_block_steps - 1) / config_.control_block_steps;
  return 2 * blocks;
}

double TrajectoryOptimiser::soft_clip(double t, double& slope) const {
  // Identity inside [lo + w, hi - w], constant outside [lo - w, hi + w],
  // quadratic blends between: C1, never outside [lo, hi].
  const double w = config_.thrust_softening_n;
  const double hi = thrust_hi();
  const double lo = thrust_lo();
  if (t >= hi + w) {
    slope = 0.0;
    return hi;
  }
  if (t > hi - w) {
    const double d = hi + w - t;
    slope = d / (2.0 * w);
    return hi - d * d / (4.0 * w);
  }
  if (t <= lo - w) {
    slope = 0.0;
    return lo;
  }
  if (t < lo + w) {
    const double d = t - lo + w;
    slope = d / (2.0 * w);
    return lo + d * d / (4.0 * w);
  }
  slope = 1.0;
  return t;
}

double TrajectoryOptimiser::traffic_floor_m(const core::HullState& x0) const {
  if (traffic_ == nullptr) return 0.0;
  return std::min(0.0, traffic_->margin_m(x0.head<2>(), 0.0));
}

void TrajectoryOptimiser::prepare(const Trajectory& x_ref, const core::HullState& x0) {
  const OptimiserConfig& c = config_;
  steps_ = x_ref.size() - 1;
  dt_ = x_ref[1].t_s - x_ref[0].t_s;
  x_ref_.resize(steps_ + 1);
  thrust_ref_.resize(steps_);
  gain_.resize(steps_);
  states_.resize(steps_ + 1);
  taus_.resize(steps_);
  clip_slope_.resize(steps_);
  a_.resize(steps_);
  b_.resize(steps_);
  for (std::size_t i = 0; i <= steps_; ++i) {
    x_ref_[i] = state_of(x_ref[i]);
    if (i > 0) x_ref_[i][2] = x_ref_[i - 1][2] + wrap_angle(x_ref_[i][2] - x_ref_[i - 1][2]);
  }
  x0_ = x0;
  x0_[2] = x_ref_[0][2] + wrap_angle(x0[2] - x_ref_[0][2]);
  psi_shift_ = x0_[2] - x0[2];
  traffic_floor_m_ = traffic_floor_m(x0);

  const double m11 = model_.params().mass_matrix(0, 0);
  const double m33 = model_.params().mass_matrix(2, 2);
  const double l = model_.params().lever_arm_m;
  Eigen::Matrix2d to_thrusts;  // (tau_u, tau_r) -> (port, starboard)
  to_thrusts << 0.5, 0.5 / l, 0.5, -0.5 / l;
  for (std::size_t i = 0; i < steps_; ++i) {
    const core::PropellerThrusts t = model_.thrusts_from_tau({x_ref[i].tau_u_n, x_ref[i].tau_r_nm});
    thrust_ref_[i] = Thrusts(t.port_n, t.starboard_n);
    const double cs = std::cos(x_ref_[i][2]);
    const double sn = std::sin(x_ref_[i][2]);
    Eigen::Matrix<double, 2, 6> k = Eigen::Matrix<double, 2, 6>::Zero();
    const double ku = m11 * c.feedback_surge_gain_1ps;
    k(0, 0) = ku * c.feedback_along_gain_1ps * cs;
    k(0, 1) = ku * c.feedback_along_gain_1ps * sn;
    k(0, 3) = ku;
    const double kh = m33 * c.feedback_heading_gain_1ps2;
    k(1, 0) = -kh * c.feedback_cross_gain_radpm * sn;
    k(1, 1) = kh * c.feedback_cross_gain_radpm * cs;
    k(1, 2) = kh;
    k(1, 5) = m33 * c.feedback_yaw_rate_gain_1ps;
    gain_[i] = to_thrusts * k;
  }
  // The warm start's paper cost normalises the objective.
  normaliser_ = 1.0;
  const std::vector<double> zero(static_cast<std::size_t>(variable_count(x_ref)), 0.0);
  Evaluation e;
  evaluate(nullptr, 0.0, zero.data(), nullptr, TermWeights{}, e);
  normaliser_ = std::isfinite(e.paper_cost) && e.paper_cost > 1e-9 ? e.paper_cost : 1.0;
}

void TrajectoryOptimiser::evaluate(const core::DistanceField* field, double inflation_radius_m, const double* p,
                                   double* gradient, const TermWeights& w, Evaluation& out) {
  const OptimiserConfig& c = config_;
  const std::size_t steps = steps_;
  const auto k = static_cast<std::size_t>(c.control_block_steps);
  const double l = model_.params().lever_arm_m;
  const bool need_jacobians = gradient != nullptr;
  const Eigen::Vector2d no_current = Eigen::Vector2d::Zero();

  // Forward rollout with the tracking feedback closed.
  states_[0] = x0_;
  for (std::size_t i = 0; i < steps; ++i) {
    const std::size_t blk = i / k;
    const Thrusts raw = thrust_ref_[i] + Thrusts(p[2 * blk], p[2 * blk + 1]) + gain_[i] * (x_ref_[i] - states_[i]);
    double s0 = 0.0;
    double s1 = 0.0;
    const double tp = soft_clip(raw[0], s0);
    const double ts = soft_clip(raw[1], s1);
    clip_slope_[i] = Thrusts(s0, s1);
    taus_[i] = core::HullControl(tp + ts, (tp - ts) * l);
    if (need_jacobians) {
      states_[i + 1] = model_.step_with_jacobians(states_[i], taus_[i], dt_, no_current, a_[i], b_[i]);
    } else {
      states_[i + 1] = model_.step(states_[i], taus_[i], dt_);
    }
  }

  const double paper_scale = w.paper / normaliser_;
  const double clear_target = inflation_radius_m + c.clearance_buffer_m;
  const core::HullState& x_final = x_ref_.back();
  const double pos_tol = c.terminal_position_tolerance_m * (1.0 - c.terminal_buffer);
  const double spd_tol = c.terminal_speed_tolerance_mps * (1.0 - c.terminal_buffer);
  const double u_hi = c.max_surge_speed_mps - c.speed_buffer;
  const double u_lo = c.min_surge_speed_mps + c.speed_buffer;
  const double r_hi = c.max_yaw_rate_radps - c.speed_buffer;

  double paper = 0.0;
  double g_clear = 0.0;
  double g_speed = 0.0;
  double g_term = 0.0;
  double violation = 0.0;
  // The terms at sample i and dl/dX_i of their weighted sum.
  const auto stage = [&](std::size_t i, core::HullState& dl) {
    const core::HullState& x = states_[i];
    const core::HullState e = x - x_ref_[i];
    paper += 0.5 * e.dot(c.w_state.cwiseProduct(e));
    dl = paper_scale * c.w_state.cwiseProduct(e);
    if (i == 0) return;  // the initial state is given: no constraint on it
    double dv = 0.0;
    if (field != nullptr) {
      Eigen::Vector2d g;
      const double d = field->distance(x[0], x[1], &g);
      g_clear += hinge(clear_target - d, 1.0, dv);
      dl[0] -= w.clearance * dv * g.x();
      dl[1] -= w.clearance * dv * g.y();
      violation += std::max(0.0, inflation_radius_m - d);
    }
    if (traffic_ != nullptr) {
      Eigen::Vector2d g;
      const double m = traffic_->margin_m(x.head<2>(), static_cast<double>(i) * dt_, &g);
      if (std::isfinite(m)) {
        g_clear += hinge(traffic_floor_m_ + c.clearance_buffer_m - m, 1.0, dv);
        dl[0] -= w.clearance * dv * g.x();
        dl[1] -= w.clearance * dv * g.y();
        violation += std::max(0.0, traffic_floor_m_ - m);
      }
    }
    g_speed += hinge(x[3] - u_hi, 1.0, dv);
    dl[3] += w.speed * dv;
    g_speed += hinge(u_lo - x[3], 1.0, dv);
    dl[3] -= w.speed * dv;
    g_speed += hinge(std::abs(x[5]) - r_hi, 1.0, dv);
    dl[5] += w.speed * (x[5] >= 0.0 ? dv : -dv);
    violation += std::max(0.0, x[3] - c.max_surge_speed_mps) + std::max(0.0, c.min_surge_speed_mps - x[3]) +
                 std::max(0.0, std::abs(x[5]) - c.max_yaw_rate_radps);
    if (i == steps) {
      // Normalised by the tolerances.
      const Eigen::Vector2d ep = x.head<2>() - x_final.head<2>();
      const double dist = ep.norm();
      const double sp = 1.0 / c.terminal_position_tolerance_m;
      g_term += hinge((dist - pos_tol) * sp, 1.0, dv);
      if (dist > 0.0) {
        dl[0] += w.terminal * dv * sp * ep.x() / dist;
        dl[1] += w.terminal * dv * sp * ep.y() / dist;
      }
      violation += std::max(0.0, dist - c.terminal_position_tolerance_m);
      const double ss = 1.0 / c.terminal_speed_tolerance_mps;
      for (int j = 3; j <= 4; ++j) {
        const double es = x[j] - x_final[j];
        g_term += hinge((std::abs(es) - spd_tol) * ss, 1.0, dv);
        dl[j] += w.terminal * ss * (es >= 0.0 ? dv : -dv);
        violation += std::max(0.0, std::abs(es) - c.terminal_speed_tolerance_mps);
      }
    }
  };

  // Control costs (the paper's: 1/2 tau^T W_tau tau + 1/2 dtau^T W_u dtau).
  for (std::size_t i = 0; i < steps; ++i) {
    paper += 0.5 * taus_[i].dot(c.w_tau.cwiseProduct(taus_[i]));
    if (i > 0) {
      const core::HullControl d = taus_[i] - taus_[i - 1];
      paper += 0.5 * d.dot(c.w_tau_rate.cwiseProduct(d));
    }
  }

  // Reverse pass. With mu_i the adjoint of the thrust before the clip:
  //   mu_tau_i = dl/dtau_i + B_i^T lambda_{i+1},
  //   mu_i     = slope_i .* (allocation^T mu_tau_i),
  //   lambda_i = dl/dX_i + A_i^T lambda_{i+1} - G_i^T mu_i,
  //   dJ/dp_b  = sum over the block's samples of mu_i.
  if (gradient != nullptr) std::fill(gradient, gradient + 2 * ((steps + k - 1) / k), 0.0);
  core::HullState lambda = core::HullState::Zero();
  core::HullState dl;
  for (std::size_t i = steps + 1; i-- > 0;) {
    stage(i, dl);
    if (gradient == nullptr) continue;
    if (i < steps) {
      core::HullControl mu_tau = b_[i].transpose() * lambda;
      core::HullControl gs = c.w_tau.cwiseProduct(taus_[i]);
      if (i > 0) gs += c.w_tau_rate.cwiseProduct(taus_[i] - taus_[i - 1]);
      if (i + 1 < steps) gs -= c.w_tau_rate.cwiseProduct(taus_[i + 1] - taus_[i]);
      mu_tau += paper_scale * gs;
      // tau_u = Tp + Ts, tau_r = (Tp - Ts) l.
      const Thrusts mu(clip_slope_[i][0] * (mu_tau[0] + l * mu_tau[1]),
                       clip_slope_[i][1] * (mu_tau[0] - l * mu_tau[1]));
      const std::size_t blk = i / k;
      gradient[2 * blk] += mu[0];
      gradient[2 * blk + 1] += mu[1];
      lambda = dl + a_[i].transpose() * lambda - gain_[i].transpose() * mu;
    } else {
      lambda = dl;
    }
  }
  out.paper_cost = paper;
  out.clearance = g_clear;
  out.speed = g_speed;
  out.terminal = g_term;
  out.value = paper_scale * paper + w.clearance * g_clear + w.speed * g_speed + w.terminal * g_term;
  out.violation = violation;
  out.feasible = violation <= 0.0 && std::isfinite(paper);
}

double TrajectoryOptimiser::objective(const Trajectory& x_ref, const core::HullState& x0,
                                      const core::DistanceField* field, double inflation_radius_m,
                                      const Eigen::VectorXd& p, Eigen::VectorXd* gradient, double penalty_scale) {
  prepare(x_ref, x0);
  if (gradient != nullptr) gradient->resize(p.size());
  Evaluation e;
  evaluate(field, inflation_radius_m, p.data(), gradient != nullptr ? gradient->data() : nullptr,
           penalty_weights(penalty_scale), e);
  return e.value;
}

TrajectoryOptimiser::TermWeights TrajectoryOptimiser::penalty_weights(double penalty_scale) const {
  TermWeights w;
  w.clearance = config_.clearance_penalty_weight * penalty_scale;
  w.speed = config_.speed_penalty_weight * penalty_scale;
  w.terminal = config_.terminal_penalty_weight * penalty_scale;
  return w;
}

Trajectory TrajectoryOptimiser::trajectory_of_rollout(const Trajectory& x_ref) const {
  Trajectory out(x_ref.size());
  double s = x_ref.front().s_m;
  for (std::size_t i = 0; i <= steps_; ++i) {
    const core::HullState& x = states_[i];
    const core::HullControl& tau = taus_[std::min(i, steps_ - 1)];
    TrajectoryPoint& q = out[i];
    if (i > 0) s += std::hypot(x[0] - states_[i - 1][0], x[1] - states_[i - 1][1]);
    q.t_s = x_ref[i].t_s;
    q.s_m = s;
    q.x_m = x[0];
    q.y_m = x[1];
    q.psi_rad = x[2] - psi_shift_;
    q.u_mps = x[3];
    q.v_mps = x[4];
    q.r_radps = x[5];
    q.tau_u_n = tau[0];
    q.tau_r_nm = tau[1];
  }
  return out;
}

double TrajectoryOptimiser::paper_cost(const Trajectory& t, const Trajectory& x_ref) const {
  const OptimiserConfig& c = config_;
  double j = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    core::HullState e = state_of(t[i]) - state_of(x_ref[i]);
    e[2] = wrap_angle(e[2]);
    j += 0.5 * e.dot(c.w_state.cwiseProduct(e));
    if (i + 1 < t.size()) {
      const core::HullControl tau(t[i].tau_u_n, t[i].tau_r_nm);
      j += 0.5 * tau.dot(c.w_tau.cwiseProduct(tau));
      if (i > 0) {
        const core::HullControl d = tau - core::HullControl(t[i - 1].tau_u_n, t[i - 1].tau_r_nm);
        j += 0.5 * d.dot(c.w_tau_rate.cwiseProduct(d));
      }
    }
  }
  return j;
}

FeasibilityReport TrajectoryOptimiser::check(const Trajectory& t, const Trajectory& x_ref, const core::HullState& x0,
                                             const core::DistanceField* field, double inflation_radius_m) const {
  const OptimiserConfig& c = config_;
  FeasibilityReport r;
  r.min_clearance_m = kInf;
  r.min_traffic_margin_m = kInf;
  if (t.size() != x_ref.size() || t.size() < 2) return r;
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  core::HullState x = x0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const TrajectoryPoint& q = t[i];
    r.max_resimulation_error_m = std::max(r.max_resimulation_error_m, std::hypot(q.x_m - x[0], q.y_m - x[1]));
    const core::HullControl tau(q.tau_u_n, q.tau_r_nm);
    const core::PropellerThrusts th = model_.thrusts_from_tau(tau);
    for (double v : {th.port_n, th.starboard_n}) {
      r.max_thrust_violation_n = std::max({r.max_thrust_violation_n, v - thrust_hi(), thrust_lo() - v});
    }
    if (i > 0) {
      r.max_speed_violation = std::max({r.max_speed_violation, q.u_mps - c.max_surge_speed_mps,
                                        c.min_surge_speed_mps - q.u_mps, std::abs(q.r_radps) - c.max_yaw_rate_radps});
      if (field != nullptr) r.min_clearance_m = std::min(r.min_clearance_m, field->distance(q.x_m, q.y_m));
      if (traffic_ != nullptr) {
        r.min_traffic_margin_m = std::min(
            r.min_traffic_margin_m, traffic_->margin_m(Eigen::Vector2d(q.x_m, q.y_m), static_cast<double>(i) * dt));
      }
    }
    if (i + 1 < t.size()) x = model_.step(x, tau, dt);
  }
  const TrajectoryPoint& e = t.back();
  const TrajectoryPoint& f = x_ref.back();
  r.terminal_position_error_m = std::hypot(e.x_m - f.x_m, e.y_m - f.y_m);
  r.terminal_speed_error_mps = std::max(std::abs(e.u_mps - f.u_mps), std::abs(e.v_mps - f.v_mps));
  r.feasible = r.max_resimulation_error_m <= c.max_resimulation_error_m && r.max_thrust_violation_n <= kThrustSlackN &&
               r.max_speed_violation <= 0.0 && (field == nullptr || r.min_clearance_m >= inflation_radius_m) &&
               r.min_traffic_margin_m >= traffic_floor_m(x0) &&
               r.terminal_position_error_m <= c.terminal_position_tolerance_m &&
               r.terminal_speed_error_mps <= c.terminal_speed_tolerance_mps;
  return r;
}

// ---------------------------------------------------------------------------

struct TrajectoryOptimiser::Problem {
  TrajectoryOptimiser* self = nullptr;
  const core::DistanceField* field = nullptr;
  double inflation = 0.0;
  TermWeights weights;
  bool finite_difference = false;
  int evaluations = 0;
  // The cheapest feasible point seen, and the least infeasible one.
  Eigen::VectorXd best_feasible;
  double best_feasible_cost = kInf;
  Eigen::VectorXd least_violation;
  double least_violation_value = kInf;
  std::vector<double> work;

  void record(unsigned n, const double* x, const Evaluation& e) {
    if (e.feasible && e.paper_cost < best_feasible_cost) {
      best_feasible_cost = e.paper_cost;
      best_feasible = Eigen::Map<const Eigen::VectorXd>(x, n);
    }
    const double v = e.violation + 1e-12 * e.paper_cost;
    if (!e.feasible && v < least_violation_value) {
      least_violation_value = v;
      least_violation = Eigen::Map<const Eigen::VectorXd>(x, n);
    }
  }

  static double objective(unsigned n, const double* x, double* grad, void* data) {
    Problem* p = static_cast<Problem*>(data);
    ++p->evaluations;
    Evaluation e;
    p->self->evaluate(p->field, p->inflation, x, grad != nullptr && !p->finite_difference ? grad : nullptr, p->weights,
                      e);
    p->record(n, x, e);
    if (grad != nullptr && p->finite_difference) {
      p->work.assign(x, x + n);
      const double h = p->self->config_.finite_difference_step_n;
      for (unsigned j = 0; j < n; ++j) {
        Evaluation ep;
        Evaluation em;
        p->work[j] = x[j] + h;
        p->self->evaluate(p->field, p->inflation, p->work.data(), nullptr, p->weights, ep);
        p->work[j] = x[j] - h;
        p->self->evaluate(p->field, p->inflation, p->work.data(), nullptr, p->weights, em);
        p->work[j] = x[j];
        grad[j] = (ep.value - em.value) / (2.0 * h);
      }
    }
    return std::isfinite(e.value) ? e.value : std::numeric_limits<double>::max();
  }
};

OptimiserResult TrajectoryOptimiser::optimise(const Trajectory& x_ref, const core::HullState& x0,
                                              const core::DistanceField* field, double inflation_radius_m) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimiserResult result;
  // --- input checks ---------------------------------------------------------
  if (x_ref.size() < 2) {
    result.reason = "X_ref needs at least 2 samples";
    return result;
  }
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  if (!(dt > 0.0) || !x0.allFinite() || !std::isfinite(inflation_radius_m)) {
    result.reason = "non-positive dt, or a non-finite initial state or inflation radius";
    return result;
  }
  for (std::size_t i = 0; i < x_ref.size(); ++i) {
    const double dti = i > 0 ? x_ref[i].t_s - x_ref[i - 1].t_s : dt;
    if (std::abs(dti - dt) > kDtTolerance || !state_of(x_ref[i]).allFinite() || !std::isfinite(x_ref[i].tau_u_n) ||
        !std::isfinite(x_ref[i].tau_r_nm)) {
      result.reason = "X_ref is not uniformly sampled or holds non-finite numbers (sample " + std::to_string(i) + ")";
      return result;
    }
  }

  const OptimiserConfig& c = config_;
  const int n = variable_count(x_ref);
  prepare(x_ref, x0);
  result.cost_reference = normaliser_;
  Problem problem;
  problem.self = this;
  problem.field = field;
  problem.inflation = inflation_radius_m;
  problem.finite_difference = c.algorithm == OptimiserAlgorithm::kLbfgsFiniteDifference;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  {
    Evaluation e;
    evaluate(field, inflation_radius_m, p.data(), nullptr, TermWeights{}, e);
    problem.record(static_cast<unsigned>(n), p.data(), e);
  }

  nlopt_algorithm algorithm = NLOPT_LD_LBFGS;
  switch (c.algorithm) {
    case OptimiserAlgorithm::kLbfgs:
    case OptimiserAlgorithm::kLbfgsFiniteDifference:
      algorithm = NLOPT_LD_LBFGS;
      break;
    case OptimiserAlgorithm::kSubplex:
      algorithm = NLOPT_LN_SBPLX;
      break;
    case OptimiserAlgorithm::kBobyqa:
      algorithm = NLOPT_LN_BOBYQA;
      break;
  }
  // The corrections never need to exceed the propellers' range.
  const double range = model_.max_thrust_n() - model_.min_thrust_n();
  const std::vector<double> lower(static_cast<std::size_t>(n), -range);
  const std::vector<double> upper(static_cast<std::size_t>(n), range);

  nlopt_result last = NLOPT_SUCCESS;
  bool converged_feasible = false;
  for (int round = 0; round < c.max_penalty_rounds; ++round) {
    const double remaining = c.max_time_s - seconds_since(t0);
    if (remaining <= 0.0) {
      last = NLOPT_MAXTIME_REACHED;
      break;
    }
    problem.weights = penalty_weights(std::pow(c.penalty_growth, round));
    nlopt_opt opt = nlopt_create(algorithm, static_cast<unsigned>(n));
    if (opt == nullptr) {
      result.status = OptimiserStatus::kInvalidInput;
      result.reason = "NLopt could not create the solver";
      return result;
    }
    nlopt_set_min_objective(opt, &Problem::objective, &problem);
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_maxtime(opt, remaining);
    nlopt_set_maxeval(opt, c.max_evaluations);
    nlopt_set_ftol_rel(opt, c.relative_tolerance);
    if (algorithm == NLOPT_LD_LBFGS) nlopt_set_vector_storage(opt, static_cast<unsigned>(c.lbfgs_memory));
    if (algorithm != NLOPT_LD_LBFGS) nlopt_set_initial_step1(opt, 2.0);
    std::vector<double> xv(p.data(), p.data() + n);
    double f = 0.0;
    last = nlopt_optimize(opt, xv.data(), &f);
    nlopt_destroy(opt);
    ++result.penalty_rounds;
    if (last < 0 && last != NLOPT_ROUNDOFF_LIMITED) break;  // failure: keep what was recorded
    p = Eigen::Map<Eigen::VectorXd>(xv.data(), n);
    Evaluation e;
    evaluate(field, inflation_radius_m, p.data(), nullptr, TermWeights{}, e);
    problem.record(static_cast<unsigned>(n), p.data(), e);
    if (last == NLOPT_MAXTIME_REACHED) break;
    if (e.feasible) {
      converged_feasible = last != NLOPT_MAXEVAL_REACHED;
      break;
    }
  }
  std::ostringstream words;
  words << "nlopt " << to_string(c.algorithm) << " returned " << nlopt_result_to_string(last) << " after "
        << result.penalty_rounds << " penalty round(s), " << problem.evaluations << " evaluations";
  result.iterations = problem.evaluations;

  const bool have_feasible = std::isfinite(problem.best_feasible_cost);
  const Eigen::VectorXd& chosen = have_feasible ? problem.best_feasible : problem.least_violation;
  {
    Evaluation e;
    evaluate(field, inflation_radius_m, chosen.data(), nullptr, TermWeights{}, e);
  }
  result.trajectory = trajectory_of_rollout(x_ref);
  result.cost_optimised = paper_cost(result.trajectory, x_ref);
  result.feasibility = check(result.trajectory, x_ref, x0, field, inflation_radius_m);
  result.solve_time_s = seconds_since(t0);
  if (!result.feasibility.feasible) {
    result.status = OptimiserStatus::kInfeasible;
    words << "; no feasible trajectory found (min clearance " << result.feasibility.min_clearance_m
          << " m, margin to the traffic " << result.feasibility.min_traffic_margin_m << " m, terminal error "
          << result.feasibility.terminal_position_error_m << " m, speed violation "
          << result.feasibility.max_speed_violation << ")";
  } else if (converged_feasible) {
    result.status = OptimiserStatus::kSuccess;
    words << "; converged, feasible";
  } else {
    result.status = OptimiserStatus::kStoppedEarly;
    words << "; stopped before convergence: the best feasible trajectory found";
  }
  result.reason = words.str();
  return result;
}

}  // namespace tandem::usv
