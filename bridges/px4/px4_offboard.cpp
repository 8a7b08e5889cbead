#include "bridges/px4/px4_offboard.hpp"

#include <cmath>
#include <limits>

namespace tandem::bridge {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::int64_t ns_of(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

bool all_finite(const float* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

}  // namespace

Px4TimeMap::Px4TimeMap(double window_s) : window_ns_(ns_of(window_s)) {}

void Px4TimeMap::observe(std::uint64_t px4_us, std::int64_t local_ns) {
  // PX4's clock went back by more than a second: it restarted.
  if (valid() && px4_us + 1'000'000 < last_px4_us_) {
    window_.clear();
    ++restarts_;
  }
  last_px4_us_ = px4_us;
  const std::int64_t offset = local_ns - static_cast<std::int64_t>(px4_us) * 1000;
  // A sliding-window minimum: an entry that a newer, smaller one follows can
  // never be the minimum again.
  while (!window_.empty() && window_.back().offset_ns >= offset) window_.pop_back();
  window_.push_back({local_ns, offset});
  while (window_.front().local_ns < local_ns - window_ns_) window_.pop_front();
}

std::int64_t Px4TimeMap::offset_ns() const { return window_.front().offset_ns; }

std::int64_t Px4TimeMap::to_local_ns(std::uint64_t px4_us) const {
  return static_cast<std::int64_t>(px4_us) * 1000 + offset_ns();
}

std::uint64_t Px4TimeMap::to_px4_us(std::int64_t local_ns) const {
  const std::int64_t px4_ns = local_ns - offset_ns();
  return px4_ns <= 0 ? 0 : static_cast<std::uint64_t>(px4_ns / 1000);
}

const char* odometry_to_world(const px4::VehicleOdometry_& odometry, const Eigen::Vector3d& px4_origin_in_world_m,
                              UavOdometry& out) {
  if (odometry.pose_frame() != kPx4PoseFrameNed) return "pose_frame";
  const std::uint8_t velocity_frame = odometry.velocity_frame();
  if (velocity_frame != kPx4VelocityFrameNed && velocity_frame != kPx4VelocityFrameBodyFrd) return "velocity_frame";
  if (!all_finite(odometry.position().data(), 3) || !all_finite(odometry.q().data(), 4) ||
      !all_finite(odometry.velocity().data(), 3) || !all_finite(odometry.angular_velocity().data(), 3)) {
    return "not_finite";
  }
  const auto& q = odometry.q();
  const Eigen::Quaterniond attitude(q[0], q[1], q[2], q[3]);
  if (attitude.norm() < 0.5) return "not_finite";  // all zero: no attitude at all
  out.sample_us = odometry.timestamp_sample() != 0 ? odometry.timestamp_sample() : odometry.timestamp();
  out.q_world_body = attitude.normalized();
  const auto& p = odometry.position();
  out.position_m = px4_origin_in_world_m + Eigen::Vector3d(p[0], p[1], p[2]);
  const auto& v = odometry.velocity();
  const Eigen::Vector3d velocity(v[0], v[1], v[2]);
  out.velocity_mps =
      velocity_frame == kPx4VelocityFrameBodyFrd ? Eigen::Vector3d(out.q_world_body * velocity) : velocity;
  const auto& w = odometry.angular_velocity();
  out.angular_rate_radps = Eigen::Vector3d(w[0], w[1], w[2]);
  return nullptr;
}

px4::TrajectorySetpoint_ trajectory_setpoint(const Eigen::Vector3d& position_world_m,
                                             const Eigen::Vector3d& velocity_ff_mps, double yaw_rad,
                                             const Eigen::Vector3d& px4_origin_in_world_m, std::uint64_t px4_us) {
  px4::TrajectorySetpoint_ s;
  s.timestamp(px4_us);
  const Eigen::Vector3d local = position_world_m - px4_origin_in_world_m;
  for (int i = 0; i < 3; ++i) {
    s.position()[i] = static_cast<float>(local(i));
    s.velocity()[i] = static_cast<float>(velocity_ff_mps(i));
    s.acceleration()[i] = kNaN;
    s.jerk()[i] = kNaN;
  }
  s.yaw(static_cast<float>(std::remainder(yaw_rad, 2.0 * M_PI)));
  s.yawspeed(kNaN);
  return s;
}

px4::OffboardControlMode_ offboard_heartbeat(std::uint64_t px4_us) {
  px4::OffboardControlMode_ m;
  m.timestamp(px4_us);
  m.position(true);
  m.velocity(false);
  m.acceleration(false);
  m.attitude(false);
  m.body_rate(false);
  m.actuator(false);
  return m;
}

px4::VehicleCommand_ vehicle_command(std::uint32_t command, float param1, float param2, std::uint64_t px4_us,
                                     const Px4Addresses& addresses) {
  px4::VehicleCommand_ c;
  c.timestamp(px4_us);
  c.param1(param1);
  c.param2(param2);
  c.param3(0.0f);
  c.param4(0.0f);
  c.param5(0.0);
  c.param6(0.0);
  c.param7(0.0f);
  c.command(command);
  c.target_system(static_cast<std::uint8_t>(addresses.target_system));
  c.target_component(static_cast<std::uint8_t>(addresses.target_component));
  c.source_system(static_cast<std::uint8_t>(addresses.source_system));
  c.source_component(static_cast<std::uint16_t>(addresses.source_component));
  c.confirmation(0);
  c.from_external(true);
  return c;
}

const char* to_string(OffboardState state) {
  switch (state) {
    case OffboardState::kNoPx4:
      return "no_px4";
    case OffboardState::kWaitingForSetpoints:
      return "waiting_for_setpoints";
    case OffboardState::kStreaming:
      return "streaming";
    case OffboardState::kOffboard:
      return "offboard";
    case OffboardState::kSetpointsStale:
      return "setpoints_stale";
    case OffboardState::kOverridden:
      return "overridden";
  }
  return "unknown";
}

OffboardActions OffboardSupervisor::step(std::int64_t now_ns, std::optional<std::int64_t> last_setpoint_ns,
                                         std::optional<std::int64_t> last_odometry_ns,
                                         const std::optional<Px4Status>& status) {
  OffboardActions actions;
  const bool px4_here = last_odometry_ns && now_ns - *last_odometry_ns <= ns_of(config_.odometry_timeout_s);
  const bool fresh = last_setpoint_ns && now_ns - *last_setpoint_ns <= ns_of(config_.setpoint_timeout_s);
  const bool status_known = status && now_ns - status->received_ns <= ns_of(config_.status_timeout_s);
  const bool in_offboard = status_known && status->nav_state == kPx4NavStateOffboard;
  if (!px4_here) {
    state_ = OffboardState::kNoPx4;
    stream_run_ = 0;
    return actions;
  }
  if (!fresh) {
    // The stream stops: PX4 notices the missing heartbeat and falls back to
    // its own failsafe (hold, return or land, as its parameters say).
    const bool was_active = state_ != OffboardState::kNoPx4 && state_ != OffboardState::kWaitingForSetpoints;
    state_ = was_active ? OffboardState::kSetpointsStale : OffboardState::kWaitingForSetpoints;
    stream_run_ = 0;
    return actions;
  }
  actions.stream = true;
  ++stream_run_;
  if (in_offboard) {
    if (state_ != OffboardState::kOffboard) ++offboard_entries_;
    state_ = OffboardState::kOffboard;
    overridden_ = false;
    return actions;
  }
  if (state_ == OffboardState::kOffboard) {
    // Out of offboard although the stream ran: someone else took over. An
    // unknown status is not a takeover: keep the belief until it is known.
    if (!status_known) return actions;
    overridden_ = true;
  }
  if (overridden_) {
    state_ = OffboardState::kOverridden;
    return actions;
  }
  state_ = OffboardState::kStreaming;
  if (config_.request_offboard && status_known && stream_run_ >= config_.heartbeats_before_request &&
      now_ns >= next_request_ns_) {
    actions.request_mode = true;
    ++mode_requests_;
    if (config_.request_arm && !status->armed) {
      actions.request_arm = true;
      ++arm_requests_;
    }
    next_request_ns_ = now_ns + ns_of(config_.request_retry_s);
  }
  return actions;
}

}  // namespace tandem::bridge
