#include "usv_node/planning/motion_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tandem::usv {

MotionPrimitiveSet::MotionPrimitiveSet(double turning_radius_m, const LatticeConfig& config, bool allow_reverse)
    : heading_bins_(config.heading_bins), bin_width_rad_(kTwoPi / config.heading_bins) {
  if (!(turning_radius_m > 0.0) || config.heading_bins < 1 || !(config.step_length_m > 0.0)) {
    throw std::invalid_argument("MotionPrimitiveSet: radius, heading bins and step must be positive");
  }
  const int tight_bins =
      std::max(1, static_cast<int>(std::lround(config.step_length_m / (turning_radius_m * bin_width_rad_))));
  step_m_ = tight_bins * bin_width_rad_ * turning_radius_m;
  const double tight_rate = 1.0 / turning_radius_m;
  const double gentle_rate = bin_width_rad_ / step_m_;

  std::vector<MotionPrimitive> ahead;
  ahead.push_back({step_m_, 0.0, Direction::kForward, 0});
  ahead.push_back({step_m_, tight_rate, Direction::kForward, tight_bins});
  ahead.push_back({step_m_, -tight_rate, Direction::kForward, -tight_bins});
  if (config.gentle_turns && tight_bins >= 2) {
    ahead.push_back({step_m_, gentle_rate, Direction::kForward, 1});
    ahead.push_back({step_m_, -gentle_rate, Direction::kForward, -1});
  }
  primitives_ = ahead;
  if (allow_reverse) {
    for (MotionPrimitive p : ahead) {
      p.direction = Direction::kReverse;
      primitives_.push_back(p);
    }
  }
}

std::vector<double> MotionPrimitiveSet::heading_rates() const {
  std::vector<double> rates;
  for (const auto& p : primitives_) rates.push_back(p.heading_rate_1pm);
  std::sort(rates.begin(), rates.end());
  rates.erase(std::unique(rates.begin(), rates.end()), rates.end());
  return rates;
}

}  // namespace tandem::usv
