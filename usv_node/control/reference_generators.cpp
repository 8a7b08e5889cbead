#include "usv_node/control/reference_generators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "usv_node/planning/hull_turning.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

namespace {
constexpr double kMaxSideslipRad = 0.5;  // search bound of SteadyStateSolver
constexpr int kBisections = 60;
constexpr int kSubsteps = 20;  // integration of the path per sample
}  // namespace

Trajectory make_curvature_trajectory(const core::OtterModel& model, const ReferenceShape& shape,
                                     const std::function<double(double)>& curvature_1pm) {
  if (!(shape.speed_mps > 0.0) || !(shape.dt_s > 0.0) || !(shape.duration_s > 0.0))
    throw std::invalid_argument("make_curvature_trajectory: speed, dt and duration must be positive");
  const SteadyStateSolver solver(model, kMaxSideslipRad, kBisections);
  const auto n = static_cast<std::size_t>(std::lround(shape.duration_s / shape.dt_s)) + 1;
  Trajectory traj(n);
  double x = shape.start_x_m, y = shape.start_y_m, course = shape.start_course_rad, s = 0.0;
  const double ds = shape.speed_mps * shape.dt_s / kSubsteps;
  for (std::size_t k = 0; k < n; ++k) {
    TrajectoryPoint& p = traj[k];
    p.t_s = static_cast<double>(k) * shape.dt_s;
    p.s_m = s;
    p.x_m = x;
    p.y_m = y;
    const SteadyMotion m = solver.solve(shape.speed_mps, curvature_1pm(s), Direction::kForward);
    const double beta = m.sideslip_rad();
    p.psi_rad = course - beta;
    p.u_mps = shape.speed_mps * std::cos(beta);
    p.v_mps = shape.speed_mps * std::sin(beta);
    const core::HullControl tau = model.saturate(core::HullControl(m.tau_u_n, m.tau_r_nm));
    p.tau_u_n = tau(0);
    p.tau_r_nm = tau(1);
    for (int j = 0; j < kSubsteps; ++j) {  // midpoint rule in the arc length
      const double c_mid = course + 0.5 * ds * curvature_1pm(s);
      x += ds * std::cos(c_mid);
      y += ds * std::sin(c_mid);
      course += ds * curvature_1pm(s + 0.5 * ds);
      s += ds;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, n - 1);
    traj[k].r_radps = (traj[b].psi_rad - traj[a].psi_rad) / (traj[b].t_s - traj[a].t_s);
  }
  return traj;
}

Trajectory make_straight_reference(const core::OtterModel& model, const ReferenceShape& shape) {
  return make_curvature_trajectory(model, shape, [](double) { return 0.0; });
}

Trajectory make_circle_reference(const core::OtterModel& model, const ReferenceShape& shape, double radius_m) {
  const double c = 1.0 / radius_m;
  return make_curvature_trajectory(model, shape, [c](double) { return c; });
}

Trajectory make_figure_eight_reference(const core::OtterModel& model, const ReferenceShape& shape, double radius_m,
                                       double ramp_length_m) {
  const double c = 1.0 / radius_m;
  const double loop = 2.0 * kPi * radius_m;
  const double ramp = ramp_length_m;
  // Period 2 loops; +c on the first, -c on the second, a linear ramp of
  // length `ramp` centred on each switch (same heading change as the sharp switch).
  return make_curvature_trajectory(model, shape, [c, loop, ramp](double s) {
    const double p = std::fmod(s, 2.0 * loop);
    auto ramp_at = [&](double centre, double from, double to) {
      const double w = std::clamp((p - (centre - 0.5 * ramp)) / ramp, 0.0, 1.0);
      return from + w * (to - from);
    };
    if (p < 0.5 * loop) return ramp > 0.0 && p < 0.5 * ramp ? ramp_at(0.0, -c, c) : c;
    if (p < 1.5 * loop) return ramp > 0.0 ? ramp_at(loop, c, -c) : (p < loop ? c : -c);
    return ramp > 0.0 ? ramp_at(2.0 * loop, -c, c) : -c;
  });
}

Trajectory make_corner_reference(const core::OtterModel& model, const ReferenceShape& shape, double corner_after_s,
                                 double corner_rad) {
  Trajectory traj = make_straight_reference(model, shape);
  const TrajectoryPoint* corner = nullptr;
  for (TrajectoryPoint& p : traj) {
    if (p.t_s < corner_after_s) continue;
    if (!corner) corner = &p;
    const double d = shape.speed_mps * (p.t_s - corner->t_s);
    const double c0 = shape.start_course_rad;
    p.x_m = corner->x_m + d * std::cos(c0 + corner_rad);
    p.y_m = corner->y_m + d * std::sin(c0 + corner_rad);
    p.psi_rad = c0 + corner_rad;
  }
  return traj;
}

}  // namespace tandem::usv
