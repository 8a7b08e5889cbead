#include "usv_node/control/pid_los_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shared/core/config_reader.hpp"
#include "usv_node/control/reference_sampler.hpp"

namespace tandem::usv {

void PidConfig::validate() const {
  auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("PidConfig.") + field + ": expected " + what);
  };
  need(control_period_s > 0.0, "control_period_s", "a positive number");
  need(surge_kp_n_per_mps >= 0.0, "surge_kp_n_per_mps", "a number >= 0");
  need(surge_ki_n_per_m >= 0.0, "surge_ki_n_per_m", "a number >= 0");
  need(surge_kd_ns2_per_m >= 0.0, "surge_kd_ns2_per_m", "a number >= 0");
  need(heading_kp_nm_per_rad >= 0.0, "heading_kp_nm_per_rad", "a number >= 0");
  need(heading_ki_nm_per_rads >= 0.0, "heading_ki_nm_per_rads", "a number >= 0");
  need(heading_kd_nms_per_rad >= 0.0, "heading_kd_nms_per_rad", "a number >= 0");
  need(lookahead_m > 0.0, "lookahead_m", "a positive number");
  need(along_track_gain_1ps >= 0.0, "along_track_gain_1ps", "a number >= 0");
  need(max_speed_correction_mps >= 0.0, "max_speed_correction_mps", "a number >= 0");
}

void read_pid_config(core::ConfigReader& r, PidConfig& c) {
  const auto nn = core::non_negative<double>();
  r.read("surge_kp_n_per_mps", c.surge_kp_n_per_mps, nn);
  r.read("surge_ki_n_per_m", c.surge_ki_n_per_m, nn);
  r.read("surge_kd_ns2_per_m", c.surge_kd_ns2_per_m, nn);
  r.read("heading_kp_nm_per_rad", c.heading_kp_nm_per_rad, nn);
  r.read("heading_ki_nm_per_rads", c.heading_ki_nm_per_rads, nn);
  r.read("heading_kd_nms_per_rad", c.heading_kd_nms_per_rad, nn);
  r.read("lookahead_m", c.lookahead_m, core::positive<double>());
  r.read("along_track_gain_1ps", c.along_track_gain_1ps, nn);
  r.read("max_speed_correction_mps", c.max_speed_correction_mps, nn);
  c.validate();
}

PidLosTracker::PidLosTracker(const core::OtterModel& model, const PidConfig& config) : model_(model), config_(config) {
  config_.validate();
}

void PidLosTracker::reset() {
  surge_integral_ = heading_integral_ = prev_surge_error_ = 0.0;
  have_prev_ = false;
  hint_ = 0;
}

PidOutput PidLosTracker::step(const core::HullState& x, double t_s, const Trajectory& ref) {
  if (ref.empty()) throw std::invalid_argument("PidLosTracker: empty reference trajectory");
  PidOutput out;
  if (!x.allFinite() || !std::isfinite(t_s)) return out;
  if (hint_ >= ref.size()) hint_ = 0;
  const TrajectoryPoint p = sample_trajectory(ref, t_s, &hint_);
  const double dt = config_.control_period_s;
  const double course = p.psi_rad + std::atan2(p.v_mps, p.u_mps);
  const double dx = x(0) - p.x_m, dy = x(1) - p.y_m;
  out.along_track_error_m = std::cos(course) * dx + std::sin(course) * dy;
  out.cross_track_error_m = -std::sin(course) * dx + std::cos(course) * dy;
  const double psi_d = p.psi_rad - std::atan(out.cross_track_error_m / config_.lookahead_m);
  out.heading_error_rad = wrap_angle(psi_d - x(2));

  const double corr = std::clamp(-config_.along_track_gain_1ps * out.along_track_error_m,
                                 -config_.max_speed_correction_mps, config_.max_speed_correction_mps);
  const double eu = p.u_mps + corr - x(3);
  const double deu = have_prev_ ? (eu - prev_surge_error_) / dt : 0.0;
  prev_surge_error_ = eu;
  have_prev_ = true;

  auto law = [&](double su, double sr) {
    return core::HullControl(
        p.tau_u_n + config_.surge_kp_n_per_mps * eu + config_.surge_ki_n_per_m * su + config_.surge_kd_ns2_per_m * deu,
        p.tau_r_nm + config_.heading_kp_nm_per_rad * out.heading_error_rad + config_.heading_ki_nm_per_rads * sr +
            config_.heading_kd_nms_per_rad * (p.r_radps - x(5)));
  };
  // Conditional integration: keep an integrator's step only if it does not
  // push a saturated output further into saturation.
  const double su = surge_integral_ + eu * dt, sr = heading_integral_ + out.heading_error_rad * dt;
  const core::HullControl raw = law(su, sr);
  const core::HullControl sat = model_.saturate(raw);
  const bool u_sat = std::abs(sat(0) - raw(0)) > 1e-9, r_sat = std::abs(sat(1) - raw(1)) > 1e-9;
  if (!(u_sat && (raw(0) - sat(0)) * eu > 0.0)) surge_integral_ = su;
  if (!(r_sat && (raw(1) - sat(1)) * out.heading_error_rad > 0.0)) heading_integral_ = sr;
  out.tau = model_.saturate(law(surge_integral_, heading_integral_));
  return out;
}

}  // namespace tandem::usv
