// Px4Bridge: see px4_bridge.hpp.
#include "bridges/px4/px4_bridge.hpp"

#include <spdlog/spdlog.h>

#include <limits>

#include "shared/dds/node_runtime.hpp"

namespace tandem::bridge {
namespace {

msg::Health health_of(OffboardState state) {
  if (state == OffboardState::kNoPx4) return msg::HEALTH_ERROR;
  if (state == OffboardState::kSetpointsStale || state == OffboardState::kOverridden) return msg::HEALTH_WARN;
  return msg::HEALTH_OK;
}

std::uint64_t total(const std::map<std::string, std::uint64_t>& counts) {
  std::uint64_t sum = 0;
  for (const auto& [reason, n] : counts) sum += n;
  return sum;
}

// "3 pose_frame, 1 not_finite", or "" when there are none.
std::string by_reason(const std::map<std::string, std::uint64_t>& counts) {
  std::string reasons;
  for (const auto& [reason, n] : counts) reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", n, reason);
  return reasons;
}

}  // namespace

Px4Bridge::Px4Bridge(const Px4BridgeConfig& config)
    : config_(config),
      participant_(config_.basics.node_name, config_.basics.dds),
      heartbeat_(participant_, config_.basics.node_name, config_.basics.vehicle_id, clock_),
      px4_topics_(config_.px4_namespace),
      state_writer_(participant_, dds::topics::kUavState),
      setpoint_writer_(participant_, px4_topics_.trajectory_setpoint()),
      offboard_writer_(participant_, px4_topics_.offboard_control_mode()),
      command_writer_(participant_, px4_topics_.vehicle_command()),
      time_map_(config_.clock_window_s),
      supervisor_(config_.offboard),
      heartbeat_due_(config_.basics.heartbeat_period_s),
      stream_period_(core::steady_seconds(config_.stream_period_s)),
      odometry_reader_(participant_, px4_topics_.odometry(),
                       [this](const px4::VehicleOdometry_& odometry, const auto&) { on_odometry(odometry); }),
      status_reader_(participant_, px4_topics_.status(),
                     [this](const px4::VehicleStatus_& status, const auto&) { on_status(status); }),
      setpoint_reader_(participant_, dds::topics::kUavSetpoint,
                       [this](const msg::UavSetpoint& setpoint, const auto&) { on_setpoint(setpoint); }) {
  const Eigen::Vector3d& origin_m = config_.px4_origin_in_world_m;
  spdlog::info(
      "px4_bridge: PX4 topics {} .. {}, PX4's local origin at ({:.2f}, {:.2f}, {:.2f}) m in the world; "
      "offboard requested: {}, arming requested: {}",
      px4_topics_.odometry().name, px4_topics_.vehicle_command().name, origin_m(0), origin_m(1), origin_m(2),
      config_.offboard.request_offboard ? "yes" : "no", config_.offboard.request_arm ? "yes" : "no");
}

int Px4Bridge::run(double run_for_s) {
  const core::Deadline deadline(run_for_s);
  const core::Stopwatch since_start;
  next_period_ = core::SteadyClock::now();
  while (!core::Shutdown::requested() && !deadline.passed()) {
    const core::SteadyClock::time_point tick_started = core::SteadyClock::now();
    offboard_tick(clock_.now_ns());
    if (heartbeat_due_.due(since_start.elapsed_s())) publish_heartbeat();
    wait_for_next_period(tick_started);
  }
  log_summary();
  return dds::kExitOk;
}

void Px4Bridge::on_odometry(const px4::VehicleOdometry_& px4_odometry) {
  const std::int64_t now_ns = clock_.now_ns();
  UavOdometry odometry;
  std::lock_guard<std::mutex> lock(mutex_);
  ++odometry_rx_;
  if (const char* why = odometry_to_world(px4_odometry, config_.px4_origin_in_world_m, odometry)) {
    ++odometry_rejected_[why];
    return;
  }
  time_map_.observe(px4_odometry.timestamp(), now_ns);
  last_odometry_ns_ = now_ns;
  publish_uav_state(odometry);
}

void Px4Bridge::publish_uav_state(const UavOdometry& odometry) {
  state_msg_.header().stamp_ns(static_cast<std::uint64_t>(time_map_.to_local_ns(odometry.sample_us)));
  state_msg_.header().frame_id("world");
  state_msg_.header().vehicle_id(config_.basics.vehicle_id);
  for (int i = 0; i < 3; ++i) {
    state_msg_.position_m()[i] = odometry.position_m(i);
    state_msg_.velocity_mps()[i] = odometry.velocity_mps(i);
    state_msg_.angular_rate_radps()[i] = odometry.angular_rate_radps(i);
  }
  const Eigen::Quaterniond& q = odometry.q_world_body;
  state_msg_.q_world_body() = {q.w(), q.x(), q.y(), q.z()};
  // PX4's battery and landed state travel on topics the bridge does not read.
  state_msg_.battery_fraction(std::numeric_limits<double>::quiet_NaN());
  state_msg_.airborne(status_ && status_->armed);
  state_writer_.write(state_msg_);
  ++states_published_;
}

void Px4Bridge::on_status(const px4::VehicleStatus_& px4_status) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++status_rx_;
  status_ = Px4Status{px4_status.arming_state() == kPx4ArmingStateArmed, px4_status.nav_state(), clock_.now_ns()};
}

