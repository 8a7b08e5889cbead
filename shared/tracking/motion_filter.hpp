// The state estimator of one track: a constant-velocity (CV) Kalman filter,
// or an interacting multiple model (IMM) filter of CV and a coordinated turn
// (CT, an extended Kalman filter with the turn rate in the state).
//
// State, both models: [x, y, vx, vy, omega] in the world plane (x north, y
// east; m, m/s; omega, rad/s, positive turning from x towards y). The CV
// model holds omega at zero. Measurements are positions: z = [x, y] + noise
// of covariance R.
//
// Process noise: white acceleration of power spectral density q (m^2/s^3) on
// each axis, Q = q [T^3/3, T^2/2; T^2/2, T] per axis over a step T; the CT
// model adds a random walk of the turn rate (q_omega T). The IMM's model
// switches are a Markov chain in continuous time: a model is kept over a step
// T with probability exp(-T / sojourn_s).
#pragma once

#include <Eigen/Core>

#include <array>

namespace tandem::tracking {

enum class MotionModel { kConstantVelocity, kImm };
const char* to_string(MotionModel model);

struct MotionConfig {
  // IMM: as good as CV on straight courses and better in turns
  // (docs/tracking.md), at a few microseconds more per track and frame.
  MotionModel model = MotionModel::kImm;
  // CV: vessels change speed and course gently; 0.05 m^2/s^3 lets the speed
  // drift by about 0.22 m/s over a second's worth of steps (sqrt(q T)).
  double cv_accel_psd_m2ps3 = 0.05;
  // CT (IMM only): the turn itself is in the model, so less acceleration noise.
  double ct_accel_psd_m2ps3 = 0.02;
  double turn_rate_psd_rad2ps3 = 0.002;  // the turn rate's random walk
  double cv_sojourn_s = 20.0;            // mean time in CV before switching to CT
  double ct_sojourn_s = 10.0;            // and back
  double max_turn_rate_radps = 0.6;      // the CT model's turn rate is clamped to this
  // A new track: velocity unknown, about +-2 sigma covers a fast vessel.
  double initial_velocity_stddev_mps = 5.0;
  double initial_turn_rate_stddev_radps = 0.1;
};

class MotionFilter {
 public:
  using State = Eigen::Matrix<double, 5, 1>;
  using Covariance = Eigen::Matrix<double, 5, 5>;

  MotionFilter() = default;
  // A track started from one position measurement, velocity zero with the
  // configured uncertainty.
  MotionFilter(const MotionConfig& config, const Eigen::Vector2d& z, const Eigen::Matrix2d& R);

  // Propagates by dt_s >= 0 (0: nothing changes).
  void predict(double dt_s);
  // The innovation nu = z - H x and S = H P H^T + R of the (combined) prediction.
  void innovation(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, Eigen::Vector2d& nu, Eigen::Matrix2d& S) const;
  void update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R);

  // The combined estimate: [x, y, vx, vy] and its covariance.
  Eigen::Vector4d state() const { return x_.head<4>(); }
  Eigen::Matrix4d covariance() const { return P_.topLeftCorner<4, 4>(); }
  double turn_rate_radps() const { return x_(4); }
  // IMM: the probability of the CT model (0 for a CV filter).
  double turn_probability() const { return model_ == MotionModel::kImm ? mu_[1] : 0.0; }

 private:
  void combine();
  MotionConfig config_;
  MotionModel model_ = MotionModel::kConstantVelocity;
  std::array<State, 2> xm_{State::Zero(), State::Zero()};  // per model: 0 CV, 1 CT
  std::array<Covariance, 2> Pm_{Covariance::Zero(), Covariance::Zero()};
  std::array<double, 2> mu_{1.0, 0.0};
  State x_ = State::Zero();
  Covariance P_ = Covariance::Zero();
};

}  // namespace tandem::tracking
