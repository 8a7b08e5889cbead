#include "shared/core/otter_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "shared/core/config_reader.hpp"

namespace tandem::core {

namespace {

const char* const kStripName = "strip";
const char* const kSeparableName = "separable";

bool positive_definite(const Eigen::Matrix3d& m) {
  const Eigen::LLT<Eigen::Matrix3d> llt(m);
  return llt.info() == Eigen::Success;
}

Check<double> negative() {
  return {[](const double& v) { return v < 0.0; }, "a negative number"};
}

// Any finite number (ConfigReader rejects non-finite values itself).
Check<double> any_number() {
  return {[](const double&) { return true; }, "a number"};
}

Check<std::vector<double>> list_of(std::size_t size, std::string expected) {
  return {[size](const std::vector<double>& v) { return v.size() == size; }, std::move(expected)};
}

void read_mass(ConfigReader& mass, OtterParams& p) {
  // "matrix": 9 numbers, row-major.
  constexpr int n = 3;
  std::vector<double> rows;
  rows.reserve(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) rows.push_back(p.mass_matrix(i, j));
  }
  mass.read("matrix", rows, list_of(n * n, "a list of 9 numbers (the 3x3 mass matrix, row-major)"));
  Eigen::Matrix3d m;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m(i, j) = rows[static_cast<std::size_t>(i * n + j)];
  }
  if (m != m.transpose()) {
    mass.fail("matrix", "a symmetric matrix (M12 = M21, M13 = M31, M23 = M32)");
  }
  if (!positive_definite(m)) {
    mass.fail("matrix", "a positive definite matrix");
  }
  p.mass_matrix = m;

  mass.read("total_kg", p.m_total_kg, positive<double>());
  mass.read("x_g_m", p.x_g_m, any_number());
  mass.read("added_x_udot_kg", p.added_mass_x_udot_kg, non_negative<double>());
  mass.read("added_y_vdot_kg", p.added_mass_y_vdot_kg, non_negative<double>());
}

void read_damping(ConfigReader& damping, OtterParams& p) {
  std::vector<double> linear(p.linear_damping.data(), p.linear_damping.data() + 3);
  const Check<std::vector<double>> three_positive{
      [](const std::vector<double>& v) {
        return v.size() == 3 && std::all_of(v.begin(), v.end(), [](double d) { return d > 0.0; });
      },
      "a list of 3 positive numbers (N s/m, N s/m, N m s)"};
  damping.read("linear", linear, three_positive);
  p.linear_damping = Eigen::Vector3d(linear[0], linear[1], linear[2]);

  damping.read("yaw_quadratic_nms2", p.yaw_damping_quadratic_nms2, non_negative<double>());

  ConfigReader crossflow = damping.section("crossflow");
  std::string model = p.crossflow_model == OtterParams::CrossFlowModel::kStrip ? kStripName : kSeparableName;
  crossflow.read("model", model, one_of({kStripName, kSeparableName}));
  p.crossflow_model =
      model == kStripName ? OtterParams::CrossFlowModel::kStrip : OtterParams::CrossFlowModel::kSeparable;
  crossflow.read("sway_ns2pm2", p.crossflow_sway_ns2pm2, non_negative<double>());
  crossflow.read("yaw_nms2", p.crossflow_yaw_nms2, non_negative<double>());
  crossflow.read("length_m", p.crossflow_length_m, positive<double>());
  crossflow.read("intervals", p.crossflow_intervals, positive<int>());
}

void read_propellers(ConfigReader& prop, OtterParams& p) {
  prop.read("k_pos_n_per_radps2", p.k_pos_n_per_radps2, positive<double>());
  prop.read("k_neg_n_per_radps2", p.k_neg_n_per_radps2, positive<double>());
  prop.read("n_min_radps", p.n_min_radps, negative());
  prop.read("n_max_radps", p.n_max_radps, positive<double>());
  prop.read("lever_arm_m", p.lever_arm_m, positive<double>());
  prop.read("time_constant_s", p.propeller_time_constant_s, positive<double>());
}

}  // namespace

