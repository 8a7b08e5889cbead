// 3-DOF (surge, sway, yaw) hull model of the Maritime Robotics Otter USV.
//
// The model is Fossen's first-principles Otter (Marine Systems Simulator
// VESSELS/models/otter.m and PythonVehicleSimulator vehicles/otter.py, 2024)
// reduced to the horizontal plane, at payload mp = 25 kg. Every number, its
// source and the reference table the tests check: docs/hull_model.md (the
// "reference" in the comments below).
//
// Frames: NED-style plane (x north, y east, psi from x towards y), body x
// forward, y starboard. State X = [x, y, psi, u, v, r] (m, m, rad, m/s, m/s,
// rad/s); (u, v, r) are velocities over ground in the body frame. Control
// tau = (tau_u surge force N, tau_r yaw moment N m). psi is never wrapped.
//
// Equation of motion (Fossen 2021, Ch. 10; otter.py), with nu_r = nu - nu_c
// and nu_c = (u_c, v_c, 0) the current in the body frame:
//   M_RB nu' + M_A nu_r' + C_RB(nu) nu + C_A(nu_r) nu_r + D nu_r + d_nl(nu_r) = tau
// For an irrotational current that is constant in the earth frame this is the
// same as otter.py's form, which is what derivative() evaluates:
//   nu' = d(nu_c)/dt + M^-1 (tau - C_RB(nu) nu_r - C_A(nu_r) nu_r - D nu_r - d_nl(nu_r)),
//   d(nu_c)/dt = (r v_c, -r u_c, 0),
// because C_RB here depends on r only (linear-velocity-independent
// parametrisation), so M_RB d(nu_c)/dt + C_RB(nu) nu_c = 0.
//
// The step functions use Eigen fixed-size types only and allocate nothing:
// they are meant to run inside an NMPC loop.
#pragma once

#include <Eigen/Core>
#include <string>

namespace tandem::core {

class ConfigReader;  // shared/core/config_reader.hpp

// Every coefficient of the model. Defaults: docs/hull_model.md, "Parameters"
// ("derived" = computed from the formulas of otter.m / otter.py).
// The file config/vessel/otter.yaml holds the same values; see
// read_otter_params() for its layout.
struct OtterParams {
  // --- mass (yaml section "mass") -----------------------------------------
  // 3-DOF mass matrix M = M_RB + M_A about the CO, rows/cols (u, v, r):
  // [kg, kg, kg m; kg, kg, kg m; kg m, kg m, kg m^2]. Reference "3-DOF
  // matrices at mp = 25 kg": M11 = m_total + X_udot, M22 = m_total + Y_vdot,
  // M23 = M32 = m_total * x_g (= 12.25), M33 = I_z + N_rdot.
  Eigen::Matrix3d mass_matrix = (Eigen::Matrix3d() << 85.5, 0.0, 0.0,  //
                                 0.0, 162.5, 12.25,                    //
                                 0.0, 12.25, 42.651)
                                    .finished();
  // Hull 55 kg + payload mp 25 kg (reference "Physical parameters").
  double m_total_kg = 80.0;
  // CG ahead of the CO: (55 * 0.2 + 25 * 0.05) / 80 (reference, otter.py rg).
  double x_g_m = 0.1531;
  // Added-mass magnitudes |X_udot| = 0.1 m_hull, |Y_vdot| = 1.5 m_hull (otter.py),
  // used in the added-mass Coriolis term C_A (reference "added mass").
  double added_mass_x_udot_kg = 5.5;
  double added_mass_y_vdot_kg = 82.5;

  // --- damping (yaml section "damping") -----------------------------------
  // Linear damping D = diag(d_u N s/m, d_v N s/m, d_r N m s) (reference):
  // d_u = 24.4 g / U_max (U_max = 6 kn = 3.086 m/s), d_v = M22 / T_sway,
  // d_r = M33 / T_yaw (T_sway = T_yaw = 1 s).
  Eigen::Vector3d linear_damping = Eigen::Vector3d(77.554, 162.5, 42.651);
  // Nonlinear yaw damping N += -k |r| r, k = 10 * d_r [N m s^2] (otter.py).
  double yaw_damping_quadratic_nms2 = 426.5;
  // Cross-flow drag (yaml section "damping.crossflow").
  //   kStrip: otter.py crossFlowDrag(), strip theory over the hull length with
  //     stations x_i = -L/2 + i L/n, i = 0..n, each adding
  //     Y_i = -c |a_i| a_i, N_i = x_i Y_i, a_i = v_r + x_i r, c = c_v / (n + 1).
  //     The default: it reproduces the reference's steady-turn table.
  //   kSeparable: the reference's approximation "cross-flow drag (approx)",
  //     Y = -c_v |v_r| v_r, N = -c_r |r| r; drops the v-r coupling, which makes
  //     steady turns about 5-12 % tighter than the table.
  // For a pure sway (r = 0) both give Y = -c_v |v_r| v_r; for a pure yaw the
  // strip sum gives N = -60.79 |r| r at the defaults, i.e. the reference's c_r.
  enum class CrossFlowModel { kStrip, kSeparable };
  CrossFlowModel crossflow_model = CrossFlowModel::kStrip;
  double crossflow_sway_ns2pm2 = 211.0;  // c_v [N s^2/m^2] (reference)
  double crossflow_yaw_nms2 = 60.8;      // c_r [N m s^2] (reference), kSeparable only
  double crossflow_length_m = 2.0;       // L, hull length (reference), kStrip only
  int crossflow_intervals = 20;          // n, otter.py crossFlowDrag uses 20, kStrip only

