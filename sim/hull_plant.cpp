#include "sim/hull_plant.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::sim {

double propulsion_power_w(const PropulsionConfig& config, double thrust_n, double u_through_water_mps) {
  const double t = std::abs(thrust_n);
  if (t == 0.0) return 0.0;
  const double disc_area_m2 = M_PI * 0.25 * config.propeller_diameter_m * config.propeller_diameter_m;
  // Advance speed along the thrust: a propeller pushing against the motion
  // gets no help from the inflow.
  const double v = std::max(0.0, thrust_n > 0.0 ? u_through_water_mps : -u_through_water_mps);
  const double ideal = 0.5 * t * (v + std::sqrt(v * v + 2.0 * t / (config.water_density_kgpm3 * disc_area_m2)));
  return ideal / config.drive_efficiency;
}

HullPlant::HullPlant(const core::OtterModel& model, const HullPlantConfig& config,
                     const DisturbanceConfig& disturbances, std::uint64_t seed)
    : model_(model), config_(config), disturbances_(disturbances, seed), state_(config.initial_state) {}

void HullPlant::command(const core::HullControl& tau, double valid_until_s) {
  commanded_ = tau;
  valid_until_s_ = valid_until_s;
}

void HullPlant::reset(const core::HullState& state) {
  state_ = state;
  n_port_radps_ = n_starboard_radps_ = 0.0;
  thrusts_ = {0.0, 0.0};
  applied_.setZero();
}

void HullPlant::advance(double duration_s) {
  carry_s_ += duration_s;
  const double h = config_.internal_step_s;
  const core::OtterParams& p = model_.params();
  const double lag = 1.0 - std::exp(-h / p.propeller_time_constant_s);
  // A tolerance of a millionth of a step so float round-off never drops one.
  while (carry_s_ >= h * (1.0 - 1e-6)) {
    const bool valid = time_s_ < valid_until_s_;
    if (was_valid_ && !valid) ++watchdog_trips_;
    was_valid_ = valid;

    // 1-2: propeller speed commands, limits, first-order response.
    const core::PropellerThrusts wanted = model_.thrusts_from_tau(valid ? commanded_ : core::HullControl::Zero());
    const auto n_command = [&](double thrust) {
      const double clamped = std::clamp(thrust, model_.min_thrust_n(), model_.max_thrust_n());
      return std::clamp(model_.propeller_speed_from_thrust(clamped), p.n_min_radps, p.n_max_radps);
    };
    n_port_radps_ += (n_command(wanted.port_n) - n_port_radps_) * lag;
    n_starboard_radps_ += (n_command(wanted.starboard_n) - n_starboard_radps_) * lag;

    // 3: applied force and one hull step under the disturbances.
    thrusts_ = {model_.thrust_from_propeller_speed(n_port_radps_),
                model_.thrust_from_propeller_speed(n_starboard_radps_)};
    applied_ = model_.tau_from_thrusts(thrusts_);
    const Eigen::Vector2d current = disturbances_.current_world_mps(time_s_);
    const Eigen::Vector3d external = disturbances_.force_body(time_s_, state_);

    // 4: energy at the speed through the water at the start of the step.
    const double c = std::cos(state_(2)), s = std::sin(state_(2));
    const double u_r = state_(3) - (c * current.x() + s * current.y());
    const double power_w = propulsion_power_w(config_.propulsion, thrusts_.port_n, u_r) +
                           propulsion_power_w(config_.propulsion, thrusts_.starboard_n, u_r);
    energy_j_ += power_w * h;

    state_ = model_.step(state_, applied_, h, current, external);
    disturbances_.advance(h);
    time_s_ += h;
    carry_s_ -= h;
  }
}

}  // namespace tandem::sim