void read_otter_params(ConfigReader& reader, OtterParams& params) {
  OtterParams p = params;  // `params` is left alone when a value is rejected
  ConfigReader mass = reader.section("mass");
  read_mass(mass, p);
  ConfigReader damping = reader.section("damping");
  read_damping(damping, p);
  ConfigReader propellers = reader.section("propellers");
  read_propellers(propellers, p);
  params = p;
}

OtterParams load_otter_params(const std::string& yaml_path) {
  ConfigReader reader = ConfigReader::from_file(yaml_path);
  OtterParams params;
  read_otter_params(reader, params);
  reader.finish();
  return params;
}

OtterModel::OtterModel(const OtterParams& params) : params_(params) {
  if (!positive_definite(params_.mass_matrix)) {
    throw std::invalid_argument("OtterModel: the mass matrix is not positive definite");
  }
  if (!(params_.lever_arm_m > 0.0) || !(params_.k_pos_n_per_radps2 > 0.0) || !(params_.k_neg_n_per_radps2 > 0.0) ||
      !(params_.crossflow_length_m > 0.0) || params_.crossflow_intervals < 1) {
    throw std::invalid_argument(
        "OtterModel: lever arm, propeller thrust coefficients, cross-flow length and "
        "interval count must be positive");
  }
  mass_inverse_ = params_.mass_matrix.inverse();
}