  // --- propellers (yaml section "propellers") -----------------------------
  // Thrust per propeller T = k n|n|, k_pos forward, k_neg reverse
  // [N/(rad/s)^2] (reference, otter.py).
  double k_pos_n_per_radps2 = 0.01108;
  double k_neg_n_per_radps2 = 0.006445;
  // Propeller speed limits [rad/s]; reference "n range" -101.7 .. +103.9
  // (derived), here to two decimals: n_max = sqrt(0.5 * 24.4 g / k_pos),
  // n_min = -sqrt(0.5 * 13.6 g / k_neg) (otter.py), i.e. +119.7 N / -66.7 N.
  double n_min_radps = -101.74;
  double n_max_radps = 103.93;
  // Lever arm of each propeller: centre line to pontoon, y_pont (reference).
  double lever_arm_m = 0.395;
  // First-order propeller speed time constant T_n (reference). Not used by the
  // 6-state hull model (propeller speed is not one of its states); kept for
  // simulators that model the propeller lag.
  double propeller_time_constant_s = 0.1;
};

// Reads the keys of one YAML mapping (sections mass, damping, propellers, see
// config/vessel/otter.yaml) into `params`; absent keys keep their value.
// Validates (positive where physical, M symmetric positive definite,
// n_min < 0 < n_max, ...) and throws ConfigError naming the key otherwise.
void read_otter_params(ConfigReader& reader, OtterParams& params);

// from_file + read_otter_params + finish(): an unknown key is a ConfigError.
OtterParams load_otter_params(const std::string& yaml_path);

using HullState = Eigen::Matrix<double, 6, 1>;  // [x, y, psi, u, v, r]
using HullControl = Eigen::Vector2d;            // [tau_u N, tau_r N m]
using HullStateJacobian = Eigen::Matrix<double, 6, 6>;
using HullControlJacobian = Eigen::Matrix<double, 6, 2>;

struct PropellerThrusts {
  double port_n;       // T1, left propeller
  double starboard_n;  // T2, right propeller
};

class OtterModel {
 public:
  // Throws std::invalid_argument when the mass matrix is not positive definite
  // or the lever arm, thrust coefficients, cross-flow length or interval count
  // are not positive.
  explicit OtterModel(const OtterParams& params = OtterParams{});

  // Continuous dynamics X' = f(X, tau, current); current_world_mps is the
  // (north, east) ocean current, constant in the earth frame. Position rates
  // are over ground.
  HullState derivative(const HullState& x, const HullControl& tau,
                       const Eigen::Vector2d& current_world_mps = Eigen::Vector2d::Zero()) const;

  // Analytic Jacobians of derivative(): A = df/dX (6x6), B = df/dtau (6x2).
  void derivative_jacobians(const HullState& x, const HullControl& tau, const Eigen::Vector2d& current_world_mps,
                            HullStateJacobian& A, HullControlJacobian& B) const;

  // One classical RK4 step of length dt_s, tau held constant.
  HullState step(const HullState& x, const HullControl& tau, double dt_s,
                 const Eigen::Vector2d& current_world_mps = Eigen::Vector2d::Zero()) const;

  // The simulator's step: step() plus an external generalised force in the
  // body frame (surge N, sway N, yaw N m), e.g. wind and waves, held over dt.
  HullState step(const HullState& x, const HullControl& tau, double dt_s, const Eigen::Vector2d& current_world_mps,
                 const Eigen::Vector3d& external_force_body) const;

  // The same step, plus the exact Jacobians of the discrete RK4 map
  // (chain rule through the four stages).
  HullState step_with_jacobians(const HullState& x, const HullControl& tau, double dt_s,
                                const Eigen::Vector2d& current_world_mps, HullStateJacobian& A_d,
                                HullControlJacobian& B_d) const;

  // Thrust allocation: tau_u = T_port + T_stbd, tau_r = (T_port - T_stbd) * l.
  // T_port > T_stbd turns the bow to starboard (psi increasing).
  HullControl tau_from_thrusts(const PropellerThrusts& t) const;
  PropellerThrusts thrusts_from_tau(const HullControl& tau) const;

  // T = k_pos n|n| for n > 0, k_neg n|n| otherwise. No saturation of n.
  double thrust_from_propeller_speed(double n_radps) const;
  // Inverse of thrust_from_propeller_speed(). No saturation.
  double propeller_speed_from_thrust(double thrust_n) const;

  // Thrust of one propeller at n_max (> 0) and at n_min (< 0).
  double max_thrust_n() const;
  double min_thrust_n() const;

  // Clamps each propeller thrust of thrusts_from_tau(tau) into
  // [min_thrust_n, max_thrust_n] and maps back to tau.
  HullControl saturate(const HullControl& tau) const;

  const OtterParams& params() const { return params_; }

 private:
  // f(X, tau, current, external force); fills A, B when both are non-null.
  HullState evaluate(const HullState& x, const HullControl& tau, const Eigen::Vector2d& current_world_mps,
                     HullStateJacobian* A, HullControlJacobian* B,
                     const Eigen::Vector3d& external_force_body = Eigen::Vector3d::Zero()) const;

  OtterParams params_;
  Eigen::Matrix3d mass_inverse_;
};

}  // namespace tandem::core
