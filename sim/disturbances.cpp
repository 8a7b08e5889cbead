#include "sim/disturbances.hpp"

#include <cmath>

namespace tandem::sim {

namespace {
constexpr double kGravity = 9.81;
// Spread of the wave components around the mean direction (short-crestedness).
constexpr double kWaveDirectionSpreadRad = 0.4;
// Frequency band sampled, as multiples of the spectral peak frequency.
constexpr double kWaveBandLow = 0.7;
constexpr double kWaveBandHigh = 2.5;
}  // namespace

Disturbances::Disturbances(const DisturbanceConfig& config, std::uint64_t seed) : config_(config), rng_(seed) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  current_phase_rad_ = 2.0 * M_PI * unit(rng_);
  const WaveConfig& w = config_.waves;
  if (w.significant_height_m > 0.0 && w.components > 0) {
    // Pierson-Moskowitz spectrum in terms of Hs and the peak frequency:
    // S(w) = (5/16) Hs^2 wp^4 / w^5 exp(-5/4 (wp/w)^4); a_i = sqrt(2 S(w_i) dw).
    const double wp = 2.0 * M_PI / w.peak_period_s;
    const double w_lo = kWaveBandLow * wp, w_hi = kWaveBandHigh * wp;
    const double dw = (w_hi - w_lo) / w.components;
    for (int i = 0; i < w.components; ++i) {
      const double om = w_lo + (i + unit(rng_)) * dw;
      const double s = 5.0 / 16.0 * w.significant_height_m * w.significant_height_m * std::pow(wp, 4) /
                       std::pow(om, 5) * std::exp(-1.25 * std::pow(wp / om, 4));
      WaveComponent c;
      c.amplitude_m = std::sqrt(2.0 * s * dw);
      c.omega_radps = om;
      c.wavenumber_radpm = om * om / kGravity;  // deep water dispersion
      c.direction_rad = w.towards_rad + kWaveDirectionSpreadRad * (2.0 * unit(rng_) - 1.0);
      c.phase_rad = 2.0 * M_PI * unit(rng_);
      waves_.push_back(c);
    }
  }
}

void Disturbances::advance(double dt_s) {
  const WindConfig& w = config_.wind;
  if (w.gust_stddev_mps <= 0.0) return;
  // Exact discretisation of dg = -g/T dt + sigma sqrt(2/T) dW (stationary stddev sigma).
  const double a = std::exp(-dt_s / w.gust_time_constant_s);
  gust_mps_ = a * gust_mps_ + w.gust_stddev_mps * std::sqrt(1.0 - a * a) * normal_(rng_);
}

Eigen::Vector2d Disturbances::current_world_mps(double t_s) const {
  const CurrentConfig& c = config_.current;
  if (c.variation_mps <= 0.0) return c.mean_world_mps;
  const double phase = 2.0 * M_PI * t_s / c.variation_period_s + current_phase_rad_;
  return c.mean_world_mps + c.variation_mps * Eigen::Vector2d(std::cos(phase), std::sin(phase));
}

Eigen::Vector2d Disturbances::wind_world_mps() const {
  const WindConfig& w = config_.wind;
  const double speed = std::max(0.0, w.mean_speed_mps + gust_mps_);
  return speed * Eigen::Vector2d(std::cos(w.towards_rad), std::sin(w.towards_rad));
}

Eigen::Vector3d Disturbances::force_body(double t_s, const core::HullState& x) const {
  const double c = std::cos(x(2)), s = std::sin(x(2));
  Eigen::Vector3d force = Eigen::Vector3d::Zero();

  // Wind: drag on the relative wind, in the body frame.
  const WindConfig& w = config_.wind;
  const Eigen::Vector2d wind = wind_world_mps();
  if (wind.squaredNorm() > 0.0) {
    const Eigen::Vector2d wind_body(c * wind.x() + s * wind.y(), -s * wind.x() + c * wind.y());
    const Eigen::Vector2d rel = wind_body - Eigen::Vector2d(x(3), x(4));
    const double q = 0.5 * w.air_density_kgpm3 * w.drag_coefficient * rel.norm();
    force.x() += q * w.frontal_area_m2 * rel.x();
    force.y() += q * w.lateral_area_m2 * rel.y();
    force.z() += w.yaw_arm_m * q * w.lateral_area_m2 * rel.y();
  }

  // Waves: each component pushes along its direction of travel, with the
  // phase it has at the hull's position.
  const WaveConfig& wv = config_.waves;
  for (const auto& comp : waves_) {
    const Eigen::Vector2d k(std::cos(comp.direction_rad), std::sin(comp.direction_rad));
    const double phase = comp.wavenumber_radpm * k.dot(x.head<2>()) - comp.omega_radps * t_s + comp.phase_rad;
    const double f = wv.force_per_amplitude_npm * comp.amplitude_m * std::cos(phase);
    const double rel_dir = comp.direction_rad - x(2);
    force.x() += f * std::cos(rel_dir);
    force.y() += f * std::sin(rel_dir);
    force.z() += wv.yaw_moment_per_amplitude_nmpm * comp.amplitude_m * std::sin(phase) * std::sin(2.0 * rel_dir);
  }
  return force;
}

}  // namespace tandem::sim
