#include "shared/tracking/motion_filter.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace tandem::tracking {
namespace {

using State = MotionFilter::State;
using Covariance = MotionFilter::Covariance;

constexpr double kMinModelProbability = 1e-4;

// White-acceleration noise on [x, y, vx, vy] over a step T.
Covariance accel_noise(double q, double T) {
  Covariance Q = Covariance::Zero();
  const double t2 = T * T, t3 = t2 * T;
  for (int a = 0; a < 2; ++a) {
    Q(a, a) = q * t3 / 3.0;
    Q(a, a + 2) = Q(a + 2, a) = q * t2 / 2.0;
    Q(a + 2, a + 2) = q * T;
  }
  return Q;
}

void predict_cv(State& x, Covariance& P, double q, double T) {
  Covariance F = Covariance::Identity();
  F(0, 2) = F(1, 3) = T;
  // CV: the turn rate plays no part in the motion and is carried unchanged,
  // so that mixing with the CT model does not drag its turn rate to zero.
  x = F * x;
  P = F * P * F.transpose() + accel_noise(q, T);
}

// Coordinated turn: the velocity turns at omega, the position follows the arc.
void predict_ct(State& x, Covariance& P, double q, double q_omega, double max_omega, double T) {
  const double w = std::clamp(x(4), -max_omega, max_omega);
  const double vx = x(2), vy = x(3);
  const double s = std::sin(w * T), c = std::cos(w * T);
  double a, b, da, db;  // a = sin(wT)/w, b = (1 - cos(wT))/w and their derivatives in w
  if (std::abs(w) > 1e-6) {
    a = s / w;
    b = (1.0 - c) / w;
    da = (T * c * w - s) / (w * w);
    db = (T * s * w - (1.0 - c)) / (w * w);
  } else {
    a = T;
    b = 0.5 * w * T * T;
    da = -w * T * T * T / 3.0;
    db = 0.5 * T * T;
  }
  Covariance F = Covariance::Identity();
  F(0, 2) = a;
  F(0, 3) = -b;
  F(1, 2) = b;
  F(1, 3) = a;
  F(2, 2) = c;
  F(2, 3) = -s;
  F(3, 2) = s;
  F(3, 3) = c;
  F(0, 4) = da * vx - db * vy;
  F(1, 4) = db * vx + da * vy;
  F(2, 4) = -T * s * vx - T * c * vy;
  F(3, 4) = T * c * vx - T * s * vy;
  State xn;
  xn << x(0) + a * vx - b * vy, x(1) + b * vx + a * vy, c * vx - s * vy, s * vx + c * vy, w;
  x = xn;
  Covariance Q = accel_noise(q, T);
  Q(4, 4) = q_omega * T;
  P = F * P * F.transpose() + Q;
}

void kalman_update(State& x, Covariance& P, const Eigen::Vector2d& z, const Eigen::Matrix2d& R,
                   double* log_likelihood) {
  const Eigen::Vector2d nu = z - x.head<2>();
  const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + R;
  const Eigen::LLT<Eigen::Matrix2d> llt(S);
  const Eigen::Matrix<double, 5, 2> PHt = P.leftCols<2>();
  const Eigen::Matrix<double, 5, 2> K = llt.solve(PHt.transpose()).transpose();
  x += K * nu;
  // Joseph form: stays symmetric positive semi-definite.
  Eigen::Matrix<double, 5, 5> IKH = Covariance::Identity();
  IKH.leftCols<2>() -= K;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (log_likelihood) {
    const Eigen::Matrix2d L = llt.matrixL();
    const double log_det = 2.0 * (std::log(L(0, 0)) + std::log(L(1, 1)));
    const double d2 = nu.dot(llt.solve(nu));
    *log_likelihood = -0.5 * d2 - 0.5 * log_det - std::log(2.0 * 3.14159265358979323846);
  }
}

}  // namespace

const char* to_string(MotionModel model) { return model == MotionModel::kImm ? "imm_cv_ct" : "cv"; }

