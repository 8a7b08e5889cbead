#include "usv_node/control/current_estimator.hpp"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

#include "shared/core/config_reader.hpp"

namespace tandem::usv {

void CurrentEstimatorConfig::validate() const {
  const auto fail = [](const char* field, const char* expected) {
    throw std::invalid_argument(std::string("current_estimator.") + field + ": expected " + expected);
  };
  if (!(window_s > 0.0 && window_s <= 10.0)) fail("window_s", "a number in (0, 10]");
  if (!(gain >= 0.0 && gain <= 1.0)) fail("gain", "a number in [0, 1]");
  if (!(max_current_mps >= 0.0)) fail("max_current_mps", "a number >= 0");
  if (!(step_s > 0.0 && step_s <= window_s)) fail("step_s", "a positive number no larger than window_s");
  if (!(max_gap_s > 0.0)) fail("max_gap_s", "a positive number");
}

void read_current_estimator_config(core::ConfigReader& r, CurrentEstimatorConfig& c) {
  r.read("enabled", c.enabled);
  r.read("window_s", c.window_s, core::in_range(1e-3, 10.0));
  r.read("gain", c.gain, core::in_range(0.0, 1.0));
  r.read("max_current_mps", c.max_current_mps, core::non_negative<double>());
  r.read("step_s", c.step_s, core::positive<double>());
  r.read("max_gap_s", c.max_gap_s, core::positive<double>());
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    r.fail("step_s", e.what());
  }
}

CurrentEstimator::CurrentEstimator(const core::OtterModel& model, const CurrentEstimatorConfig& config)
    : model_(model), config_(config) {
  config_.validate();
}

void CurrentEstimator::reset() {
  history_.clear();
  current_.setZero();
  updates_ = 0;
}

Eigen::Vector2d CurrentEstimator::predict(double t_s, const Eigen::Vector2d& current) const {
  core::HullState x = history_.front().x;
  core::HullControl thrust = history_.front().tau_before;  // what the propellers give, behind their lag
  const double lag_s = model_.params().propeller_time_constant_s;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const double until = i + 1 < history_.size() ? history_[i + 1].t_s : t_s;
    const double span = until - history_[i].t_s;
    const int steps = std::max(1, static_cast<int>(std::ceil(span / config_.step_s - 1e-9)));
    const double h = span / steps;
    const double follow = lag_s > 0.0 ? 1.0 - std::exp(-h / lag_s) : 1.0;
    for (int k = 0; k < steps; ++k) {
      const core::HullControl start = thrust;
      thrust += follow * (history_[i].tau - thrust);
      x = model_.step(x, 0.5 * (start + thrust), h, current);
    }
  }
  return {x(0), x(1)};
}

void CurrentEstimator::observe(const core::HullState& x, double t_s) {
  if (!x.allFinite() || !std::isfinite(t_s)) return;
  if (!history_.empty() && !(t_s > history_.back().t_s && t_s - history_.back().t_s <= config_.max_gap_s)) {
    history_.clear();
  }
  // The oldest entry still inside the window.
  while (history_.size() > 1 && t_s - history_[1].t_s >= config_.window_s - 1e-9) history_.pop_front();
  const bool full = !history_.empty() && t_s - history_.front().t_s >= config_.window_s - 1e-9;
  if (config_.enabled && full && config_.gain > 0.0) {
    constexpr double kDelta = 0.05;  // m/s, the sensitivity's finite difference
    const Eigen::Vector2d p = predict(t_s, current_);
    Eigen::Matrix2d j;
    j.col(0) = (predict(t_s, current_ + Eigen::Vector2d(kDelta, 0.0)) - p) / kDelta;
    j.col(1) = (predict(t_s, current_ + Eigen::Vector2d(0.0, kDelta)) - p) / kDelta;
    // Near zero the current is not observable over the window.
    if (std::abs(j.determinant()) > 1e-4) {
      const double share = std::max(config_.gain, 1.0 / (++updates_ + 1.0));
      current_ += share * j.inverse() * (Eigen::Vector2d(x(0), x(1)) - p);
      const double norm = current_.norm();
      if (norm > config_.max_current_mps) current_ *= config_.max_current_mps / norm;
    }
  }
  const core::HullControl before = history_.empty() ? core::HullControl::Zero() : history_.back().tau;
  history_.push_back({x, before, before, t_s});
}

void CurrentEstimator::apply(const core::HullControl& tau) {
  if (!history_.empty()) history_.back().tau = tau;
}

}  // namespace tandem::usv
