#include "sim/hull_plant.hpp"

#include <cmath>

namespace tandem::sim {

HullPlant::HullPlant(const core::OtterModel& model, const HullPlantConfig& config)
    : model_(model), config_(config), state_(config.initial_state) {}

void HullPlant::command(const core::HullControl& tau, double valid_until_s) {
  commanded_ = model_.saturate(tau);
  valid_until_s_ = valid_until_s;
}

void HullPlant::advance(double duration_s) {
  carry_s_ += duration_s;
  const double h = config_.internal_step_s;
  // Half a microstep of tolerance so float round-off never drops a step.
  while (carry_s_ >= h * (1.0 - 1e-6)) {
    const bool valid = time_s_ < valid_until_s_;
    if (was_valid_ && !valid) ++watchdog_trips_;
    was_valid_ = valid;
    applied_ = valid ? commanded_ : core::HullControl::Zero();
    state_ = model_.step(state_, applied_, h);
    time_s_ += h;
    carry_s_ -= h;
  }
}

}  // namespace tandem::sim