void Px4Bridge::on_setpoint(const msg::UavSetpoint& setpoint) {
  if (setpoint.header().vehicle_id() != config_.basics.vehicle_id) return;
  TandemSetpoint received;
  for (int i = 0; i < 3; ++i) {
    received.position_m(i) = setpoint.position_m()[i];
    received.velocity_ff_mps(i) = setpoint.velocity_ff_mps()[i];
  }
  received.yaw_rad = setpoint.yaw_rad();
  received.received_ns = clock_.now_ns();
  std::lock_guard<std::mutex> lock(mutex_);
  setpoint_ = received;
  ++setpoints_rx_;
}

void Px4Bridge::offboard_tick(std::int64_t now_ns) {
  const TickInputs in = read_tick_inputs(now_ns);
  const std::optional<std::int64_t> setpoint_ns =
      in.setpoint ? std::optional<std::int64_t>(in.setpoint->received_ns) : std::nullopt;
  const OffboardActions actions = supervisor_.step(now_ns, setpoint_ns, in.last_odometry_ns, in.status);
  if (in.px4_now_us) {
    if (in.setpoint && actions.stream) stream_setpoint(*in.setpoint, *in.px4_now_us);
    send_requests(actions, *in.px4_now_us);
  }
  log_state_change();
}

Px4Bridge::TickInputs Px4Bridge::read_tick_inputs(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  TickInputs in;
  in.setpoint = setpoint_;
  in.last_odometry_ns = last_odometry_ns_;
  in.status = status_;
  if (time_map_.valid()) in.px4_now_us = time_map_.to_px4_us(now_ns);
  return in;
}

void Px4Bridge::stream_setpoint(const TandemSetpoint& setpoint, std::uint64_t px4_now_us) {
  auto heartbeat_msg = offboard_heartbeat(px4_now_us);
  offboard_writer_.write(heartbeat_msg);
  auto setpoint_msg = trajectory_setpoint(setpoint.position_m, setpoint.velocity_ff_mps, setpoint.yaw_rad,
                                          config_.px4_origin_in_world_m, px4_now_us);
  setpoint_writer_.write(setpoint_msg);
  ++setpoints_sent_;
}

void Px4Bridge::send_requests(const OffboardActions& actions, std::uint64_t px4_now_us) {
  if (actions.request_mode) {
    auto command = vehicle_command(kPx4CommandSetMode, 1.0f, kPx4CustomMainModeOffboard, px4_now_us, config_.addresses);
    command_writer_.write(command);
    spdlog::info("asked PX4 for offboard mode");
  }
  if (actions.request_arm) {
    auto command = vehicle_command(kPx4CommandArmDisarm, 1.0f, 0.0f, px4_now_us, config_.addresses);
    command_writer_.write(command);
    spdlog::info("asked PX4 to arm");
  }
}

void Px4Bridge::log_state_change() {
  const std::string state = to_string(supervisor_.state());
  if (state == last_state_) return;
  spdlog::info("status: {}", state);
  last_state_ = state;
}

void Px4Bridge::publish_heartbeat() {
  heartbeat_.set_state(to_string(supervisor_.state()), health_of(supervisor_.state()));
  std::lock_guard<std::mutex> lock(mutex_);
  heartbeat_.set_value("px4_odometry_rx", static_cast<double>(odometry_rx_));
  heartbeat_.set_value("px4_odometry_rejected", static_cast<double>(total(odometry_rejected_)));
  heartbeat_.set_value("px4_status_rx", static_cast<double>(status_rx_));
  heartbeat_.set_value("uav_states_published", static_cast<double>(states_published_));
  heartbeat_.set_value("setpoints_rx", static_cast<double>(setpoints_rx_));
  heartbeat_.set_value("px4_setpoints_sent", static_cast<double>(setpoints_sent_));
  heartbeat_.set_value("px4_mode_requests", static_cast<double>(supervisor_.mode_requests()));
  heartbeat_.set_value("px4_offboard_entries", static_cast<double>(supervisor_.offboard_entries()));
  if (time_map_.valid()) {
    heartbeat_.set_value("px4_clock_offset_s", static_cast<double>(time_map_.offset_ns()) * 1e-9);
  }
  heartbeat_.publish();
}

// Unlike core::Ticker, a loop that fell a period behind (a stalled process)
// starts a new beat instead of catching up in a burst: PX4 gets a steady
// stream, not a volley of setpoints.
void Px4Bridge::wait_for_next_period(core::SteadyClock::time_point tick_started) {
  next_period_ += stream_period_;
  if (next_period_ < tick_started) next_period_ = tick_started + stream_period_;
  core::Shutdown::wait_for(next_period_ - core::SteadyClock::now());
}

void Px4Bridge::log_summary() {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string reasons = by_reason(odometry_rejected_);
  spdlog::info(
      "summary: received {} VehicleOdometry ({} rejected{}{}), {} VehicleStatus, {} UavSetpoint; "
      "published {} UavState; sent {} TrajectorySetpoint, {} offboard mode and {} arm requests; "
      "entered offboard {} times; PX4 clock restarts {}",
      odometry_rx_, total(odometry_rejected_), reasons.empty() ? "" : ": ", reasons, status_rx_, setpoints_rx_,
      states_published_, setpoints_sent_, supervisor_.mode_requests(), supervisor_.arm_requests(),
      supervisor_.offboard_entries(), time_map_.restarts());
}

}  // namespace tandem::bridge
