// The simulated Otter: the shared hull model integrated with RK4 at a fine
// internal step, behind the propellers' own dynamics and limits, under the
// environment's disturbances, with a command watchdog and an energy meter.
//
// Each internal step h:
//  1. the commanded (tau_u, tau_r) is allocated to port / starboard thrust,
//     each clamped to the propeller's limits, and turned into the propeller
//     speed n_cmd that would give it (T = k n|n|);
//  2. each propeller speed follows its command to first order,
//     n += (n_cmd - n) (1 - exp(-h / T_n)), T_n = 0.1 s;
//  3. the thrusts at the actual speeds give the applied tau, and the hull
//     takes one RK4 step with the current and the wind / wave force;
//  4. the energy meter adds h * P, with P the electrical power of both
//     propellers (see propulsion_power_w).
#pragma once

#include <cstdint>

#include "shared/core/otter_model.hpp"
#include "sim/disturbances.hpp"

namespace tandem::sim {

struct PropulsionConfig {
  // Energy model: ideal actuator-disk (momentum theory) power of a propeller
  // producing thrust T at advance speed V through the water,
  //   P_ideal = |T| (V + sqrt(V^2 + 2 |T| / (rho A))) / 2,
  // divided by the overall efficiency from battery to water beyond the ideal.
  double propeller_diameter_m = 0.2;  // assumed (the Otter's propeller size is not public)
  double water_density_kgpm3 = 1025.0;
  double drive_efficiency = 0.5;  // propeller figure of merit x motor x electronics
};

struct HullPlantConfig {
  double internal_step_s = 0.01;  // RK4 step; smaller than any control period
  core::HullState initial_state = core::HullState::Zero();
  PropulsionConfig propulsion;
};

// Electrical power (W) drawn by one propeller giving `thrust_n` while the hull
// moves at surge speed `u_through_water_mps` relative to the water.
double propulsion_power_w(const PropulsionConfig& config, double thrust_n, double u_through_water_mps);

class HullPlant {
 public:
  HullPlant(const core::OtterModel& model, const HullPlantConfig& config,
            const DisturbanceConfig& disturbances = DisturbanceConfig{}, std::uint64_t seed = 1);

  // A new command, valid until `valid_until_s` (simulation time); after that
  // the propellers are commanded to zero, as the real vessel's watchdog does.
  void command(const core::HullControl& tau, double valid_until_s);

  // Advances the simulation by `duration_s` (whole internal steps; the
  // remainder is carried to the next call).
  void advance(double duration_s);

  // Puts the vessel at `state` (e.g. a scenario's start), propellers stopped.
  void reset(const core::HullState& state);

  const core::HullState& state() const { return state_; }
  double time_s() const { return time_s_; }
  // The generalised force the propellers actually give now.
  const core::HullControl& applied() const { return applied_; }
  const core::PropellerThrusts& thrusts() const { return thrusts_; }
  double n_port_radps() const { return n_port_radps_; }
  double n_starboard_radps() const { return n_starboard_radps_; }
  double energy_j() const { return energy_j_; }
  std::uint64_t watchdog_trips() const { return watchdog_trips_; }

 private:
  const core::OtterModel& model_;
  HullPlantConfig config_;
  Disturbances disturbances_;
  core::HullState state_;
  core::HullControl commanded_ = core::HullControl::Zero();
  core::HullControl applied_ = core::HullControl::Zero();
  core::PropellerThrusts thrusts_{0.0, 0.0};
  double n_port_radps_ = 0.0;
  double n_starboard_radps_ = 0.0;
  double energy_j_ = 0.0;
  double valid_until_s_ = 0.0;
  double time_s_ = 0.0;
  double carry_s_ = 0.0;
  bool was_valid_ = false;
  std::uint64_t watchdog_trips_ = 0;
};

}  // namespace tandem::sim