HullState OtterModel::evaluate(const HullState& x, const HullControl& tau, const Eigen::Vector2d& current_world_mps,
                               HullStateJacobian* A, HullControlJacobian* B,
                               const Eigen::Vector3d& external_force_body) const {
  const OtterParams& p = params_;
  const double psi = x(2);
  const double u = x(3);
  const double v = x(4);
  const double r = x(5);
  const double cos_psi = std::cos(psi);
  const double sin_psi = std::sin(psi);

  // Current in the body frame, nu_c = R(psi)^T v_c, and nu_r = nu - nu_c.
  const double u_c = cos_psi * current_world_mps(0) + sin_psi * current_world_mps(1);
  const double v_c = -sin_psi * current_world_mps(0) + cos_psi * current_world_mps(1);
  const double u_r = u - u_c;
  const double v_r = v - v_c;

  const double m = p.m_total_kg;
  const double x_g = p.x_g_m;
  const double x_a = p.added_mass_x_udot_kg;
  const double y_a = p.added_mass_y_vdot_kg;
  const double munk = y_a - x_a;  // Munk moment coefficient (77.0 at the defaults)
  const double d_u = p.linear_damping(0);
  const double d_v = p.linear_damping(1);
  const double d_r = p.linear_damping(2);
  const double k_r = p.yaw_damping_quadratic_nms2;
  const bool jacobians = A != nullptr && B != nullptr;

  // Cross-flow drag (Y_cf, N_cf) and its partial derivatives wrt v_r and r.
  double y_cf = 0.0, n_cf = 0.0;
  double y_cf_v = 0.0, y_cf_r = 0.0, n_cf_r = 0.0;  // N_cf_v = Y_cf_r for both models
  if (p.crossflow_model == OtterParams::CrossFlowModel::kStrip) {
    const int n = p.crossflow_intervals;
    const double dx_m = p.crossflow_length_m / n;
    const double x_aft_m = -0.5 * p.crossflow_length_m;
    const double c = p.crossflow_sway_ns2pm2 / (n + 1);
    for (int i = 0; i <= n; ++i) {
      const double x_i = x_aft_m + i * dx_m;
      const double a = v_r + x_i * r;  // cross-flow velocity at the station
      const double y_i = -c * std::abs(a) * a;
      y_cf += y_i;
      n_cf += x_i * y_i;
      if (jacobians) {
        const double dy_da = -2.0 * c * std::abs(a);
        y_cf_v += dy_da;
        y_cf_r += dy_da * x_i;
        n_cf_r += dy_da * x_i * x_i;
      }
    }
  } else {
    y_cf = -p.crossflow_sway_ns2pm2 * std::abs(v_r) * v_r;
    n_cf = -p.crossflow_yaw_nms2 * std::abs(r) * r;
    y_cf_v = -2.0 * p.crossflow_sway_ns2pm2 * std::abs(v_r);
    n_cf_r = -2.0 * p.crossflow_yaw_nms2 * std::abs(r);
  }

  // tau - C_RB(nu) nu_r - C_A(nu_r) nu_r - D nu_r - d_nl(nu_r), with
  //   C_RB nu_r = [-m (v_r + x_g r) r, m u_r r, m x_g u_r r]   (reference)
  //   C_A  nu_r = [-Y_a v_r r, X_a u_r r, (Y_a - X_a) u_r v_r]  (reference, Munk kept)
  //   d_nl      = [0, -Y_cf, k_r |r| r - N_cf]                  (otter.py)
  const Eigen::Vector3d force(tau(0) + m * (v_r + x_g * r) * r + y_a * v_r * r - d_u * u_r,
                              -(m + x_a) * u_r * r - d_v * v_r + y_cf,
                              tau(1) - m * x_g * u_r * r - munk * u_r * v_r - d_r * r - k_r * std::abs(r) * r + n_cf);
  const Eigen::Vector3d total_force = force + external_force_body;

  // d(nu_c)/dt for a current constant in the earth frame (otter.py Dnu_c).
  const Eigen::Vector3d nu_c_dot(r * v_c, -r * u_c, 0.0);
  const Eigen::Vector3d nu_dot = nu_c_dot + mass_inverse_ * total_force;

  HullState f;
  f(0) = u * cos_psi - v * sin_psi;
  f(1) = u * sin_psi + v * cos_psi;
  f(2) = r;
  f.tail<3>() = nu_dot;

  if (jacobians) {
    // d force / d (u_r, v_r, r)
    Eigen::Matrix3d j;
    j(0, 0) = -d_u;
    j(0, 1) = (m + y_a) * r;
    j(0, 2) = (m + y_a) * v_r + 2.0 * m * x_g * r;
    j(1, 0) = -(m + x_a) * r;
    j(1, 1) = -d_v + y_cf_v;
    j(1, 2) = -(m + x_a) * u_r + y_cf_r;
    j(2, 0) = -m * x_g * r - munk * v_r;
    j(2, 1) = -munk * u_r + y_cf_r;
    j(2, 2) = -m * x_g * u_r - d_r - 2.0 * k_r * std::abs(r) + n_cf_r;
    const Eigen::Matrix3d mj = mass_inverse_ * j;

    A->setZero();
    (*A)(0, 2) = -f(1);
    (*A)(0, 3) = cos_psi;
    (*A)(0, 4) = -sin_psi;
    (*A)(1, 2) = f(0);
    (*A)(1, 3) = sin_psi;
    (*A)(1, 4) = cos_psi;
    (*A)(2, 5) = 1.0;
    A->block<3, 3>(3, 3) = mj;
    // d(nu_c_dot)/dr
    (*A)(3, 5) += v_c;
    (*A)(4, 5) -= u_c;
    // psi enters through nu_c: d(u_r, v_r)/dpsi = (-v_c, u_c),
    // d(nu_c_dot)/dpsi = (-r u_c, -r v_c, 0).
    A->block<3, 1>(3, 2) = -v_c * mj.col(0) + u_c * mj.col(1) + Eigen::Vector3d(-r * u_c, -r * v_c, 0.0);

    B->setZero();
    B->block<3, 1>(3, 0) = mass_inverse_.col(0);  // tau_u acts on the surge row
    B->block<3, 1>(3, 1) = mass_inverse_.col(2);  // tau_r acts on the yaw row
  }
  return f;
}

HullState OtterModel::derivative(const HullState& x, const HullControl& tau,
                                 const Eigen::Vector2d& current_world_mps) const {
  return evaluate(x, tau, current_world_mps, nullptr, nullptr);
}

void OtterModel::derivative_jacobians(const HullState& x, const HullControl& tau,
                                      const Eigen::Vector2d& current_world_mps, HullStateJacobian& A,
                                      HullControlJacobian& B) const {
  evaluate(x, tau, current_world_mps, &A, &B);
}

