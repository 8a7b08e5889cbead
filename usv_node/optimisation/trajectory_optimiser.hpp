// The paper's global trajectory optimisation (GOP, algorithm 2): the
// planner's initial trajectory X_ref refined against the Otter's hull
// dynamics with NLopt.
//
//   min 1/2 { sum_i (X_i - X_i^ref)^T W_x (X_i - X_i^ref) + tau_i^T W_tau tau_i
//             + sum_i (tau_i - tau_{i-1})^T W_u (tau_i - tau_{i-1}) }
//   s.t. X_{i+1} = RK4 step of the Otter model (dt of X_ref, 0.05 s),
//        X_0 = the vessel's state, X_N at the goal (X_ref's last sample),
//        per-propeller thrust bounds, surge speed and yaw rate bounds,
//        distance field >= inflation radius at every sample,
//        and, with other vessels set (set_traffic), the margin to their
//        predicted keep-outs >= 0 at every sample's time (a start already
//        inside a keep-out: never less than where it starts).
//
// Formulation: feedback-stabilised single shooting. The states come from
// rolling OtterModel::step out from X_0, so re-simulating the returned
// controls reproduces the returned states exactly (same arithmetic). The
// control applied at sample i is
//
//   T_i = softclip( T_i^ref + p_b(i) + G_i (X_i^ref - X_i) )
//
// per propeller: X_ref's own thrusts, plus the decision variables p (a
// thrust correction per propeller, held over a block of control_block_steps
// samples), plus a fixed tracking feedback G_i (surge speed and along-track
// position on the surge force, heading, cross-track and yaw rate on the yaw
// moment, in X_ref's frame), clipped smoothly into the propellers' range, so
// the thrust bounds hold by construction and the sway force is zero. The
// feedback makes the rollout follow X_ref, so the sensitivity of late states
// to early controls decays and the problem is well conditioned; p = 0 is the
// warm start (X_ref's controls with the tracking loop closed). The feedback
// is part of the parameterisation only: the result is a plain sequence of
// controls and states.
//
// Cost and exact gradient come from one forward rollout and one reverse
// (adjoint) pass through the RK4 Jacobians (step_with_jacobians) and the
// feedback; no finite differences. The solver minimises the paper's cost
// divided by that of the warm start (the same minimiser, values near 1)
// plus squared-hinge penalties on the clearance, speed and goal constraints
// tightened by a buffer, with continuation (weights x penalty_growth) while
// the result violates the true constraints. Every evaluation is checked
// against the true constraints and the cheapest feasible one is kept, so a
// time-out still returns the best feasible trajectory found. Solver: NLopt
// L-BFGS (NLOPT_LD_LBFGS), whose cost per iteration is linear in the number
// of variables.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "shared/core/distance_field.hpp"
#include "shared/core/otter_model.hpp"
#include "usv_node/planning/traffic.hpp"
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::core {
class ConfigReader;
}

namespace tandem::usv {

// The NLopt algorithm that solves the problem. kLbfgs uses the adjoint
// gradient; the others are the ablation baselines: kLbfgsFiniteDifference
// is the same solver with central finite-difference gradients, kSubplex and
// kBobyqa are derivative-free.
enum class OptimiserAlgorithm { kLbfgs, kLbfgsFiniteDifference, kSubplex, kBobyqa };
const char* to_string(OptimiserAlgorithm algorithm);

struct OptimiserConfig {
  // The paper's weights (diagonals): W_x over [x, y, psi, u, v, r], W_tau and W_u
  // over (tau_u, tau_r) (their sway entries are 0 and the sway force is 0).
  Eigen::Matrix<double, 6, 1> w_state = (Eigen::Matrix<double, 6, 1>() << 50, 50, 20, 15, 15, 15).finished();
  Eigen::Vector2d w_tau = Eigen::Vector2d(5.0, 5.0);
  Eigen::Vector2d w_tau_rate = Eigen::Vector2d(3.0, 3.0);
  // Thrust corrections are held over this many samples (1: one per dt).
  int control_block_steps = 4;

