#include "usv_node/optimisation/trajectory_optimiser.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "shared/core/config_reader.hpp"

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

}  // namespace

const char* to_string(OptimiserAlgorithm algorithm) {
  switch (algorithm) {
    case OptimiserAlgorithm::kLbfgs: return "lbfgs";
    case OptimiserAlgorithm::kMma: return "mma";
    case OptimiserAlgorithm::kMmaFiniteDifference: return "mma_finite_difference";
    case OptimiserAlgorithm::kLbfgsFiniteDifference: return "lbfgs_finite_difference";
    case OptimiserAlgorithm::kSubplex: return "subplex";
    case OptimiserAlgorithm::kBobyqa: return "bobyqa";
  }
  return "unknown";
}

const char* to_string(OptimiserStatus status) {
  switch (status) {
    case OptimiserStatus::kSuccess: return "success";
    case OptimiserStatus::kStoppedEarly: return "stopped_early";
    case OptimiserStatus::kInfeasible: return "infeasible";
    case OptimiserStatus::kInvalidInput: return "invalid_input";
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
  reader.read("max_surge_speed_mps", c.max_surge_speed_mps);
  reader.read("min_surge_speed_mps", c.min_surge_speed_mps);
  reader.read("max_yaw_rate_radps", c.max_yaw_rate_radps, core::positive<double>());
  reader.read("terminal_position_tolerance_m", c.terminal_position_tolerance_m, core::positive<double>());
  reader.read("terminal_speed_tolerance_mps", c.terminal_speed_tolerance_mps, core::positive<double>());
  reader.read("clearance_penalty_weight", c.clearance_penalty_weight, core::positive<double>());
  reader.read("clearance_buffer_m", c.clearance_buffer_m, core::non_negative<double>());
  reader.read("terminal_penalty_weight", c.terminal_penalty_weight, core::positive<double>());
  reader.read("terminal_buffer", c.terminal_buffer, core::in_range(0.0, 0.99));
  reader.read("speed_penalty_weight", c.speed_penalty_weight, core::positive<double>());
  reader.read("speed_buffer", c.speed_buffer, core::non_negative<double>());
  reader.read("penalty_growth", c.penalty_growth, core::in_range(1.0, 1e6));
  reader.read("max_penalty_rounds", c.max_penalty_rounds, core::positive<int>());
  if (reader.has("algorithm")) {
    std::string name;
    reader.read("algorithm", name,
                core::one_of({"lbfgs", "mma", "mma_finite_difference", "lbfgs_finite_difference", "subplex",
                              "bobyqa"}));
    for (OptimiserAlgorithm a : {OptimiserAlgorithm::kLbfgs, OptimiserAlgorithm::kMma,
                                 OptimiserAlgorithm::kMmaFiniteDifference,
                                 OptimiserAlgorithm::kLbfgsFiniteDifference, OptimiserAlgorithm::kSubplex,
                                 OptimiserAlgorithm::kBobyqa}) {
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
  double seed_cost = 0.0;     // the seed's cost (no penalties)
  double clearance = 0.0;     // sum of squared hinges of the tightened clearance constraints (m^2)
  double speed = 0.0;         // the same for the speed bounds ((m/s)^2, (rad/s)^2)
  double terminal = 0.0;      // the same for the goal, normalised by the tolerances
  double value = 0.0;         // the weighted sum asked for
  double violation = 0.0;     // sum of the true constraints' violations (0: feasible)
  bool feasible = false;
};

TrajectoryOptimiser::TrajectoryOptimiser(const core::OtterModel& model, const OptimiserConfig& config)
    : model_(model), config_(config) {
  validate(config_);
}

int TrajectoryOptimiser::variable_count(const Trajectory& x_ref) const {
  const int steps = static_cast<int>(x_ref.size()) - 1;
  if (steps < 1) return 0;
  const int blocks = (steps + config_.control_block_steps - 1) / config_.control_block_steps;
  return 2 * blocks;
}

Eigen::VectorXd TrajectoryOptimiser::warm_start(const Trajectory& x_ref, const core::HullState& x0) const {
  const OptimiserConfig& c = config_;
  const int n = variable_count(x_ref);
  Eigen::VectorXd t(n);
  const int k = c.control_block_steps;
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  const double m11 = model_.params().mass_matrix(0, 0);
  const double m33 = model_.params().mass_matrix(2, 2);
  core::HullState x = x0;
  for (int b = 0; b < n / 2; ++b) {
    const std::size_t i0 = static_cast<std::size_t>(b * k);
    const TrajectoryPoint& p = x_ref[i0];
    const double ex = p.x_m - x[0];
    const double ey = p.y_m - x[1];
    const double along = std::cos(x[2]) * ex + std::sin(x[2]) * ey;
    const double cross = -std::sin(p.psi_rad) * ex + std::cos(p.psi_rad) * ey;
    const double u_cmd = p.u_mps + c.warm_start_along_gain_1ps * along;
    const double psi_cmd = p.psi_rad + std::atan(c.warm_start_cross_gain_1pm * cross);
    core::HullControl tau(p.tau_u_n + m11 * c.warm_start_surge_gain_1ps * (u_cmd - x[3]),
                          p.tau_r_nm + m33 * (c.warm_start_heading_gain_1ps2 * (psi_cmd - x[2]) +
                                              c.warm_start_yaw_rate_gain_1ps * (p.r_radps - x[5])));
    const core::PropellerThrusts pt = model_.thrusts_from_tau(tau);
    t[2 * b] = std::clamp(pt.port_n, model_.min_thrust_n(), model_.max_thrust_n());
    t[2 * b + 1] = std::clamp(pt.starboard_n, model_.min_thrust_n(), model_.max_thrust_n());
    const core::HullControl applied = model_.tau_from_thrusts({t[2 * b], t[2 * b + 1]});
    for (std::size_t i = i0; i < std::min(i0 + static_cast<std::size_t>(k), x_ref.size() - 1); ++i) {
      x = model_.step(x, applied, dt);
    }
  }
  return t;
}

void TrajectoryOptimiser::evaluate(const Trajectory& x_ref, const core::HullState& x0,
                                   const core::DistanceField* field, double inflation_radius_m,
                                   const double* thrusts, double* gradient, const TermWeights& w,
                                   Evaluation& out) {
  const OptimiserConfig& c = config_;
  const std::size_t steps = x_ref.size() - 1;
  const int k = c.control_block_steps;
  const int n = variable_count(x_ref);
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  const double lever = model_.params().lever_arm_m;
  // Forward rollout, reused while the thrusts (and the problem) stay the same.
  const bool need_jacobians = gradient != nullptr;
  const bool cached = cache_valid_ && (cache_has_jacobians_ || !need_jacobians) &&
                      cached_thrusts_.size() == static_cast<std::size_t>(n) &&
                      std::equal(cached_thrusts_.begin(), cached_thrusts_.end(), thrusts);
  if (!cached) {
    states_.resize(steps + 1);
    taus_.resize(steps);
    a_.resize(steps);
    b_.resize(steps);
    for (std::size_t i = 0; i < steps; ++i) {
      const std::size_t blk = i / static_cast<std::size_t>(k);
      taus_[i] = model_.tau_from_thrusts({thrusts[2 * blk], thrusts[2 * blk + 1]});
    }
    states_[0] = x0;
    const Eigen::Vector2d no_current = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < steps; ++i) {
      if (need_jacobians) {
        states_[i + 1] = model_.step_with_jacobians(states_[i], taus_[i], dt, no_current, a_[i], b_[i]);
      } else {
        states_[i + 1] = model_.step(states_[i], taus_[i], dt);
      }
    }
    cached_thrusts_.assign(thrusts, thrusts + n);
    cache_valid_ = true;
    cache_has_jacobians_ = need_jacobians;
  }
  tau_gradient_.resize(steps);

  const double clear_target = inflation_radius_m + c.clearance_buffer_m;
  const core::HullState x_final = state_of(x_ref.back());
  const double pos_tol = c.terminal_position_tolerance_m * (1.0 - c.terminal_buffer);
  const double spd_tol = c.terminal_speed_tolerance_mps * (1.0 - c.terminal_buffer);
  const double u_hi = c.max_surge_speed_mps - c.speed_buffer;
  const double u_lo = c.min_surge_speed_mps + c.speed_buffer;
  const double r_hi = c.max_yaw_rate_radps - c.speed_buffer;

  double seed = 0.0;
  double g_clear = 0.0;
  double g_speed = 0.0;
  double g_term = 0.0;
  double violation = 0.0;
  // dl/dX_i of the weighted sum of the terms at sample i.
  const auto stage = [&](std::size_t i, core::HullState& dl) {
    const core::HullState& x = states_[i];
    const core::HullState e = x - state_of(x_ref[i]);
    seed += 0.5 * e.dot(c.w_state.cwiseProduct(e));
    dl = w.seed * c.w_state.cwiseProduct(e);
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

  // Control costs (seed: 1/2 tau^T W_tau tau + 1/2 dtau^T W_u dtau).
  for (std::size_t i = 0; i < steps; ++i) {
    seed += 0.5 * taus_[i].dot(c.w_tau.cwiseProduct(taus_[i]));
    if (i > 0) {
      const core::HullControl d = taus_[i] - taus_[i - 1];
      seed += 0.5 * d.dot(c.w_tau_rate.cwiseProduct(d));
    }
  }

  // Reverse pass: lambda_i = dl_i/dX_i + A_i^T lambda_{i+1}; dJ/dtau_i = dl/dtau_i + B_i^T lambda_{i+1}.
  core::HullState lambda = core::HullState::Zero();
  core::HullState dl;
  for (std::size_t i = steps + 1; i-- > 0;) {
    stage(i, dl);
    if (gradient == nullptr) continue;
    if (i < steps) {
      core::HullControl g = b_[i].transpose() * lambda;
      if (w.seed != 0.0) {
        core::HullControl gs = c.w_tau.cwiseProduct(taus_[i]);
        if (i > 0) gs += c.w_tau_rate.cwiseProduct(taus_[i] - taus_[i - 1]);
        if (i + 1 < steps) gs -= c.w_tau_rate.cwiseProduct(taus_[i + 1] - taus_[i]);
        g += w.seed * gs;
      }
      tau_gradient_[i] = g;
      lambda = dl + a_[i].transpose() * lambda;
    } else {
      lambda = dl;
    }
  }
  if (gradient != nullptr) {
    std::fill(gradient, gradient + n, 0.0);
    // tau_u = Tp + Ts, tau_r = (Tp - Ts) l.
    for (std::size_t i = 0; i < steps; ++i) {
      const std::size_t blk = i / static_cast<std::size_t>(k);
      gradient[2 * blk] += tau_gradient_[i][0] + lever * tau_gradient_[i][1];
      gradient[2 * blk + 1] += tau_gradient_[i][0] - lever * tau_gradient_[i][1];
    }
  }
  out.seed_cost = seed;
  out.clearance = g_clear;
  out.speed = g_speed;
  out.terminal = g_term;
  out.value = w.seed * seed + w.clearance * g_clear + w.speed * g_speed + w.terminal * g_term;
  out.violation = violation;
  out.feasible = violation <= 0.0 && std::isfinite(seed);
}

double TrajectoryOptimiser::objective(const Trajectory& x_ref, const core::HullState& x0,
                                      const core::DistanceField* field, double inflation_radius_m,
                                      const Eigen::VectorXd& thrusts, Eigen::VectorXd* gradient,
                                      double penalty_scale) {
  if (gradient != nullptr) gradient->resize(thrusts.size());
  Evaluation e;
  cache_valid_ = false;  // another problem than the cached one, maybe
  evaluate(x_ref, x0, field, inflation_radius_m, thrusts.data(), gradient != nullptr ? gradient->data() : nullptr,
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

Trajectory TrajectoryOptimiser::rollout(const Trajectory& x_ref, const core::HullState& x0,
                                        const Eigen::VectorXd& thrusts) const {
  const std::size_t steps = x_ref.size() - 1;
  const int k = config_.control_block_steps;
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  Trajectory out(x_ref.size());
  core::HullState x = x0;
  double s = x_ref.front().s_m;
  for (std::size_t i = 0; i <= steps; ++i) {
    const std::size_t blk = std::min(i, steps - 1) / static_cast<std::size_t>(k);
    const core::HullControl tau = model_.tau_from_thrusts({thrusts[2 * blk], thrusts[2 * blk + 1]});
    TrajectoryPoint& p = out[i];
    if (i > 0) s += std::hypot(x[0] - out[i - 1].x_m, x[1] - out[i - 1].y_m);
    p.t_s = x_ref[i].t_s;
    p.s_m = s;
    p.x_m = x[0];
    p.y_m = x[1];
    p.psi_rad = x[2];
    p.u_mps = x[3];
    p.v_mps = x[4];
    p.r_radps = x[5];
    p.tau_u_n = tau[0];
    p.tau_r_nm = tau[1];
    if (i < steps) x = model_.step(x, tau, dt);
  }
  return out;
}

double TrajectoryOptimiser::seed_cost(const Trajectory& t, const Trajectory& x_ref) const {
  const OptimiserConfig& c = config_;
  double j = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const core::HullState e = state_of(t[i]) - state_of(x_ref[i]);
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
  if (t.size() != x_ref.size() || t.size() < 2) return r;
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  core::HullState x = x0;
  bool ok = true;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const TrajectoryPoint& p = t[i];
    r.max_resimulation_error_m = std::max(r.max_resimulation_error_m, std::hypot(p.x_m - x[0], p.y_m - x[1]));
    const core::HullControl tau(p.tau_u_n, p.tau_r_nm);
    const core::PropellerThrusts th = model_.thrusts_from_tau(tau);
    for (double v : {th.port_n, th.starboard_n}) {
      r.max_thrust_violation_n = std::max(
          {r.max_thrust_violation_n, v - model_.max_thrust_n(), model_.min_thrust_n() - v});
    }
    if (i > 0) {
      r.max_speed_violation = std::max({r.max_speed_violation, p.u_mps - c.max_surge_speed_mps,
                                        c.min_surge_speed_mps - p.u_mps, std::abs(p.r_radps) - c.max_yaw_rate_radps});
      if (field != nullptr) r.min_clearance_m = std::min(r.min_clearance_m, field->distance(p.x_m, p.y_m));
    }
    if (i + 1 < t.size()) x = model_.step(x, tau, dt);
  }
  const TrajectoryPoint& e = t.back();
  const TrajectoryPoint& f = x_ref.back();
  r.terminal_position_error_m = std::hypot(e.x_m - f.x_m, e.y_m - f.y_m);
  r.terminal_speed_error_mps = std::max(std::abs(e.u_mps - f.u_mps), std::abs(e.v_mps - f.v_mps));
  ok = r.max_resimulation_error_m <= c.max_resimulation_error_m && r.max_thrust_violation_n <= kThrustSlackN &&
       r.max_speed_violation <= 0.0 && (field == nullptr || r.min_clearance_m >= inflation_radius_m) &&
       r.terminal_position_error_m <= c.terminal_position_tolerance_m &&
       r.terminal_speed_error_mps <= c.terminal_speed_tolerance_mps;
  r.feasible = ok;
  return r;
}

// ---------------------------------------------------------------------------

struct TrajectoryOptimiser::Problem {
  TrajectoryOptimiser* self = nullptr;
  const Trajectory* x_ref = nullptr;
  const core::HullState* x0 = nullptr;
  const core::DistanceField* field = nullptr;
  double inflation = 0.0;
  TermWeights objective_weights;
  bool finite_difference = false;
  int evaluations = 0;
  // The cheapest feasible point seen, and the least infeasible one.
  Eigen::VectorXd best_feasible;
  double best_feasible_cost = kInf;
  Eigen::VectorXd least_violation;
  double least_violation_value = kInf;
  std::vector<double> work;

  // One aggregated constraint of the constrained form: term - bound <= 0.
  struct Constraint {
    Problem* problem = nullptr;
    TermWeights weights;
    double bound = 0.0;
  };
  Constraint constraints[3];

  double value(unsigned n, const double* x, double* grad, const TermWeights& w, bool record_it) {
    Evaluation e;
    self->evaluate(*x_ref, *x0, field, inflation, x, grad != nullptr && !finite_difference ? grad : nullptr, w, e);
    if (record_it) record(n, x, e);
    const double f = e.value;
    if (grad != nullptr && finite_difference) {
      work.assign(x, x + n);
      const double h = self->config_.finite_difference_step_n;
      for (unsigned j = 0; j < n; ++j) {
        Evaluation ep;
        Evaluation em;
        work[j] = x[j] + h;
        self->evaluate(*x_ref, *x0, field, inflation, work.data(), nullptr, w, ep);
        work[j] = x[j] - h;
        self->evaluate(*x_ref, *x0, field, inflation, work.data(), nullptr, w, em);
        work[j] = x[j];
        grad[j] = (ep.value - em.value) / (2.0 * h);
      }
    }
    return std::isfinite(f) ? f : std::numeric_limits<double>::max();
  }

  void record(unsigned n, const double* x, const Evaluation& e) {
    if (e.feasible && e.seed_cost < best_feasible_cost) {
      best_feasible_cost = e.seed_cost;
      best_feasible = Eigen::Map<const Eigen::VectorXd>(x, n);
    }
    const double v = e.violation + 1e-12 * e.seed_cost;
    if (!e.feasible && v < least_violation_value) {
      least_violation_value = v;
      least_violation = Eigen::Map<const Eigen::VectorXd>(x, n);
    }
  }

  static double objective(unsigned n, const double* x, double* grad, void* data) {
    Problem* p = static_cast<Problem*>(data);
    ++p->evaluations;
    return p->value(n, x, grad, p->objective_weights, true);
  }
  static double constraint(unsigned n, const double* x, double* grad, void* data) {
    Constraint* c = static_cast<Constraint*>(data);
    return c->problem->value(n, x, grad, c->weights, false) - c->bound;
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
  for (std::size_t i = 1; i < x_ref.size(); ++i) {
    const double dti = x_ref[i].t_s - x_ref[i - 1].t_s;
    if (std::abs(dti - dt) > kDtTolerance || !state_of(x_ref[i]).allFinite()) {
      result.reason = "X_ref is not uniformly sampled or holds non-finite numbers (sample " + std::to_string(i) + ")";
      return result;
    }
  }

  const OptimiserConfig& c = config_;
  const int n = variable_count(x_ref);
  Problem problem;
  problem.self = this;
  problem.x_ref = &x_ref;
  problem.x0 = &x0;
  problem.field = field;
  problem.inflation = inflation_radius_m;
  problem.finite_difference = c.algorithm == OptimiserAlgorithm::kLbfgsFiniteDifference ||
                              c.algorithm == OptimiserAlgorithm::kMmaFiniteDifference;
  const bool constrained =
      c.algorithm == OptimiserAlgorithm::kMma || c.algorithm == OptimiserAlgorithm::kMmaFiniteDifference;
  cache_valid_ = false;
  // Constrained form: each aggregated term (a sum of squared hinges of the
  // tightened constraints) at most (buffer / 2)^2, so that every single
  // constraint holds with half its buffer to spare.
  for (int j = 0; j < 3; ++j) problem.constraints[j].problem = &problem;
  problem.constraints[0].weights = TermWeights{0.0, 1.0, 0.0, 0.0};
  problem.constraints[0].bound = 0.25 * c.clearance_buffer_m * c.clearance_buffer_m;
  problem.constraints[1].weights = TermWeights{0.0, 0.0, 1.0, 0.0};
  problem.constraints[1].bound = 0.25 * c.speed_buffer * c.speed_buffer;
  problem.constraints[2].weights = TermWeights{0.0, 0.0, 0.0, 1.0};
  problem.constraints[2].bound = 0.25 * c.terminal_buffer * c.terminal_buffer;
  Eigen::VectorXd x = warm_start(x_ref, x0);
  const Trajectory warm = rollout(x_ref, x0, x);
  result.cost_reference = seed_cost(warm, x_ref);
  {
    Evaluation e;
    evaluate(x_ref, x0, field, inflation_radius_m, x.data(), nullptr, TermWeights{}, e);
    problem.record(static_cast<unsigned>(n), x.data(), e);
  }

  nlopt_algorithm algorithm = NLOPT_LD_LBFGS;
  switch (c.algorithm) {
    case OptimiserAlgorithm::kLbfgs:
    case OptimiserAlgorithm::kLbfgsFiniteDifference: algorithm = NLOPT_LD_LBFGS; break;
    case OptimiserAlgorithm::kMma:
    case OptimiserAlgorithm::kMmaFiniteDifference: algorithm = NLOPT_LD_MMA; break;
    case OptimiserAlgorithm::kSubplex: algorithm = NLOPT_LN_SBPLX; break;
    case OptimiserAlgorithm::kBobyqa: algorithm = NLOPT_LN_BOBYQA; break;
  }
  const std::vector<double> lower(static_cast<std::size_t>(n), model_.min_thrust_n());
  const std::vector<double> upper(static_cast<std::size_t>(n), model_.max_thrust_n());

  nlopt_result last = NLOPT_SUCCESS;
  bool converged_feasible = false;
  std::string nlopt_words;
  for (int round = 0; round < c.max_penalty_rounds; ++round) {
    const double remaining = c.max_time_s - seconds_since(t0);
    if (remaining <= 0.0) {
      last = NLOPT_MAXTIME_REACHED;
      break;
    }
    problem.objective_weights = constrained ? TermWeights{} : penalty_weights(std::pow(c.penalty_growth, round));
    nlopt_opt opt = nlopt_create(algorithm, static_cast<unsigned>(n));
    if (opt == nullptr) {
      result.status = OptimiserStatus::kInvalidInput;
      result.reason = "NLopt could not create the solver";
      return result;
    }
    nlopt_set_min_objective(opt, &Problem::objective, &problem);
    if (constrained) {
      for (Problem::Constraint& con : problem.constraints) {
        nlopt_add_inequality_constraint(opt, &Problem::constraint, &con, 0.0);
      }
    }
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_maxtime(opt, remaining);
    nlopt_set_maxeval(opt, c.max_evaluations);
    nlopt_set_ftol_rel(opt, c.relative_tolerance);
    if (algorithm == NLOPT_LD_LBFGS) nlopt_set_vector_storage(opt, static_cast<unsigned>(c.lbfgs_memory));
    std::vector<double> xv(x.data(), x.data() + n);
    double f = 0.0;
    last = nlopt_optimize(opt, xv.data(), &f);
    nlopt_destroy(opt);
    ++result.penalty_rounds;
    if (last < 0 && last != NLOPT_ROUNDOFF_LIMITED) break;  // failure: keep what was recorded
    x = Eigen::Map<Eigen::VectorXd>(xv.data(), n);
    Evaluation e;
    evaluate(x_ref, x0, field, inflation_radius_m, x.data(), nullptr, TermWeights{}, e);
    problem.record(static_cast<unsigned>(n), x.data(), e);
    if (last == NLOPT_MAXTIME_REACHED || last == NLOPT_MAXEVAL_REACHED) break;
    if (e.feasible) {
      converged_feasible = true;
      break;
    }
  }
  std::ostringstream words;
  words << "nlopt " << to_string(c.algorithm) << " returned " << nlopt_result_to_string(last) << " after "
        << result.penalty_rounds << " penalty round(s), " << problem.evaluations << " evaluations";
  result.iterations = problem.evaluations;

  const bool have_feasible = std::isfinite(problem.best_feasible_cost);
  const Eigen::VectorXd& chosen = have_feasible ? problem.best_feasible : problem.least_violation;
  result.trajectory = rollout(x_ref, x0, chosen);
  result.cost_optimised = seed_cost(result.trajectory, x_ref);
  result.feasibility = check(result.trajectory, x_ref, x0, field, inflation_radius_m);
  result.solve_time_s = seconds_since(t0);
  if (!result.feasibility.feasible) {
    result.status = OptimiserStatus::kInfeasible;
    words << "; no feasible trajectory found (min clearance " << result.feasibility.min_clearance_m
          << " m, terminal error " << result.feasibility.terminal_position_error_m << " m, speed violation "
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