MotionFilter::MotionFilter(const MotionConfig& config, const Eigen::Vector2d& z, const Eigen::Matrix2d& R)
    : config_(config), model_(config.model) {
  State x = State::Zero();
  x.head<2>() = z;
  Covariance P = Covariance::Zero();
  P.topLeftCorner<2, 2>() = R;
  const double sv = config.initial_velocity_stddev_mps;
  P(2, 2) = P(3, 3) = sv * sv;
  xm_[0] = xm_[1] = x;
  Pm_[0] = Pm_[1] = P;
  const double sw = config.initial_turn_rate_stddev_radps;
  Pm_[1](4, 4) = sw * sw;
  mu_ = model_ == MotionModel::kImm ? std::array<double, 2>{0.8, 0.2} : std::array<double, 2>{1.0, 0.0};
  combine();
}

void MotionFilter::predict(double dt_s) {
  if (!(dt_s > 0.0)) return;
  if (model_ == MotionModel::kConstantVelocity) {
    predict_cv(xm_[0], Pm_[0], config_.cv_accel_psd_m2ps3, dt_s);
    combine();
    return;
  }
  // IMM mixing: p[i][j] = P(model j after the step | model i before).
  const double stay0 = std::exp(-dt_s / config_.cv_sojourn_s);
  const double stay1 = std::exp(-dt_s / config_.ct_sojourn_s);
  const double p[2][2] = {{stay0, 1.0 - stay0}, {1.0 - stay1, stay1}};
  std::array<double, 2> c{};
  for (int j = 0; j < 2; ++j) c[j] = p[0][j] * mu_[0] + p[1][j] * mu_[1];
  std::array<State, 2> x0;
  std::array<Covariance, 2> P0;
  for (int j = 0; j < 2; ++j) {
    const double w0 = p[0][j] * mu_[0] / c[j], w1 = p[1][j] * mu_[1] / c[j];
    x0[j] = w0 * xm_[0] + w1 * xm_[1];
    const State d0 = xm_[0] - x0[j], d1 = xm_[1] - x0[j];
    P0[j] = w0 * (Pm_[0] + d0 * d0.transpose()) + w1 * (Pm_[1] + d1 * d1.transpose());
  }
  xm_ = x0;
  Pm_ = P0;
  predict_cv(xm_[0], Pm_[0], config_.cv_accel_psd_m2ps3, dt_s);
  predict_ct(xm_[1], Pm_[1], config_.ct_accel_psd_m2ps3, config_.turn_rate_psd_rad2ps3, config_.max_turn_rate_radps,
             dt_s);
  mu_ = c;
  combine();
}

void MotionFilter::innovation(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, Eigen::Vector2d& nu,
                              Eigen::Matrix2d& S) const {
  nu = z - x_.head<2>();
  S = P_.topLeftCorner<2, 2>() + R;
}

void MotionFilter::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  if (model_ == MotionModel::kConstantVelocity) {
    kalman_update(xm_[0], Pm_[0], z, R, nullptr);
    combine();
    return;
  }
  std::array<double, 2> log_l{};
  for (int j = 0; j < 2; ++j) kalman_update(xm_[j], Pm_[j], z, R, &log_l[static_cast<std::size_t>(j)]);
  const double top = std::max(log_l[0], log_l[1]);
  double sum = 0.0;
  for (int j = 0; j < 2; ++j) {
    mu_[j] *= std::exp(log_l[j] - top);
    sum += mu_[j];
  }
  for (int j = 0; j < 2; ++j) mu_[j] = std::max(mu_[j] / sum, kMinModelProbability);
  sum = mu_[0] + mu_[1];
  for (int j = 0; j < 2; ++j) mu_[j] /= sum;
  combine();
}

void MotionFilter::combine() {
  if (model_ == MotionModel::kConstantVelocity) {
    x_ = xm_[0];
    P_ = Pm_[0];
    return;
  }
  x_ = mu_[0] * xm_[0] + mu_[1] * xm_[1];
  P_.setZero();
  for (int j = 0; j < 2; ++j) {
    const State d = xm_[j] - x_;
    P_ += mu_[j] * (Pm_[j] + d * d.transpose());
  }
}

}  // namespace tandem::tracking
