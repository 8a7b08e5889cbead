#include "shared/tracking/motion_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tandem::tracking {
namespace {

MotionConfig config_of(MotionModel model) {
  MotionConfig c;
  c.model = model;
  return c;
}

// Noisy positions (sigma 0.5 m) of a target moving at v from p0, at 2 Hz.
struct Straight {
  Eigen::Vector2d p0{10.0, -5.0};
  Eigen::Vector2d v{1.5, -0.8};
  Eigen::Vector2d at(double t) const { return p0 + t * v; }
};

TEST(MotionFilter, ConstantVelocityFollowsAStraightMovingTarget) {
  const Straight target;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5);
  const Eigen::Matrix2d R = 0.25 * Eigen::Matrix2d::Identity();
  MotionFilter f(config_of(MotionModel::kConstantVelocity), target.at(0.0), R);
  double sum_err2 = 0.0, sum_v2 = 0.0;
  int n = 0;
  for (int k = 1; k <= 80; ++k) {
    const double t = 0.5 * k;
    f.predict(0.5);
    f.update(target.at(t) + Eigen::Vector2d(noise(rng), noise(rng)), R);
    if (t >= 20.0) {
      sum_err2 += (f.state().head<2>() - target.at(t)).squaredNorm();
      sum_v2 += (f.state().tail<2>() - target.v).squaredNorm();
      ++n;
    }
  }
  // Converged: the position better than the measurements (0.71 m radial),
  // the velocity within a few tenths of a metre per second.
  EXPECT_LT(std::sqrt(sum_err2 / n), 0.45);
  EXPECT_LT(std::sqrt(sum_v2 / n), 0.25);
  // The filter's own uncertainty agrees (within a factor) with its error.
  const double sigma_v = std::sqrt(f.covariance().bottomRightCorner<2, 2>().trace());
  EXPECT_GT(sigma_v, 0.02);
  EXPECT_LT(sigma_v, 0.5);
  EXPECT_EQ(f.turn_probability(), 0.0);
}

TEST(MotionFilter, CovarianceGrowsWhileCoasting) {
  for (const MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kImm}) {
    const Straight target;
    const Eigen::Matrix2d R = 0.25 * Eigen::Matrix2d::Identity();
    MotionFilter f(config_of(model), target.at(0.0), R);
    for (int k = 1; k <= 20; ++k) {
      f.predict(0.5);
      f.update(target.at(0.5 * k), R);
    }
    double last = f.covariance().topLeftCorner<2, 2>().trace();
    const Eigen::Vector2d p = f.state().head<2>();
    for (int k = 0; k < 20; ++k) {
      f.predict(0.5);
      const double trace = f.covariance().topLeftCorner<2, 2>().trace();
      EXPECT_GT(trace, last) << to_string(model) << " step " << k;
      last = trace;
    }
    // And the prediction carried on along the velocity: 10 s at 1.7 m/s.
    EXPECT_NEAR((f.state().head<2>() - p).norm(), 10.0 * target.v.norm(), 0.5) << to_string(model);
  }
}

TEST(MotionFilter, PredictingByZeroChangesNothing) {
  MotionFilter f(config_of(MotionModel::kImm), Eigen::Vector2d(1, 2), Eigen::Matrix2d::Identity());
  const Eigen::Matrix4d P = f.covariance();
  f.predict(0.0);
  EXPECT_EQ(f.covariance(), P);
  EXPECT_EQ(f.state(), Eigen::Vector4d(1, 2, 0, 0));
}

// A target on a circle (radius 12 m at 2.5 m/s: 0.21 rad/s, turning from x
// to y; 0.52 m/s^2 towards the centre).
constexpr double kTurnRate = 2.5 / 12.0;
Eigen::Vector2d on_circle(double t) {
  const double w = kTurnRate;
  return Eigen::Vector2d(12.0 * std::cos(w * t - M_PI / 2), 12.0 * std::sin(w * t - M_PI / 2));
}

double rmse_on_circle(MotionModel model, double* turn_rate, double* turn_probability) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5);
  const Eigen::Matrix2d R = 0.25 * Eigen::Matrix2d::Identity();
  MotionFilter f(config_of(model), on_circle(0.0), R);
  double sum = 0.0;
  int n = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.5 * k;
    f.predict(0.5);
    f.update(on_circle(t) + Eigen::Vector2d(noise(rng), noise(rng)), R);
    if (t >= 20.0) {
      sum += (f.state().head<2>() - on_circle(t)).squaredNorm();
      ++n;
    }
  }
  *turn_rate = f.turn_rate_radps();
  *turn_probability = f.turn_probability();
  return std::sqrt(sum / n);
}

TEST(MotionFilter, TheImmFollowsATurnBetterThanConstantVelocity) {
  double w_cv = 0.0, p_cv = 0.0, w_imm = 0.0, p_imm = 0.0;
  const double cv = rmse_on_circle(MotionModel::kConstantVelocity, &w_cv, &p_cv);
  const double imm = rmse_on_circle(MotionModel::kImm, &w_imm, &p_imm);
  EXPECT_LT(imm, 0.75 * cv) << "cv " << cv << " imm " << imm;
  EXPECT_GT(p_imm, 0.5);                // the turn model dominates
  EXPECT_NEAR(w_imm, kTurnRate, 0.05);  // and has the turn rate (positive: x towards y)
  EXPECT_EQ(w_cv, 0.0);
}

}  // namespace
}  // namespace tandem::tracking