  // The rollout's tracking feedback (see above), in X_ref's frame: surge
  // force M11 * surge_gain * (u_ref - u + along_gain * along-track error);
  // yaw moment M33 * (heading_gain * (psi_ref - psi + cross_gain *
  // cross-track error) + yaw_rate_gain * (r_ref - r)).
  double feedback_along_gain_1ps = 0.5;
  double feedback_surge_gain_1ps = 2.0;
  double feedback_cross_gain_radpm = 0.5;
  double feedback_heading_gain_1ps2 = 4.0;
  double feedback_yaw_rate_gain_1ps = 4.0;
  // Half width of the soft clip's rounded corner at each thrust bound (N).
  double thrust_softening_n = 2.0;
  // Thrust kept back from each propeller's limits (N): the trajectory uses
  // [min_thrust_n + reserve, max_thrust_n - reserve], so that the tracker
  // has thrust left to correct with when the hull is off the reference.
  double thrust_reserve_n = 0.0;

  // Bounds on the states (the thrust bounds are the model's).
  double max_surge_speed_mps = 2.5;
  double min_surge_speed_mps = -0.5;
  double max_yaw_rate_radps = 0.6;
  // Final state at the goal: within this distance of X_ref's last position,
  // and its speeds (u, v) within terminal_speed_tolerance_mps of X_ref's.
  double terminal_position_tolerance_m = 0.25;
  double terminal_speed_tolerance_mps = 0.1;

  // Penalties on the normalised cost: weight * max(0, violation of the
  // constraint tightened by its buffer)^2, weights multiplied by
  // penalty_growth per round while the result violates the true constraints.
  double clearance_penalty_weight = 1e4;  // per m^2
  double clearance_buffer_m = 0.05;
  double terminal_penalty_weight = 1e2;  // per (error / tolerance)^2
  double terminal_buffer = 0.5;          // fraction of the tolerances kept as buffer
  double speed_penalty_weight = 1e4;     // per (m/s)^2 and (rad/s)^2
  double speed_buffer = 0.02;            // m/s and rad/s
  double penalty_growth = 10.0;
  int max_penalty_rounds = 3;

  // Solver.
  OptimiserAlgorithm algorithm = OptimiserAlgorithm::kLbfgs;
  double max_time_s = 0.2;           // all rounds together
  int max_evaluations = 400;         // per round
  double relative_tolerance = 1e-5;  // on the cost (ftol_rel)
  int lbfgs_memory = 10;
  double finite_difference_step_n = 1e-3;  // kLbfgsFiniteDifference only
  // Maximal re-simulation error accepted by the feasibility check.
  double max_resimulation_error_m = 0.01;
};

// Throws std::invalid_argument naming the first setting out of range.
void validate(const OptimiserConfig& config);
// Reads the keys of the "optimisation" section into `config` (absent keys
// keep their value); throws core::ConfigError for a bad value. The caller
// calls finish() on the top reader.
void read_optimiser_config(core::ConfigReader& reader, OptimiserConfig& config);

enum class OptimiserStatus {
  kSuccess,       // converged; feasible
  kStoppedEarly,  // time or evaluation limit: the best feasible trajectory found
  kInfeasible,    // no feasible trajectory found: `trajectory` is the least
                  // infeasible one and must not be used as a plan
  kInvalidInput,  // empty X_ref, mismatched dt, non-finite numbers
};
const char* to_string(OptimiserStatus status);

struct FeasibilityReport {
  double max_resimulation_error_m = 0.0;  // over all samples
  double min_clearance_m = 0.0;           // distance field at the samples (inf without a field)
  double min_traffic_margin_m = 0.0;      // Traffic::margin_m at the samples' times (inf without traffic)
  double max_thrust_violation_n = 0.0;    // beyond [min_thrust_n, max_thrust_n] less the reserve
  double max_speed_violation = 0.0;       // m/s or rad/s beyond the speed bounds
  double terminal_position_error_m = 0.0;
  double terminal_speed_error_mps = 0.0;
  bool feasible = false;
};

struct OptimiserResult {
  OptimiserStatus status = OptimiserStatus::kInvalidInput;
  std::string reason;           // always set
  Trajectory trajectory;        // states and reference controls, every dt
  double cost_reference = 0.0;  // the paper's cost of the warm start (X_ref's controls, tracking loop closed)
  double cost_optimised = 0.0;  // the paper's cost of `trajectory`
  FeasibilityReport feasibility;
  double solve_time_s = 0.0;
  int iterations = 0;  // objective evaluations, all rounds
  int penalty_rounds = 0;
  bool ok() const { return status == OptimiserStatus::kSuccess || status == OptimiserStatus::kStoppedEarly; }
};

class TrajectoryOptimiser {
 public:
  // Keeps a reference to `model`. Throws std::invalid_argument for a bad config.
  TrajectoryOptimiser(const core::OtterModel& model, const OptimiserConfig& config);