HullState OtterModel::step(const HullState& x, const HullControl& tau, double dt_s,
                           const Eigen::Vector2d& current_world_mps) const {
  const double h = dt_s;
  const HullState k1 = derivative(x, tau, current_world_mps);
  const HullState k2 = derivative(x + 0.5 * h * k1, tau, current_world_mps);
  const HullState k3 = derivative(x + 0.5 * h * k2, tau, current_world_mps);
  const HullState k4 = derivative(x + h * k3, tau, current_world_mps);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

HullState OtterModel::step(const HullState& x, const HullControl& tau, double dt_s,
                           const Eigen::Vector2d& current_world_mps, const Eigen::Vector3d& external_force_body) const {
  const double h = dt_s;
  const auto f = [&](const HullState& s) {
    return evaluate(s, tau, current_world_mps, nullptr, nullptr, external_force_body);
  };
  const HullState k1 = f(x);
  const HullState k2 = f(x + 0.5 * h * k1);
  const HullState k3 = f(x + 0.5 * h * k2);
  const HullState k4 = f(x + h * k3);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

HullState OtterModel::step_with_jacobians(const HullState& x, const HullControl& tau, double dt_s,
                                          const Eigen::Vector2d& current_world_mps, HullStateJacobian& A_d,
                                          HullControlJacobian& B_d) const {
  const double h = dt_s;
  const HullStateJacobian identity = HullStateJacobian::Identity();
  HullStateJacobian a;
  HullControlJacobian b;

  // Stage i: k_i = f(x + c_i h k_{i-1}); dk_i/dX = A_i (I + c_i h dk_{i-1}/dX),
  // dk_i/dtau = A_i c_i h dk_{i-1}/dtau + B_i.
  const HullState k1 = evaluate(x, tau, current_world_mps, &a, &b);
  const HullStateJacobian k1_x = a;
  const HullControlJacobian k1_u = b;

  const HullState k2 = evaluate(x + 0.5 * h * k1, tau, current_world_mps, &a, &b);
  const HullStateJacobian k2_x = a * (identity + 0.5 * h * k1_x);
  const HullControlJacobian k2_u = 0.5 * h * a * k1_u + b;

  const HullState k3 = evaluate(x + 0.5 * h * k2, tau, current_world_mps, &a, &b);
  const HullStateJacobian k3_x = a * (identity + 0.5 * h * k2_x);
  const HullControlJacobian k3_u = 0.5 * h * a * k2_u + b;

  const HullState k4 = evaluate(x + h * k3, tau, current_world_mps, &a, &b);
  const HullStateJacobian k4_x = a * (identity + h * k3_x);
  const HullControlJacobian k4_u = h * a * k3_u + b;

  A_d = identity + (h / 6.0) * (k1_x + 2.0 * k2_x + 2.0 * k3_x + k4_x);
  B_d = (h / 6.0) * (k1_u + 2.0 * k2_u + 2.0 * k3_u + k4_u);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

HullControl OtterModel::tau_from_thrusts(const PropellerThrusts& t) const {
  return HullControl(t.port_n + t.starboard_n, (t.port_n - t.starboard_n) * params_.lever_arm_m);
}

PropellerThrusts OtterModel::thrusts_from_tau(const HullControl& tau) const {
  const double difference_n = tau(1) / params_.lever_arm_m;  // T_port - T_stbd
  return PropellerThrusts{0.5 * (tau(0) + difference_n), 0.5 * (tau(0) - difference_n)};
}

double OtterModel::thrust_from_propeller_speed(double n_radps) const {
  const double k = n_radps > 0.0 ? params_.k_pos_n_per_radps2 : params_.k_neg_n_per_radps2;
  return k * n_radps * std::abs(n_radps);
}

double OtterModel::propeller_speed_from_thrust(double thrust_n) const {
  if (thrust_n > 0.0) return std::sqrt(thrust_n / params_.k_pos_n_per_radps2);
  return -std::sqrt(-thrust_n / params_.k_neg_n_per_radps2);
}

double OtterModel::max_thrust_n() const { return thrust_from_propeller_speed(params_.n_max_radps); }

double OtterModel::min_thrust_n() const { return thrust_from_propeller_speed(params_.n_min_radps); }

HullControl OtterModel::saturate(const HullControl& tau) const {
  const PropellerThrusts t = thrusts_from_tau(tau);
  const double lo = min_thrust_n();
  const double hi = max_thrust_n();
  return tau_from_thrusts(PropellerThrusts{std::clamp(t.port_n, lo, hi), std::clamp(t.starboard_n, lo, hi)});
}

}  // namespace tandem::core
