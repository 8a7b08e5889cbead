// Environmental disturbances on the hull, seeded and deterministic:
//  - ocean current: a world-frame velocity, constant or slowly varying, that
//    enters the hull model through the relative velocity nu_r = nu - nu_c;
//  - wind: mean wind plus gusts (a first-order Gauss-Markov process), turned
//    into surge / sway force and yaw moment by drag on the above-water hull;
//  - waves: first-order wave-induced force, a sum of regular components whose
//    amplitudes follow a Pierson-Moskowitz spectrum with random phases.
// All are off (zero) by default.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

#include "shared/core/otter_model.hpp"

namespace tandem::sim {

struct CurrentConfig {
  Eigen::Vector2d mean_world_mps = Eigen::Vector2d::Zero();  // (north, east)
  double variation_mps = 0.0;  // amplitude of a slow rotation-free oscillation of the current
  double variation_period_s = 300.0;
};

struct WindConfig {
  double mean_speed_mps = 0.0;
  double towards_rad = 0.0;      // the direction the wind blows towards, from north to east
  double gust_stddev_mps = 0.0;  // standard deviation of the gust speed
  double gust_time_constant_s = 5.0;
  // Drag on the above-water Otter (assumed: hull and payload box ~0.4 m high).
  double air_density_kgpm3 = 1.225;
  double frontal_area_m2 = 0.45;
  double lateral_area_m2 = 0.8;
  double drag_coefficient = 1.0;
  double yaw_arm_m = 0.1;  // centre of lateral pressure ahead of the CO
};

struct WaveConfig {
  double significant_height_m = 0.0;  // Hs; 0: no waves
  double peak_period_s = 3.0;
  double towards_rad = 0.0;  // mean direction of travel
  int components = 12;
  // First-order wave force per metre of wave amplitude (Froude-Krylov scale
  // for a 2 m catamaran: rho g * waterplane area ~ 1025*9.81*0.5 m^2, reduced
  // by the hull's short length relative to the wave length).
  double force_per_amplitude_npm = 1500.0;
  double yaw_moment_per_amplitude_nmpm = 150.0;
};

struct DisturbanceConfig {
  CurrentConfig current;
  WindConfig wind;
  WaveConfig waves;
};

class Disturbances {
 public:
  Disturbances(const DisturbanceConfig& config, std::uint64_t seed);

  // Advances the gust process by dt_s (call once per plant step).
  void advance(double dt_s);

  Eigen::Vector2d current_world_mps(double t_s) const;
  // Wind and wave force in the body frame (surge N, sway N, yaw N m) on a
  // hull at `state` (x, y, psi, u, v, r) at time t_s.
  Eigen::Vector3d force_body(double t_s, const core::HullState& state) const;
  // The wind velocity over the water now (north, east), gusts included.
  Eigen::Vector2d wind_world_mps() const;

 private:
  struct WaveComponent {
    double amplitude_m;
    double omega_radps;
    double wavenumber_radpm;
    double direction_rad;
    double phase_rad;
  };
  DisturbanceConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double gust_mps_ = 0.0;
  double current_phase_rad_ = 0.0;
  std::vector<WaveComponent> waves_;
};

}  // namespace tandem::sim
