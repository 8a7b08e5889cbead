// Tests of the Otter 3-DOF hull model against the reference table of docs/hull_model.md.
#include "shared/core/otter_model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "shared/core/config_reader.hpp"

#ifndef TANDEM_SOURCE_DIR
#error "TANDEM_SOURCE_DIR must be defined as a string literal holding the repository root"
#endif

namespace tandem::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;

std::string shipped_config_path() { return std::string(TANDEM_SOURCE_DIR) + "/config/vessel/otter.yaml"; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Writes `text` to a file in the temp directory, named after the running test.
std::string write_temp_yaml(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("otter_model_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream out(path);
  out << text;
  return path.string();
}

// The ConfigError message of load_otter_params on `text` ("" when none is thrown).
std::string load_error(const std::string& text) {
  const std::string path = write_temp_yaml(text);
  std::string message;
  try {
    load_otter_params(path);
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

template <class Derived>
double relative_error(const Eigen::MatrixBase<Derived>& analytic, const Eigen::MatrixBase<Derived>& numeric) {
  return (analytic - numeric).norm() / numeric.norm();
}

// Central finite differences of derivative() and step().
void fd_jacobians(const OtterModel& model, const HullState& x, const HullControl& tau, const Eigen::Vector2d& current,
                  double dt_s, bool discrete, HullStateJacobian& A, HullControlJacobian& B) {
  auto f = [&](const HullState& xs, const HullControl& us) {
    return discrete ? model.step(xs, us, dt_s, current) : model.derivative(xs, us, current);
  };
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    HullState plus = x;
    HullState minus = x;
    plus(j) += h;
    minus(j) -= h;
    A.col(j) = (f(plus, tau) - f(minus, tau)) / (2.0 * h);
  }
  for (int j = 0; j < 2; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(tau(j)));
    HullControl plus = tau;
    HullControl minus = tau;
    plus(j) += h;
    minus(j) -= h;
    B.col(j) = (f(x, plus) - f(x, minus)) / (2.0 * h);
  }
}

// otter.py crossFlowDrag() transcribed (stations at xL += dx from -L/2, n = 20),
// with 0.5 rho T Cd dx chosen so that the pure-sway total is the reference's 211.
void otter_py_crossflow(double v_r, double r, double& y, double& n) {
  const double length = 2.0;
  const int strips = 20;
  const double dx = length / strips;
  const double half_rho_t_cd_dx = 211.0 / (strips + 1);
  y = 0.0;
  n = 0.0;
  double x_l = -length / 2.0;
  for (int i = 0; i < strips + 1; ++i) {
    const double u_cf = std::abs(v_r + x_l * r) * (v_r + x_l * r);
    y -= half_rho_t_cd_dx * u_cf;
    n -= half_rho_t_cd_dx * x_l * u_cf;
    x_l += dx;
  }
}

OtterParams separable_params() {
  OtterParams p;
  p.crossflow_model = OtterParams::CrossFlowModel::kSeparable;
  return p;
}

struct Sample {
  HullState x;
  HullControl tau;
  Eigen::Vector2d current;
};

// Seeded random states, plus fixed ones with negative v and r, with and without current.
std::vector<Sample> jacobian_samples() {
  std::vector<Sample> samples;
  Sample s;
  s.x << 3.0, -2.0, 0.7, 1.5, -0.3, -0.25;
  s.tau << 150.0, -30.0;
  s.current << 0.4, -0.3;
  samples.push_back(s);
  s.x << -10.0, 5.0, -2.5, 0.4, -0.6, -0.5;
  s.tau << 20.0, -60.0;
  s.current << 0.0, 0.0;
  samples.push_back(s);
  s.x << 0.0, 0.0, 4.0, -0.5, 0.2, 0.35;
  s.tau << -80.0, 70.0;
  s.current << -0.5, 0.6;
  samples.push_back(s);

  std::mt19937 rng(20240611u);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  std::uniform_real_distribution<double> heading(-6.0, 6.0);
  std::uniform_real_distribution<double> surge(-1.0, 3.0);
  std::uniform_real_distribution<double> sway(-1.0, 1.0);
  std::uniform_real_distribution<double> yaw_rate(-0.6, 0.6);
  std::uniform_real_distribution<double> force(-130.0, 239.0);
  std::uniform_real_distribution<double> moment(-73.0, 73.0);
  std::uniform_real_distribution<double> flow(-0.8, 0.8);
  for (int i = 0; i < 12; ++i) {
    s.x << pos(rng), pos(rng), heading(rng), surge(rng), sway(rng), yaw_rate(rng);
    s.tau << force(rng), moment(rng);
    s.current << flow(rng), flow(rng);
    samples.push_back(s);
  }
  return samples;
}

// Row of the reference's table "Behaviour to test against".
struct SteadyRow {
  double n_left_radps, n_right_radps;
  double tau_u_n, tau_r_nm;
  double u_mps, r_degps, radius_m;  // radius_m <= 0: straight line
};

TEST(OtterModel, SteadyStatesMatchReferenceTable) {
  const SteadyRow rows[] = {
      {103.9, 103.9, 239.4, 0.0, 3.086, 0.0, 0.0},  {75.0, 75.0, 124.7, 0.0, 1.607, 0.0, 0.0},
      {103.9, 80.0, 190.6, 19.3, 2.34, 15.6, 8.6},  {103.9, 0.0, 119.7, 47.3, 1.46, 17.3, 4.9},
      {103.9, -101.7, 53.0, 73.6, 0.64, 20.0, 1.9},
  };
  const OtterModel model;
  const double dt_s = 0.01;
  const int steps = 12000;  // 120 s
  for (const SteadyRow& row : rows) {
    SCOPED_TRACE("n = (" + std::to_string(row.n_left_radps) + ", " + std::to_string(row.n_right_radps) + ")");
    const PropellerThrusts thrusts{model.thrust_from_propeller_speed(row.n_left_radps),
                                   model.thrust_from_propeller_speed(row.n_right_radps)};
    const HullControl tau = model.tau_from_thrusts(thrusts);
    EXPECT_NEAR(tau(0), row.tau_u_n, 0.01 * row.tau_u_n);
    if (row.tau_r_nm == 0.0) {
      EXPECT_EQ(tau(1), 0.0);
    } else {
      EXPECT_NEAR(tau(1), row.tau_r_nm, 0.01 * row.tau_r_nm);
    }

    HullState x = HullState::Zero();
    for (int k = 0; k < steps; ++k) x = model.step(x, tau, dt_s);

    // Settled: the body velocities no longer change.
    const HullState xdot = model.derivative(x, tau);
    EXPECT_LT(xdot.tail<3>().norm(), 1e-6);

    const double u = x(3);
    const double v = x(4);
    const double r = x(5);
    const double speed = std::hypot(u, v);
    EXPECT_NEAR(u, row.u_mps, 0.02 * row.u_mps);
    if (row.radius_m <= 0.0) {
      EXPECT_NEAR(v, 0.0, 1e-12);
      EXPECT_NEAR(r, 0.0, 1e-12);
      std::printf(
          "[ steady   ] n=(%.1f, %.1f) tau=(%.2f N, %.2f N m) u=%.4f m/s (table %.3f) "
          "straight\n",
          row.n_left_radps, row.n_right_radps, tau(0), tau(1), u, row.u_mps);
    } else {
      const double radius_m = speed / r;
      EXPECT_NEAR(radius_m, row.radius_m, 0.05 * row.radius_m);
      EXPECT_NEAR(r * kRadToDeg, row.r_degps, 0.05 * row.r_degps);
      std::printf(
          "[ steady   ] n=(%.1f, %.1f) tau=(%.2f N, %.2f N m) u=%.4f m/s (table %.3f) "
          "v=%.4f m/s r=%.3f deg/s (table %.1f) R=%.3f m (table %.1f)\n",
          row.n_left_radps, row.n_right_radps, tau(0), tau(1), u, row.u_mps, v, r * kRadToDeg, row.r_degps, radius_m,
          row.radius_m);
    }
  }
}

TEST(OtterModel, PortThrustAboveStarboardTurnsToStarboard) {
  const OtterModel model;
  const HullControl tau = model.tau_from_thrusts(PropellerThrusts{100.0, 50.0});
  EXPECT_GT(tau(1), 0.0);
  HullState x = HullState::Zero();  // at rest, heading north
  EXPECT_GT(model.derivative(x, tau)(5), 0.0);
  for (int k = 0; k < 1000; ++k) x = model.step(x, tau, 0.01);  // 10 s
  EXPECT_GT(x(5), 0.0);                                         // r > 0
  EXPECT_GT(x(2), 0.0);                                         // psi increasing: bow from north towards east
  EXPECT_GT(x(1), 0.0);                                         // it has moved east, to starboard of its start heading
  // Mirror image: starboard above port turns to port.
  const HullControl mirrored = model.tau_from_thrusts(PropellerThrusts{50.0, 100.0});
  HullState y = HullState::Zero();
  for (int k = 0; k < 1000; ++k) y = model.step(y, mirrored, 0.01);
  EXPECT_NEAR(y(2), -x(2), 1e-9);
  EXPECT_NEAR(y(1), -x(1), 1e-9);
}

TEST(OtterModel, MatchesReferenceEquationsInStillWater) {
  // The reference's equations written out with its numbers; catches sign and
  // transcription errors that the Jacobian tests cannot. Both cross-flow models.
  const OtterModel strip_model;
  const OtterModel separable_model(separable_params());
  Eigen::Matrix3d m;
  m << 85.5, 0, 0, 0, 162.5, 12.25, 0, 12.25, 42.651;
  for (const Sample& s : jacobian_samples()) {
    const double u = s.x(3), v = s.x(4), r = s.x(5);
    const Eigen::Vector3d c_rb(-80.0 * (v + 0.1531 * r) * r, 80.0 * u * r, 80.0 * 0.1531 * u * r);
    const Eigen::Vector3d c_a(-82.5 * v * r, 5.5 * u * r, 77.0 * u * v);
    const Eigen::Vector3d d(77.554 * u, 162.5 * v, 42.651 * r);
    const Eigen::Vector3d tau(s.tau(0), 0.0, s.tau(1));
    double y_strip = 0.0, n_strip = 0.0;
    otter_py_crossflow(v, r, y_strip, n_strip);
    const Eigen::Vector3d d_nl_strip(0.0, -y_strip, 426.5 * std::abs(r) * r - n_strip);
    const Eigen::Vector3d d_nl_separable(0.0, 211.0 * std::abs(v) * v, (426.5 + 60.8) * std::abs(r) * r);
    const Eigen::Vector3d nu_dot_strip = m.inverse() * (tau - c_rb - c_a - d - d_nl_strip);
    const Eigen::Vector3d nu_dot_separable = m.inverse() * (tau - c_rb - c_a - d - d_nl_separable);
    for (const OtterModel* model : {&strip_model, &separable_model}) {
      const HullState f = model->derivative(s.x, s.tau);
      EXPECT_NEAR(f(0), u * std::cos(s.x(2)) - v * std::sin(s.x(2)), 1e-12);
      EXPECT_NEAR(f(1), u * std::sin(s.x(2)) + v * std::cos(s.x(2)), 1e-12);
      EXPECT_EQ(f(2), r);
    }
    const Eigen::Vector3d f_strip = strip_model.derivative(s.x, s.tau).tail<3>();
    const Eigen::Vector3d f_separable = separable_model.derivative(s.x, s.tau).tail<3>();
    EXPECT_LT((f_strip - nu_dot_strip).norm(), 1e-10 * (1.0 + nu_dot_strip.norm()));
    EXPECT_LT((f_separable - nu_dot_separable).norm(), 1e-10 * (1.0 + nu_dot_separable.norm()));
  }
}

TEST(OtterModel, StripCrossFlowReducesToReferenceCoefficients) {
  // Pure sway: Y = -211 |v| v; pure yaw: N = -60.8 |r| r (reference, to 0.1 %).
  const OtterModel strip_model;
  const OtterModel no_crossflow = [] {
    OtterParams p;
    p.crossflow_sway_ns2pm2 = 0.0;
    return OtterModel(p);
  }();
  const Eigen::Matrix3d& m = strip_model.params().mass_matrix;
  for (const double v : {-0.8, 0.3}) {
    HullState x = HullState::Zero();
    x(4) = v;
    const Eigen::Vector3d force = m * (strip_model.derivative(x, HullControl::Zero()).tail<3>() -
                                       no_crossflow.derivative(x, HullControl::Zero()).tail<3>());
    EXPECT_NEAR(force(1), -211.0 * std::abs(v) * v, 1e-9);
    EXPECT_NEAR(force(2), 0.0, 1e-9);
  }
  for (const double r : {-0.5, 0.2}) {
    HullState x = HullState::Zero();
    x(5) = r;
    const Eigen::Vector3d force = m * (strip_model.derivative(x, HullControl::Zero()).tail<3>() -
                                       no_crossflow.derivative(x, HullControl::Zero()).tail<3>());
    EXPECT_NEAR(force(2), -60.8 * std::abs(r) * r, 0.001 * 60.8 * r * r);
  }
}

TEST(OtterModel, CurrentSatisfiesTextbookEquationOfMotion) {
  // M_RB nu' + M_A nu_r' + C_RB(nu) nu + C_A(nu_r) nu_r + D nu_r + d_nl(nu_r) = tau
  // with nu_r' = nu' - d(nu_c)/dt. Exact when M23 = m_total x_g (here made so).
  OtterParams p;
  p.x_g_m = p.mass_matrix(1, 2) / p.m_total_kg;
  const OtterModel model(p);
  const double m = p.m_total_kg, xg = p.x_g_m;
  const double xa = p.added_mass_x_udot_kg, ya = p.added_mass_y_vdot_kg;
  for (const Sample& s : jacobian_samples()) {
    const double psi = s.x(2), u = s.x(3), v = s.x(4), r = s.x(5);
    const double u_c = std::cos(psi) * s.current(0) + std::sin(psi) * s.current(1);
    const double v_c = -std::sin(psi) * s.current(0) + std::cos(psi) * s.current(1);
    const double ur = u - u_c, vr = v - v_c;
    const Eigen::Vector3d nu_dot = model.derivative(s.x, s.tau, s.current).tail<3>();
    const Eigen::Vector3d nu_c_dot(r * v_c, -r * u_c, 0.0);
    const Eigen::Vector3d ma_nu_c_dot(xa * nu_c_dot(0), ya * nu_c_dot(1), 0.0);
    const Eigen::Vector3d c_rb(-m * (v + xg * r) * r, m * u * r, m * xg * u * r);
    const Eigen::Vector3d c_a(-ya * vr * r, xa * ur * r, (ya - xa) * ur * vr);
    const Eigen::Vector3d d = p.linear_damping.cwiseProduct(Eigen::Vector3d(ur, vr, r));
    double y_cf = 0.0, n_cf = 0.0;
    otter_py_crossflow(vr, r, y_cf, n_cf);
    const Eigen::Vector3d d_nl(0.0, -y_cf, p.yaw_damping_quadratic_nms2 * std::abs(r) * r - n_cf);
    const Eigen::Vector3d residual =
        p.mass_matrix * nu_dot - ma_nu_c_dot + c_rb + c_a + d + d_nl - Eigen::Vector3d(s.tau(0), 0.0, s.tau(1));
    EXPECT_LT(residual.norm(), 1e-9 * (1.0 + s.tau.norm()));
  }
}

TEST(OtterModel, MotionInCurrentIsStillWaterMotionPlusDrift) {
  // An irrotational current constant in the earth frame: the motion relative
  // to the water is the still-water motion, and the hull drifts with the water.
  const OtterModel model;
  const Eigen::Vector2d current(0.5, -0.3);
  const HullControl tau(150.0, 30.0);
  HullState still;
  still << 0.0, 0.0, 0.4, 1.0, -0.1, 0.05;
  HullState drifting = still;
  const double psi0 = still(2);
  drifting(3) += std::cos(psi0) * current(0) + std::sin(psi0) * current(1);
  drifting(4) += -std::sin(psi0) * current(0) + std::cos(psi0) * current(1);
  const double dt_s = 0.01;
  const int steps = 3000;  // 30 s, several turns of heading
  for (int k = 0; k < steps; ++k) {
    still = model.step(still, tau, dt_s);
    drifting = model.step(drifting, tau, dt_s, current);
  }
  const double t_s = steps * dt_s;
  const double psi = drifting(2);
  EXPECT_NEAR(drifting(2), still(2), 1e-7);
  EXPECT_NEAR(drifting(3) - (std::cos(psi) * current(0) + std::sin(psi) * current(1)), still(3), 1e-7);
  EXPECT_NEAR(drifting(4) - (-std::sin(psi) * current(0) + std::cos(psi) * current(1)), still(4), 1e-7);
  EXPECT_NEAR(drifting(5), still(5), 1e-7);
  EXPECT_NEAR(drifting(0), still(0) + current(0) * t_s, 1e-6);
  EXPECT_NEAR(drifting(1), still(1) + current(1) * t_s, 1e-6);
  EXPECT_GT(std::abs(still(2) - psi0), 1.0);  // it really turned
}

// The default (strip cross-flow) model and the separable-approximation model.
std::vector<OtterModel> both_crossflow_models() { return {OtterModel{}, OtterModel{separable_params()}}; }

TEST(OtterModel, ContinuousJacobiansMatchFiniteDifferences) {
  double worst = 0.0;
  for (const OtterModel& model : both_crossflow_models()) {
    for (const Sample& s : jacobian_samples()) {
      HullStateJacobian A, A_fd;
      HullControlJacobian B, B_fd;
      model.derivative_jacobians(s.x, s.tau, s.current, A, B);
      fd_jacobians(model, s.x, s.tau, s.current, 0.0, false, A_fd, B_fd);
      EXPECT_LT(relative_error(A, A_fd), 1e-5) << "x = " << s.x.transpose();
      EXPECT_LT(relative_error(B, B_fd), 1e-5) << "x = " << s.x.transpose();
      worst = std::max({worst, relative_error(A, A_fd), relative_error(B, B_fd)});
    }
  }
  std::printf("[ jacobian ] continuous: worst relative error %.2e\n", worst);
}

TEST(OtterModel, DiscreteJacobiansMatchFiniteDifferencesAndStep) {
  double worst = 0.0;
  for (const OtterModel& model : both_crossflow_models()) {
    for (const double dt_s : {0.02, 0.1, 0.25}) {
      for (const Sample& s : jacobian_samples()) {
        HullStateJacobian A_d, A_fd;
        HullControlJacobian B_d, B_fd;
        const HullState next = model.step_with_jacobians(s.x, s.tau, dt_s, s.current, A_d, B_d);
        const HullState expected = model.step(s.x, s.tau, dt_s, s.current);
        EXPECT_LE((next - expected).norm(), 1e-12 * (1.0 + expected.norm()));
        fd_jacobians(model, s.x, s.tau, s.current, dt_s, true, A_fd, B_fd);
        EXPECT_LT(relative_error(A_d, A_fd), 1e-5) << "dt " << dt_s << " x " << s.x.transpose();
        EXPECT_LT(relative_error(B_d, B_fd), 1e-5) << "dt " << dt_s << " x " << s.x.transpose();
        worst = std::max({worst, relative_error(A_d, A_fd), relative_error(B_d, B_fd)});
      }
    }
  }
  std::printf("[ jacobian ] discrete RK4: worst relative error %.2e\n", worst);
}

TEST(OtterModel, ThrustModelRoundTripsAndLimits) {
  const OtterModel model;
  const OtterParams& p = model.params();
  EXPECT_NEAR(model.max_thrust_n(), 119.7, 0.2);
  EXPECT_NEAR(model.min_thrust_n(), -66.7, 0.2);
  EXPECT_EQ(model.thrust_from_propeller_speed(0.0), 0.0);
  EXPECT_DOUBLE_EQ(model.thrust_from_propeller_speed(50.0), 0.01108 * 2500.0);
  EXPECT_DOUBLE_EQ(model.thrust_from_propeller_speed(-50.0), -0.006445 * 2500.0);

  for (int i = 0; i <= 100; ++i) {
    const double n = p.n_min_radps + (p.n_max_radps - p.n_min_radps) * i / 100.0;
    const double thrust = model.thrust_from_propeller_speed(n);
    EXPECT_NEAR(model.propeller_speed_from_thrust(thrust), n, 1e-9);
    EXPECT_GE(thrust, model.min_thrust_n() - 1e-12);
    EXPECT_LE(thrust, model.max_thrust_n() + 1e-12);
  }

  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> in_range(model.min_thrust_n(), model.max_thrust_n());
  for (int i = 0; i < 100; ++i) {
    const PropellerThrusts t{in_range(rng), in_range(rng)};
    EXPECT_NEAR(model.thrust_from_propeller_speed(model.propeller_speed_from_thrust(t.port_n)), t.port_n, 1e-9);
    const HullControl tau = model.tau_from_thrusts(t);
    const PropellerThrusts back = model.thrusts_from_tau(tau);
    EXPECT_NEAR(back.port_n, t.port_n, 1e-9);
    EXPECT_NEAR(back.starboard_n, t.starboard_n, 1e-9);
    // Feasible tau: saturate() leaves it alone.
    EXPECT_LT((model.saturate(tau) - tau).norm(), 1e-9);
  }

  std::uniform_real_distribution<double> wide_force(-600.0, 600.0);
  std::uniform_real_distribution<double> wide_moment(-300.0, 300.0);
  for (int i = 0; i < 200; ++i) {
    const HullControl tau(wide_force(rng), wide_moment(rng));
    const PropellerThrusts t = model.thrusts_from_tau(model.saturate(tau));
    EXPECT_GE(t.port_n, model.min_thrust_n() - 1e-9);
    EXPECT_LE(t.port_n, model.max_thrust_n() + 1e-9);
    EXPECT_GE(t.starboard_n, model.min_thrust_n() - 1e-9);
    EXPECT_LE(t.starboard_n, model.max_thrust_n() + 1e-9);
  }
  // Full ahead request beyond the limits: both propellers at maximum.
  const HullControl full = model.saturate(HullControl(1000.0, 0.0));
  EXPECT_NEAR(full(0), 2.0 * model.max_thrust_n(), 1e-9);
  EXPECT_NEAR(full(1), 0.0, 1e-9);
  // Largest yaw moment: port full ahead, starboard full astern (reference 73.6 N m).
  const HullControl spin = model.saturate(HullControl(0.0, 500.0));
  EXPECT_NEAR(spin(1), (model.max_thrust_n() - model.min_thrust_n()) * p.lever_arm_m, 1e-9);
  EXPECT_NEAR(spin(1), 73.6, 0.2);
}

TEST(OtterModel, DefaultsAreConsistentWithFossenFormulas) {
  const OtterParams p;
  const double g = 9.81;
  const double u_max = 6.0 * 0.5144;  // otter.py: 6 knots
  EXPECT_EQ(p.mass_matrix, p.mass_matrix.transpose());
  EXPECT_DOUBLE_EQ(p.mass_matrix(0, 0), p.m_total_kg + p.added_mass_x_udot_kg);
  EXPECT_DOUBLE_EQ(p.mass_matrix(1, 1), p.m_total_kg + p.added_mass_y_vdot_kg);
  EXPECT_NEAR(p.mass_matrix(1, 2), p.m_total_kg * p.x_g_m, 0.01);
  EXPECT_NEAR(p.linear_damping(0), 24.4 * g / u_max, 0.01);
  EXPECT_DOUBLE_EQ(p.linear_damping(1), p.mass_matrix(1, 1));  // T_sway = 1 s
  EXPECT_DOUBLE_EQ(p.linear_damping(2), p.mass_matrix(2, 2));  // T_yaw = 1 s
  EXPECT_NEAR(p.yaw_damping_quadratic_nms2, 10.0 * p.linear_damping(2), 0.1);
  EXPECT_NEAR(p.n_max_radps, std::sqrt(0.5 * 24.4 * g / p.k_pos_n_per_radps2), 0.01);
  EXPECT_NEAR(p.n_min_radps, -std::sqrt(0.5 * 13.6 * g / p.k_neg_n_per_radps2), 0.01);
  EXPECT_NEAR(p.mass_matrix(0, 0) / p.linear_damping(0), 1.10, 0.005);  // surge time constant
}

void expect_params_equal(const OtterParams& a, const OtterParams& b) {
  EXPECT_EQ(a.mass_matrix, b.mass_matrix);
  EXPECT_EQ(a.m_total_kg, b.m_total_kg);
  EXPECT_EQ(a.x_g_m, b.x_g_m);
  EXPECT_EQ(a.added_mass_x_udot_kg, b.added_mass_x_udot_kg);
  EXPECT_EQ(a.added_mass_y_vdot_kg, b.added_mass_y_vdot_kg);
  EXPECT_EQ(a.linear_damping, b.linear_damping);
  EXPECT_EQ(a.yaw_damping_quadratic_nms2, b.yaw_damping_quadratic_nms2);
  EXPECT_EQ(a.crossflow_model, b.crossflow_model);
  EXPECT_EQ(a.crossflow_sway_ns2pm2, b.crossflow_sway_ns2pm2);
  EXPECT_EQ(a.crossflow_yaw_nms2, b.crossflow_yaw_nms2);
  EXPECT_EQ(a.crossflow_length_m, b.crossflow_length_m);
  EXPECT_EQ(a.crossflow_intervals, b.crossflow_intervals);
  EXPECT_EQ(a.k_pos_n_per_radps2, b.k_pos_n_per_radps2);
  EXPECT_EQ(a.k_neg_n_per_radps2, b.k_neg_n_per_radps2);
  EXPECT_EQ(a.n_min_radps, b.n_min_radps);
  EXPECT_EQ(a.n_max_radps, b.n_max_radps);
  EXPECT_EQ(a.lever_arm_m, b.lever_arm_m);
  EXPECT_EQ(a.propeller_time_constant_s, b.propeller_time_constant_s);
}

TEST(OtterModel, ShippedConfigEqualsDefaults) {
  expect_params_equal(load_otter_params(shipped_config_path()), OtterParams{});
}

TEST(OtterModel, ShippedConfigSetsEveryKey) {
  // Each value in the shipped file really reaches the struct: change each one
  // in the text and see the loaded value change.
  const std::string text = read_text(shipped_config_path());
  const std::string path = write_temp_yaml(
      replaced(replaced(replaced(text, "total_kg: 80.0", "total_kg: 81.0"), "lever_arm_m: 0.395", "lever_arm_m: 0.4"),
               "42.651]\n", "42.7]\n"));
  const OtterParams p = load_otter_params(path);
  std::filesystem::remove(path);
  EXPECT_EQ(p.m_total_kg, 81.0);
  EXPECT_EQ(p.lever_arm_m, 0.4);
  EXPECT_EQ(p.mass_matrix(2, 2), 42.7);
  EXPECT_EQ(p.mass_matrix(1, 2), 12.25);
}

TEST(OtterModel, PartialConfigKeepsDefaults) {
  const std::string path =
      write_temp_yaml("propellers:\n  n_max_radps: 90.0\ndamping:\n  crossflow:\n    model: separable\n");
  const OtterParams p = load_otter_params(path);
  std::filesystem::remove(path);
  OtterParams expected;
  expected.n_max_radps = 90.0;
  expected.crossflow_model = OtterParams::CrossFlowModel::kSeparable;
  expect_params_equal(p, expected);
}

TEST(OtterModel, UnknownKeyIsRejectedByName) {
  const std::string text = read_text(shipped_config_path());
  const std::string nested = load_error(text + "  lever_arm: 0.3\n");  // inside propellers
  EXPECT_NE(nested.find("'propellers.lever_arm'"), std::string::npos) << nested;
  const std::string top = load_error(text + "dampnig:\n  linear: [1.0, 2.0, 3.0]\n");
  EXPECT_NE(top.find("'dampnig'"), std::string::npos) << top;
}

TEST(OtterModel, BadValuesAreRejectedByName) {
  const std::string text = read_text(shipped_config_path());
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"total_kg: 80.0", "total_kg: -80.0", "'mass.total_kg'"},
      {"12.25, 42.651]", "12.0, 42.651]", "'mass.matrix'"},       // not symmetric
      {"42.651]\n", "-42.651]\n", "'mass.matrix'"},               // not positive definite
      {"0.0,  12.25, 42.651]", "0.0,  12.25]", "'mass.matrix'"},  // 8 numbers
      {"linear: [77.554", "linear: [-77.554", "'damping.linear'"},
      {"yaw_nms2: 60.8", "yaw_nms2: -60.8", "'damping.crossflow.yaw_nms2'"},
      {"model: strip", "model: strips", "'damping.crossflow.model'"},
      {"intervals: 20", "intervals: 0", "'damping.crossflow.intervals'"},
      {"intervals: 20", "intervals: 2.5", "'damping.crossflow.intervals'"},
      {"n_min_radps: -101.74", "n_min_radps: 101.74", "'propellers.n_min_radps'"},
      {"n_max_radps: 103.93", "n_max_radps: -103.93", "'propellers.n_max_radps'"},
      {"k_neg_n_per_radps2: 0.006445", "k_neg_n_per_radps2: 0", "'propellers.k_neg_n_per_radps2'"},
      {"lever_arm_m: 0.395", "lever_arm_m: wide", "'propellers.lever_arm_m'"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(replaced(text, c.from, c.to));
    EXPECT_NE(message.find(c.key), std::string::npos) << c.to << " -> '" << message << "'";
  }
  EXPECT_THROW(load_otter_params(std::string(TANDEM_SOURCE_DIR) + "/config/vessel/none.yaml"), ConfigError);
}

TEST(OtterModel, RejectsMassMatrixThatIsNotPositiveDefinite) {
  OtterParams p;
  p.mass_matrix(2, 2) = -1.0;
  EXPECT_THROW(OtterModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace tandem::core
