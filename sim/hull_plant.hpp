// The simulated Otter: the shared hull model integrated at a fine internal
// step, driven by the latest thruster command, with a command watchdog.
#pragma once

#include <cstdint>

#include "shared/core/otter_model.hpp"

namespace tandem::sim {

struct HullPlantConfig {
  double internal_step_s = 0.01;  // RK4 step; smaller than any control period
  core::HullState initial_state = core::HullState::Zero();
};

class HullPlant {
 public:
  HullPlant(const core::OtterModel& model, const HullPlantConfig& config);

  // A new command, valid until `valid_until_s` (simulation time); after that
  // the plant coasts with zero thrust, as the real vessel's watchdog does.
  void command(const core::HullControl& tau, double valid_until_s);

  // Advances the simulation by `duration_s` (a whole number of internal steps,
  // the remainder carried to the next call).
  void advance(double duration_s);

  const core::HullState& state() const { return state_; }
  double time_s() const { return time_s_; }
  // The thrust actually applied in the last step, after saturation and watchdog.
  const core::HullControl& applied() const { return applied_; }
  std::uint64_t watchdog_trips() const { return watchdog_trips_; }

 private:
  const core::OtterModel& model_;
  HullPlantConfig config_;
  core::HullState state_;
  core::HullControl commanded_ = core::HullControl::Zero();
  core::HullControl applied_ = core::HullControl::Zero();
  double valid_until_s_ = 0.0;
  double time_s_ = 0.0;
  double carry_s_ = 0.0;
  bool was_valid_ = false;
  std::uint64_t watchdog_trips_ = 0;
};

}  // namespace tandem::sim