  // The other vessels, predicted from x_ref's first sample (t = 0 there), for
  // the next optimise() calls; null (the default): none. Not owned: it must
  // outlive those calls.
  void set_traffic(const Traffic* traffic) { traffic_ = traffic; }

  // x_ref: the planner's trajectory (uniform dt, at least 2 samples); x0 the
  // vessel's state; field may be null (no clearance constraint).
  OptimiserResult optimise(const Trajectory& x_ref, const core::HullState& x0, const core::DistanceField* field,
                           double inflation_radius_m);

  // --- exposed for tests and benchmarks -----------------------------------
  // The number of decision variables for x_ref (2 per control block).
  int variable_count(const Trajectory& x_ref) const;
  // The penalised, normalised objective at the thrust corrections `p` and
  // (when non-null) its adjoint gradient, with the penalty weights
  // multiplied by `penalty_scale`.
  double objective(const Trajectory& x_ref, const core::HullState& x0, const core::DistanceField* field,
                   double inflation_radius_m, const Eigen::VectorXd& p, Eigen::VectorXd* gradient,
                   double penalty_scale = 1.0);
  // The paper's cost of a trajectory (its states and controls) against x_ref.
  double paper_cost(const Trajectory& trajectory, const Trajectory& x_ref) const;
  // Checks a trajectory: re-simulates its controls from x0, bounds, clearance, goal.
  FeasibilityReport check(const Trajectory& trajectory, const Trajectory& x_ref, const core::HullState& x0,
                          const core::DistanceField* field, double inflation_radius_m) const;

 private:
  struct Evaluation;  // one rollout's cost, constraint terms and feasibility
  struct Problem;     // the context NLopt's callbacks see
  struct TermWeights {
    double paper = 1.0;  // on the paper's cost divided by its warm-start value
    double clearance = 0.0;
    double speed = 0.0;
    double terminal = 0.0;
  };
  using FeedbackGain = Eigen::Matrix<double, 2, 6>;
  using Thrusts = Eigen::Vector2d;  // (port, starboard)

  // Fills the per-problem buffers: X_ref's states with psi unwrapped, its
  // thrusts, the feedback gains, x0 with psi next to X_ref's, and the paper's
  // cost of the warm start (the normaliser).
  void prepare(const Trajectory& x_ref, const core::HullState& x0);
  // Rolls `p` out from the prepared x0 into states_ and taus_ (with the
  // Jacobians when `gradient`) and evaluates the weighted sum of the terms
  // and its adjoint gradient.
  void evaluate(const core::DistanceField* field, double inflation_radius_m, const double* p, double* gradient,
                const TermWeights& weights, Evaluation& out);
  Trajectory trajectory_of_rollout(const Trajectory& x_ref) const;
  TermWeights penalty_weights(double penalty_scale) const;
  double soft_clip(double thrust, double& slope) const;
  double thrust_hi() const { return model_.max_thrust_n() - config_.thrust_reserve_n; }
  double thrust_lo() const { return model_.min_thrust_n() + config_.thrust_reserve_n; }

  // The smallest margin to the traffic a sample may have: 0, or the
  // start's where it starts inside a keep-out.
  double traffic_floor_m(const core::HullState& x0) const;

  const core::OtterModel& model_;
  OptimiserConfig config_;
  const Traffic* traffic_ = nullptr;
  double traffic_floor_m_ = 0.0;  // for the prepared problem
  // Per-problem buffers, grown to the longest X_ref seen and reused.
  std::size_t steps_ = 0;
  double dt_ = 0.0;
  double normaliser_ = 1.0;
  core::HullState x0_ = core::HullState::Zero();
  double psi_shift_ = 0.0;  // x0_'s heading minus the caller's (a multiple of 2 pi)
  std::vector<core::HullState> x_ref_;
  std::vector<Thrusts> thrust_ref_;
  std::vector<FeedbackGain> gain_;
  // Per-evaluation buffers.
  std::vector<core::HullState> states_;
  std::vector<core::HullControl> taus_;
  std::vector<Thrusts> clip_slope_;
  std::vector<core::HullStateJacobian> a_;
  std::vector<core::HullControlJacobian> b_;
};

}  // namespace tandem::usv
