// Estimates the ocean current from how the hull drifts from what the model
// predicts (offset-free tracking: the NMPC predicts with the estimate and
// adapts its reference to it).
//
// Every control period, from the state measured about `window_s` ago, the
// hull model is rolled forward with the commands applied since, once with
// the estimate c and once with each of c + (delta, 0), c + (0, delta); the
// gap between the measured and the predicted position, mapped through that
// 2 x 2 sensitivity (Gauss-Newton), moves the estimate by `gain` of the
// correction, its magnitude capped. The first updates after a reset take a
// larger share, 1 / (n + 1) for the n-th (the mean of what has been seen),
// until that falls to `gain`: a hull that starts in a current has an
// estimate within a few seconds. The model's own position rate is the
// measured ground velocity, so the current shows in the position only
// through the damping's response to it: over one 0.1 s period that is a few
// millimetres per 0.1 m/s, lost in the navigation noise; over a second it
// is a few centimetres, well above it.
//
// Time is the caller's mission clock; a gap (no call for more than
// max_gap_s, or time going back) forgets the history, not the estimate.
#pragma once

#include <Eigen/Core>
#include <deque>

#include "shared/core/otter_model.hpp"

namespace tandem::core {
class ConfigReader;
}

namespace tandem::usv {

struct CurrentEstimatorConfig {
  bool enabled = true;
  double window_s = 2.0;         // prediction window
  double gain = 0.05;            // fraction of the window's correction applied per update
  double max_current_mps = 1.0;  // cap on the estimate's magnitude
  double step_s = 0.05;          // integration step of the rollouts
  double max_gap_s = 0.5;        // longer without an update: the history is dropped
  void validate() const;         // throws std::invalid_argument naming the field
};
// Reads the keys above from a section; absent keys keep their value.
void read_current_estimator_config(core::ConfigReader& section, CurrentEstimatorConfig& config);

class CurrentEstimator {
 public:
  // Keeps a reference to `model`, which must outlive the estimator.
  CurrentEstimator(const core::OtterModel& model, const CurrentEstimatorConfig& config);

  // The state measured (or predicted) for time t_s; updates the estimate
  // from the history. Call apply() with the command chosen for it.
  void observe(const core::HullState& x, double t_s);
  // The command applied from the last observed time on.
  void apply(const core::HullControl& tau);

  // World frame (north, east), m/s.
  const Eigen::Vector2d& estimate() const { return current_; }
  // Forgets the history and the estimate.
  void reset();

 private:
  struct Entry {
    core::HullState x;
    core::HullControl tau = core::HullControl::Zero();         // applied from t_s on
    core::HullControl tau_before = core::HullControl::Zero();  // applied before t_s
    double t_s = 0.0;
  };
  // The position at t_s rolled out from the window's oldest state.
  Eigen::Vector2d predict(double t_s, const Eigen::Vector2d& current) const;

  const core::OtterModel& model_;
  CurrentEstimatorConfig config_;
  std::deque<Entry> history_;
  Eigen::Vector2d current_ = Eigen::Vector2d::Zero();
  int updates_ = 0;  // since the last reset
};

}  // namespace tandem::usv
