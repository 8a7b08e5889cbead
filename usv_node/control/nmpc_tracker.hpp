// NMPC trajectory tracker: the paper's local controller (Sec. "Tracking
// control with NMPC").
//
// Every control period (0.1 s) it solves, from the measured state X_0,
//   min  1/2 sum_{i=1..N} e_i^T W_x e_i
//      + 1/2 sum_{i=0..N-1} (t_i - t_i^ref)^T W_tau (t_i - t_i^ref)
//                         + (t_i - t_{i-1})^T W_u  (t_i - t_{i-1})
//   X_{i+1} = OtterModel::step(X_i, tau_i, dt),  N = 30, dt = 0.05 s,
//   each propeller thrust within [min_thrust_n, max_thrust_n],
// e_i = X_i - X^ref(t + i dt) with the heading error wrapped into (-pi, pi],
// t_{-1} the command applied in the previous period. The paper's weights are
// 3x3 over (surge, sway, yaw) forces; the sway entry is 0 and the Otter has no
// sway actuator, so the 2-vector (tau_u, tau_r) gets diag(2, 2) and diag(4, 4).
//
// Units (the paper does not state them): the state error is in SI (m, rad,
// m/s, rad/s); the controls in the cost are normalised by the hull's control
// range (tau_u / tau_u_scale, tau_r / tau_r_scale, by default the largest
// forward surge force and the largest yaw moment of the two propellers), so
// that a weight of 2 on a force does not drown the 10 on a metre of
// position error. Without this scaling the paper's weights in newtons track
// to decimetres only.
//
// Decision variables: the port and starboard thrusts of each control block,
// so the thrust limits are plain box bounds. The command is held for the
// whole control period, so the first hold = control_period / dt steps share
// one block (move blocking), the remaining steps have one block each:
// 2 * (N - hold + 1) = 58 variables by default.
//
// Other vessels (set_traffic: the ones the plan was made against, predicted
// on): a soft constraint adds, per step, 1/2 traffic_weight * max(0,
// traffic_buffer_m - margin)^2, the margin being Traffic::margin_m at the
// step's time (a start already inside a keep-out: measured from the margin
// it starts with), so a plan made before a vessel turned is not sailed into
// it while the next plan is made.
//
// Solver: NLopt (default LD_LBFGS, bound-constrained; LD_SLSQP tracks the
// same but costs ~3x the time, see bench/control) with the exact gradient: a forward rollout
// with OtterModel::step_with_jacobians and a reverse (adjoint) pass.
// Warm start: the previous solution shifted by the time elapsed since it.
// Time guard: nlopt_set_maxtime plus a check inside every cost evaluation
// (nlopt_force_stop); the best point seen so far is used.
//
// Failures (a solver error, a non-finite cost, a non-finite state or
// reference) use the shifted previous plan; after max_consecutive_failures in
// a row the tracker enters its fallback and stays there until reset(): hold
// the heading of the moment of entry, brake the surge speed, then stop
// (tau = 0) once |u| is below fallback_stop_speed_mps.
//
// Memory: every buffer of this class is sized in the constructor; step()
// allocates nothing itself (NLopt's SLSQP allocates its own work arrays
// inside nlopt_optimize; that is outside this class's control).
#pragma once

#include <nlopt.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/traffic.hpp"
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::core {
class ConfigReader;
}

namespace tandem::usv {

struct NmpcConfig {
  int horizon_steps = 30;  // N (the paper's W_n)
  double step_s = 0.05;    // dt of the prediction (the paper's)
  // How often step() is called (the paper's 0.1 s); usv_node sets it to its
  // control.period_s, it is no key of its own.
  double control_period_s = 0.1;
  // The paper's weights. State (x, y, psi, u, v, r); controls (tau_u, tau_r).
  std::vector<double> state_weights = {10.0, 10.0, 4.0, 2.0, 2.0, 2.0};
  std::vector<double> control_weights = {2.0, 2.0};       // W_mpctau diag(2,0,2)
  std::vector<double> control_rate_weights = {4.0, 4.0};  // W_mpcu diag(4,0,4)
  // Normalisation of the controls in the cost; <= 0: from the hull model
  // (2 max_thrust_n, (max_thrust_n - min_thrust_n) * lever_arm).
  double tau_u_scale_n = 0.0;
  double tau_r_scale_nm = 0.0;
  // Solver: one of slsqp, lbfgs, mma, ccsaq.
  std::string algorithm = "lbfgs";
  int max_evaluations = 60;          // cost+gradient evaluations per call
  double max_solve_time_s = 0.004;   // time guard per call (4 % of the period)
  double relative_tolerance = 1e-4;  // ftol_rel
  // The reference adapted to the estimated current: the trajectory was made
  // for calm water, and in a current the hull must crab to sail the same
  // ground track. Each reference point keeps its position, yaw rate and
  // sideslip through the water, and gets the heading and body velocities
  // whose velocity through the water plus the current is the reference's
  // ground velocity. Without it the cost's heading and sway terms hold the
  // hull off its crab angle and it sails beside the track (on a circle in
  // a 0.3 m/s current, nmpc_tracker_test: about twice the RMSE). Points
  // slower than current_adaptation_min_speed_mps (through the water) keep
  // their heading.
  bool adapt_reference_to_current = true;
  // The soft constraint on other vessels (above).
  double traffic_weight = 1000.0;  // per m^2
  double traffic_buffer_m = 0.5;
  double current_adaptation_min_speed_mps = 0.3;
  // Fallback.
  int max_consecutive_failures = 3;
  double fallback_heading_kp_nm_per_rad = 60.0;
  double fallback_heading_kd_nms_per_rad = 40.0;
  double fallback_brake_n_per_mps = 80.0;
  double fallback_stop_speed_mps = 0.05;

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// Reads the keys of section "nmpc" (the field names above) into `config`;
// absent keys keep their defaults; validates (ConfigError naming the key).
void read_nmpc_config(core::ConfigReader& section, NmpcConfig& config);

enum class NmpcStatus {
  kConverged,       // tolerance reached
  kIterationLimit,  // max_evaluations reached; best point used
  kTimeLimit,       // time guard stopped it; best point used
  kSolverFailure,   // this call failed; the shifted previous plan is used
  kFallback,        // fallback: holding heading and braking
  kStopped,         // fallback: slowed below the stop speed, tau = 0
};
const char* to_string(NmpcStatus status);

struct NmpcOutput {
  core::HullControl tau = core::HullControl::Zero();  // saturated to the propellers
  NmpcStatus status = NmpcStatus::kConverged;
  double solve_time_s = 0.0;
  double predicted_cost = 0.0;  // cost of the plan used (NaN in the fallback)
  int evaluations = 0;
};

class NmpcTracker {
 public:
  // Keeps a reference to `model`, which must outlive the tracker. Throws
  // std::invalid_argument on an invalid config or unknown algorithm.
  NmpcTracker(const core::OtterModel& model, const NmpcConfig& config);
  ~NmpcTracker();
  NmpcTracker(const NmpcTracker&) = delete;
  NmpcTracker& operator=(const NmpcTracker&) = delete;

