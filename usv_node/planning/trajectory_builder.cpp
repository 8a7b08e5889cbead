#include "usv_node/planning/trajectory_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tandem::usv {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Heading rates closer than this are the same table row.
constexpr double kRateMatchTolerance = 1e-12;
// Below this speed the hull counts as stopped (no sideslip, no time step).
constexpr double kStoppedSpeedMps = 1e-9;

// One point of the speed profile.
struct ProfileNode {
  double s_m;
  std::size_t segment;
  double local_s_m;
  double limit_mps;
  double speed_mps;
};

SteadyMotion lerp(const SteadyMotion& a, const SteadyMotion& b, double f) {
  SteadyMotion m;
  m.surge_mps = a.surge_mps + f * (b.surge_mps - a.surge_mps);
  m.sway_mps = a.sway_mps + f * (b.sway_mps - a.sway_mps);
  m.yaw_rate_radps = a.yaw_rate_radps + f * (b.yaw_rate_radps - a.yaw_rate_radps);
  m.tau_u_n = a.tau_u_n + f * (b.tau_u_n - a.tau_u_n);
  m.tau_r_nm = a.tau_r_nm + f * (b.tau_r_nm - a.tau_r_nm);
  return m;
}
}  // namespace

TrajectoryBuilder::TrajectoryBuilder(const core::OtterModel& model, const PlannerConfig& config,
                                     const SteadyMotion& design_turn, const std::vector<double>& heading_rates)
    : model_(model),
      config_(config.trajectory),
      solver_(model, config.trajectory.max_sideslip_rad, config.trajectory.solver_iterations) {
  const core::OtterParams& p = model.params();
  const double m11 = p.mass_matrix(0, 0);
  sway_time_constant_s_ = p.mass_matrix(1, 1) / p.linear_damping(1);
  const double hold_n = solver_.solve(config.planning_speed_mps, 0.0, Direction::kForward).tau_u_n;
  limits_.ahead_speed_mps = config.planning_speed_mps;
  limits_.astern_speed_mps = config.trajectory.reverse_speed_mps;
  limits_.max_acceleration_mps2 = config.trajectory.acceleration_fraction * (2.0 * model.max_thrust_n() - hold_n) / m11;
  limits_.max_deceleration_mps2 = config.trajectory.deceleration_fraction * (-2.0 * model.min_thrust_n()) / m11;
  limits_.max_yaw_rate_radps = std::abs(design_turn.yaw_rate_radps);
  if (!(limits_.max_acceleration_mps2 > 0.0) || !(limits_.max_yaw_rate_radps > 0.0)) {
    throw std::invalid_argument("TrajectoryBuilder: the hull cannot accelerate or turn at the planning speed");
  }

  table_top_speed_mps_ = std::max(limits_.ahead_speed_mps, limits_.astern_speed_mps);
  const double step = config_.table_speed_step_mps;
  const int speeds = static_cast<int>(std::ceil(table_top_speed_mps_ / step)) + 1;
  const bool astern = config.motion_model == MotionModelKind::kReedsShepp || config.lattice.astern;
  for (double rate : heading_rates) {
    for (Direction d : {Direction::kForward, Direction::kReverse}) {
      if (d == Direction::kReverse && !astern) continue;
      std::vector<SteadyMotion>& row = table_[{rate, static_cast<int>(d)}];
      row.resize(static_cast<std::size_t>(speeds));
      for (int i = 1; i < speeds; ++i) {
        try {
          row[static_cast<std::size_t>(i)] = solver_.solve(i * step, rate, d);
        } catch (const std::runtime_error&) {
          row[static_cast<std::size_t>(i)] = row[static_cast<std::size_t>(i - 1)];  // no balance: keep the last
        }
      }
    }
  }
}

