// PID baseline tracker: the paper's "GOP+LP" (plain PID tracking of the
// optimised trajectory), with line-of-sight guidance so that it follows the
// same time-parameterised reference as the NMPC.
//
// Every control period, from the reference point at the current time
// (sample_trajectory, last point held):
//  - path frame at that point: course chi_ref = psi_ref + atan2(v_ref, u_ref);
//    along-track error e_s and cross-track error e_y (> 0 to starboard) of
//    the vessel's position;
//  - line of sight: desired heading psi_d = psi_ref - atan(e_y / lookahead)
//    (psi_ref already carries the reference's sideslip);
//  - surge-speed PID: u_d = u_ref - along_track_gain * e_s (clamped to
//    +- max_speed_correction_mps), tau_u = tau_u_ref + kp (u_d - u)
//    + ki int(u_d - u) + kd d/dt(u_d - u);
//  - heading PID: tau_r = tau_r_ref + kp e_psi + ki int(e_psi) + kd (r_ref - r),
//    e_psi = wrap(psi_d - psi);
//  - saturation to the propellers (OtterModel::saturate) with conditional
//    integration (an integrator does not grow while its output saturates).
// The feed-forward (tau_ref) is the same one NMPC gets, so the comparison is
// between the feedback laws. Gains and how they were tuned: PidConfig.
#pragma once

#include <cstddef>

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::core {
class ConfigReader;
}

namespace tandem::usv {

// Tuning (the defaults), reproduced by build/bench/control/pid_tuning: a
// grid search (560 gain sets) in closed loop with the simulator's plant and
// its navigation noise (RTK-grade), on a tuning set of the 10 m circle, the
// figure eight and the paper scenario's optimised trajectory (the other
// scenarios are the test set). The heading loop is parameterised by pole
// placement on the linearised yaw dynamics M33 r' + d_r r = tau_r (M33 =
// 42.65 kg m^2, d_r = 42.65 N m s) with zeta = 1: kp = M33 wn^2, kd = 2 wn M33
// - d_r; searched: wn, the surge kp, the look-ahead distance and the
// along-track gain. Chosen: the lowest mean tracking RMSE among the gain
// sets whose actuator activity (integrated squared thrust rate) is at most
// twice the NMPC's on the same runs; without such a cap the search runs to
// ever higher gains, which a noiseless, lag-free simulation rewards and a
// real hull does not. Result: wn = 2 rad/s (kp 170.6 N m/rad, kd 128 N m
// s/rad), surge kp 150 N s/m, look-ahead 5 m, along-track gain 0.5 1/s. The
// integral gains were set by hand and not searched.
struct PidConfig {
  double control_period_s = 0.1;  // the integrators' dt; usv_node sets it to its control.period_s
  double surge_kp_n_per_mps = 150.0;
  double surge_ki_n_per_m = 60.0;
  double surge_kd_ns2_per_m = 0.0;
  double heading_kp_nm_per_rad = 170.6;
  double heading_ki_nm_per_rads = 10.0;
  double heading_kd_nms_per_rad = 128.0;
  double lookahead_m = 5.0;
  double along_track_gain_1ps = 0.5;
  double max_speed_correction_mps = 0.5;

  void validate() const;  // std::invalid_argument naming the field
};

// Reads the keys of section "pid" (the field names above); ConfigError on bad values.
void read_pid_config(core::ConfigReader& section, PidConfig& config);

struct PidOutput {
  core::HullControl tau = core::HullControl::Zero();  // saturated
  double cross_track_error_m = 0.0;
  double along_track_error_m = 0.0;
  double heading_error_rad = 0.0;
};

class PidLosTracker {
 public:
  PidLosTracker(const core::OtterModel& model, const PidConfig& config);

  // One control period (see the file comment). Throws std::invalid_argument
  // on an empty reference. A non-finite state gives tau = 0.
  PidOutput step(const core::HullState& x, double t_s, const Trajectory& ref);
  void reset();

 private:
  const core::OtterModel& model_;
  PidConfig config_;
  double surge_integral_ = 0.0;
  double heading_integral_ = 0.0;
  double prev_surge_error_ = 0.0;
  bool have_prev_ = false;
  std::size_t hint_ = 0;
};

}  // namespace tandem::usv