  // One control period: the command for the state x measured at time t_s to
  // track `ref` (sampled by time, last point held). Throws
  // std::invalid_argument on an empty reference.
  NmpcOutput step(const core::HullState& x, double t_s, const Trajectory& ref);

  // Forgets the warm start and leaves the fallback.
  void reset();

  // The other vessels for the next step() calls (null: none; not owned, it
  // must outlive them) and the time of their prediction at the state the
  // next step() is given.
  void set_traffic(const Traffic* traffic, double prediction_t_s) {
    traffic_ = traffic;
    traffic_t_s_ = prediction_t_s;
  }

  // The ocean current assumed by the prediction and the reference's
  // adaptation (world frame; CurrentEstimator's); default zero.
  void set_current_estimate(const Eigen::Vector2d& current_world_mps) { current_ = current_world_mps; }

  // --- for tests and benchmarks -------------------------------------------
  int num_variables() const { return num_vars_; }
  // Prepares the problem (reference, initial state, previous command) as
  // step() does, without solving.
  void prepare(const core::HullState& x, double t_s, const Trajectory& ref, const core::HullControl& previous_tau);
  // The cost and (if grad != nullptr) its exact gradient at `vars`
  // (port, starboard thrust per block), for the prepared problem.
  double cost(const double* vars, double* grad);
  // The predicted states X_0..X_N of the last cost() evaluation.
  // Overrides the per-call limits (e.g. to run to convergence).
  void set_limits(int max_evaluations, double max_solve_time_s, double relative_tolerance);

 private:
  static double nlopt_objective(unsigned n, const double* x, double* grad, void* data);
  int block_of_step(int i) const;
  int first_step_of_block(int b) const;
  void warm_start(double t_s);
  core::HullControl fallback(const core::HullState& x, NmpcStatus& status);

  const core::OtterModel& model_;
  NmpcConfig config_;
  int n_;     // horizon steps
  int hold_;  // steps in the first block
  int blocks_;
  int num_vars_;
  double lever_;
  Eigen::Matrix<double, 6, 1> wx_;
  Eigen::Vector2d wtau_, wu_, scale_inv_;
  Eigen::Vector2d current_ = Eigen::Vector2d::Zero();
  const Traffic* traffic_ = nullptr;
  double traffic_t_s_ = 0.0;
  double traffic_floor_m_ = 0.0;  // the margin the prepared problem may not go below (plus the buffer)
  nlopt_opt opt_ = nullptr;

  // Problem data (sized at construction).
  core::HullState x0_;
  core::HullControl prev_tau_ = core::HullControl::Zero();
  std::vector<core::HullState> xref_;         // N+1, index 1..N used
  std::vector<core::HullControl> tauref_;     // N
  std::vector<core::HullState> xs_;           // N+1
  std::vector<core::HullStateJacobian> a_;    // N
  std::vector<core::HullControlJacobian> b_;  // N
  std::vector<core::HullControl> tau_;        // N
  std::vector<core::HullControl> gtau_;       // N, dJ/dtau_i
  std::vector<double> vars_, prev_vars_, best_vars_, lower_, upper_;
  double best_cost_ = 0.0;
  double prev_t_s_ = 0.0;
  bool have_prev_ = false;
  int failures_ = 0;
  bool in_fallback_ = false;
  double fallback_heading_ = 0.0;
  // Time guard.
  double solve_start_s_ = 0.0;
  bool guard_tripped_ = false;
  int evaluations_ = 0;
  std::size_t ref_hint_ = 0;
  void adapt_to_current(core::HullState& xref) const;
};

}  // namespace tandem::usv