SteadyMotion TrajectoryBuilder::steady(double speed_mps, double heading_rate_1pm, Direction direction) const {
  if (speed_mps < kStoppedSpeedMps) return SteadyMotion{};
  for (const auto& [key, row] : table_) {
    if (key.second != static_cast<int>(direction) || std::abs(key.first - heading_rate_1pm) > kRateMatchTolerance) {
      continue;
    }
    const double x = std::min(speed_mps, table_top_speed_mps_) / config_.table_speed_step_mps;
    const std::size_t i = std::min(static_cast<std::size_t>(x), row.size() - 2);
    return lerp(row[i], row[i + 1], std::min(1.0, x - static_cast<double>(i)));
  }
  try {
    return solver_.solve(speed_mps, heading_rate_1pm, direction);
  } catch (const std::runtime_error&) {
    return solver_.solve(speed_mps, 0.0, direction);
  }
}

Trajectory TrajectoryBuilder::build(const Path& path, double start_speed_mps, double max_speed_mps) const {
  Trajectory out;
  if (path.empty()) return out;
  const auto& segments = path.segments();

  // 1. Profile nodes along the arc length, with the speed limit at each.
  // On arcs the course rate stays below the turn-rate limit by the headroom
  // the sideslip needs to build up (see step 5).
  const double course_rate_limit = (1.0 - config_.yaw_rate_headroom) * limits_.max_yaw_rate_radps;
  auto segment_limit = [&](const PathSegment& seg) {
    double top = seg.direction == Direction::kForward ? std::min(limits_.ahead_speed_mps, max_speed_mps)
                                                      : std::min(limits_.astern_speed_mps, max_speed_mps);
    if (seg.speed_mps > 0.0) top = std::min(top, seg.speed_mps);  // a slow manoeuvre's own speed
    const double k = seg.curvature_1pm();
    return k > 0.0 ? std::min(top, course_rate_limit / k) : top;
  };
  std::vector<ProfileNode> nodes;
  double s0 = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const PathSegment& seg = segments[i];
    // At least two steps per segment, so that no stretch runs from rest to rest.
    const int n = std::max(2, static_cast<int>(std::ceil(seg.length_m / config_.profile_step_m)));
    const double limit = segment_limit(seg);
    if (i == 0) nodes.push_back({0.0, 0, 0.0, limit, 0.0});
    for (int k = 1; k <= n; ++k) {
      const double local = seg.length_m * k / n;
      double node_limit = limit;
      if (k == n && i + 1 < segments.size()) {
        node_limit = std::min(limit, segment_limit(segments[i + 1]));
        if (segments[i + 1].direction != seg.direction) node_limit = 0.0;  // stop to change direction
      }
      nodes.push_back({s0 + local, i, local, node_limit, 0.0});
    }
    s0 += seg.length_m;
  }

  // 2. Speeds: start, end, then the acceleration and deceleration passes.
  const std::size_t last = nodes.size() - 1;
  const double start_speed = segments.front().direction == Direction::kForward ? std::max(0.0, start_speed_mps) : 0.0;
  nodes.back().limit_mps = std::min(nodes.back().limit_mps, config_.end_speed_mps);
  const double a_max = limits_.max_acceleration_mps2;
  const double b_max = limits_.max_deceleration_mps2;
  nodes[0].speed_mps = start_speed;
  for (std::size_t i = 1; i <= last; ++i) {
    const double ds = nodes[i].s_m - nodes[i - 1].s_m;
    const double v = nodes[i - 1].speed_mps;
    nodes[i].speed_mps = std::min(nodes[i].limit_mps, std::sqrt(v * v + 2.0 * a_max * ds));
  }
  for (std::size_t i = last; i-- > 0;) {
    const double ds = nodes[i + 1].s_m - nodes[i].s_m;
    const double v = nodes[i + 1].speed_mps;
    nodes[i].speed_mps = std::min(nodes[i].speed_mps, std::sqrt(v * v + 2.0 * b_max * ds));
  }
  nodes[0].speed_mps = start_speed;  // the vessel's speed is what it is

  // 3. Time at each node: constant acceleration between nodes.
  std::vector<double> t(nodes.size(), 0.0);
  for (std::size_t i = 1; i <= last; ++i) {
    const double ds = nodes[i].s_m - nodes[i - 1].s_m;
    const double v_sum = std::max(nodes[i].speed_mps + nodes[i - 1].speed_mps, kStoppedSpeedMps);
    t[i] = t[i - 1] + 2.0 * ds / v_sum;
  }

  // 4. Samples every dt: position and direction of the path, speed, and
  //    the steady sideslip there.
  const double dt = config_.dt_s;
  const double duration = t[last];
  const auto samples = static_cast<std::size_t>(std::ceil(duration / dt - 1e-9)) + 1;
  out.resize(samples);
  std::vector<double> path_heading(samples), speed(samples), target_offset(samples), sign(samples);
  const double m11 = model_.params().mass_matrix(0, 0);
  std::size_t i = 0;  // profile interval [i, i + 1] holding the sample
  for (std::size_t k = 0; k < samples; ++k) {
    const double tk = std::min(k * dt, duration);
    while (i + 1 < last && t[i + 1] <= tk) ++i;
    const ProfileNode& n0 = nodes[i];
    const ProfileNode& n1 = nodes[std::min(i + 1, last)];
    const double ds = n1.s_m - n0.s_m;
    const double accel = ds > 0.0 ? (n1.speed_mps * n1.speed_mps - n0.speed_mps * n0.speed_mps) / (2.0 * ds) : 0.0;
    const double tau = tk - t[i];
    double v = std::max(0.0, n0.speed_mps + accel * tau);
    double s = std::min(n1.s_m, n0.s_m + n0.speed_mps * tau + 0.5 * accel * tau * tau);
    const bool after_end = k * dt >= duration;
    if (after_end) {
      s = n1.s_m;
      v = n1.speed_mps;
    }
    // Between two nodes the path belongs to the later node's segment.
    const PathSegment& seg = segments[n1.segment];
    const Pose2 pose = seg.pose_at(s - (n1.s_m - n1.local_s_m));
    sign[k] = direction_sign(seg.direction);
    speed[k] = v;
    path_heading[k] = pose.psi_rad;
    const SteadyMotion ss = steady(v, seg.heading_rate_1pm, seg.direction);
    target_offset[k] = v < kStoppedSpeedMps ? kInfinity  // no sideslip target at rest: hold
                                            : -wrap_angle(std::atan2(sign[k] * ss.sway_mps, sign[k] * ss.surge_mps));
    TrajectoryPoint& p = out[k];
    p.t_s = k * dt;
    p.s_m = s;
    p.x_m = pose.x_m;
    p.y_m = pose.y_m;
    const double du_dt = after_end ? 0.0 : sign[k] * accel;
    const core::HullControl ff = model_.saturate(core::HullControl(ss.tau_u_n + m11 * du_dt, ss.tau_r_nm));
    p.tau_u_n = ff(0);
    p.tau_r_nm = ff(1);
  }

  // 5. Heading = path direction + sideslip offset, the offset lagging its
  //    steady value with the sway time constant and changing no faster than
  //    the turn-rate limit leaves room for (|psi'| <= max yaw rate).
  const double lag = 1.0 - std::exp(-dt / sway_time_constant_s_);
  const double r_max = limits_.max_yaw_rate_radps;
  double offset = 0.0;  // the vessel starts without sideslip
  for (std::size_t k = 0; k < samples; ++k) {
    if (k > 0) {
      const double path_rate = wrap_angle(path_heading[k] - path_heading[k - 1]) / dt;
      const double step = std::isfinite(target_offset[k]) ? lag * wrap_angle(target_offset[k] - offset) : 0.0;
      const double lo = (-r_max - path_rate) * dt, hi = (r_max - path_rate) * dt;
      offset += lo <= hi ? std::clamp(step, lo, hi) : 0.0;  // lo > hi: the path alone turns too fast
    }
    TrajectoryPoint& p = out[k];
    p.psi_rad = wrap_angle(path_heading[k] + offset);
    p.u_mps = sign[k] * speed[k] * std::cos(offset);
    p.v_mps = -sign[k] * speed[k] * std::sin(offset);
  }

  // 6. Yaw rate: the rate of the heading (central differences).
  for (std::size_t k = 0; k < samples; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1;
    const std::size_t b = std::min(k + 1, samples - 1);
    out[k].r_radps = b > a ? wrap_angle(out[b].psi_rad - out[a].psi_rad) / ((b - a) * dt) : 0.0;
  }
  return out;
}

}  // namespace tandem::usv
