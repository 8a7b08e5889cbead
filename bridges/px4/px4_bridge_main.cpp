// px4_bridge: Tandem's UAV topics on one side, PX4's own DDS topics (its
// uXRCE-DDS bridge, px4_topics.hpp) on the other, so that uav_node flies a
// PX4 drone (or sim_node's emulation of one) exactly as it flies sim_node's.
//   - PX4's vehicle_odometry becomes UavState on tandem/uav/state, in
//     Tandem's world and on Tandem's clock (px4_offboard.hpp);
//   - UavSetpoints become PX4's trajectory_setpoint, streamed with the
//     offboard heartbeat while they are fresh; when they stop the stream
//     stops and PX4 falls back to its own failsafe;
//   - when configured, it asks PX4 for offboard mode (and to arm), never
//     again after someone else took PX4 out of offboard;
//   - NodeStatus says no_px4, waiting_for_setpoints, streaming, offboard,
//     setpoints_stale or overridden, with its counters.
#include <spdlog/spdlog.h>

#include <chrono>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "bridges/px4/px4_bridge_config.hpp"
#include "bridges/px4/px4_offboard.hpp"
#include "shared/core/clock.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/px4_topics.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"

namespace tandem {
namespace {

struct TandemSetpoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ff_mps = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  std::int64_t received_ns = 0;
};

int run(const bridge::Px4BridgeConfig& config, double run_for_s) {
  const std::string& vehicle = config.basics.vehicle_id;
  const core::SystemClock clock;
  dds::Participant participant(config.basics.node_name, config.basics.dds);
  dds::Heartbeat heartbeat(participant, config.basics.node_name, vehicle, clock);
  const dds::Px4Topics px4_topics(config.px4_namespace);

  dds::Writer<msg::UavState> state_writer(participant, dds::topics::kUavState);
  dds::Writer<dds::px4::TrajectorySetpoint_> setpoint_writer(participant, px4_topics.trajectory_setpoint());
  dds::Writer<dds::px4::OffboardControlMode_> offboard_writer(participant, px4_topics.offboard_control_mode());
  dds::Writer<dds::px4::VehicleCommand_> command_writer(participant, px4_topics.vehicle_command());

  // What the callbacks share with the loop.
  struct Shared {
    std::mutex mutex;
    bridge::Px4TimeMap time{5.0};
    std::optional<std::int64_t> last_odometry_ns;
    std::optional<bridge::Px4Status> status;
    std::optional<TandemSetpoint> setpoint;
    std::uint64_t odometry_rx = 0, states_published = 0, setpoints_rx = 0, status_rx = 0;
    std::map<std::string, std::uint64_t> rejected;
  } in;
  in.time = bridge::Px4TimeMap(config.clock_window_s);

  msg::UavState state_msg;
  dds::Reader<dds::px4::VehicleOdometry_> odometry_reader(
      participant, px4_topics.odometry(), [&](const dds::px4::VehicleOdometry_& o, const auto&) {
        const std::int64_t now = clock.now_ns();
        bridge::UavOdometry odometry;
        std::lock_guard<std::mutex> lock(in.mutex);
        ++in.odometry_rx;
        if (const char* why = bridge::odometry_to_world(o, config.px4_origin_in_world_m, odometry)) {
          ++in.rejected[why];
          return;
        }
        in.time.observe(o.timestamp(), now);
        in.last_odometry_ns = now;
        state_msg.header().stamp_ns(static_cast<std::uint64_t>(in.time.to_local_ns(odometry.sample_us)));
        state_msg.header().frame_id("world");
        state_msg.header().vehicle_id(vehicle);
        for (int i = 0; i < 3; ++i) {
          state_msg.position_m()[i] = odometry.position_m(i);
          state_msg.velocity_mps()[i] = odometry.velocity_mps(i);
          state_msg.angular_rate_radps()[i] = odometry.angular_rate_radps(i);
        }
        const Eigen::Quaterniond& q = odometry.q_world_body;
        state_msg.q_world_body() = {q.w(), q.x(), q.y(), q.z()};
        // PX4's battery and landed state travel on topics the bridge does not read.
        state_msg.battery_fraction(std::numeric_limits<double>::quiet_NaN());
        state_msg.airborne(in.status && in.status->armed);
        state_writer.write(state_msg);
        ++in.states_published;
      });
  dds::Reader<dds::px4::VehicleStatus_> status_reader(
      participant, px4_topics.status(), [&](const dds::px4::VehicleStatus_& s, const auto&) {
        std::lock_guard<std::mutex> lock(in.mutex);
        ++in.status_rx;
        in.status = bridge::Px4Status{s.arming_state() == bridge::kPx4ArmingStateArmed, s.nav_state(),
                                      clock.now_ns()};
      });
  dds::Reader<msg::UavSetpoint> tandem_setpoint_reader(
      participant, dds::topics::kUavSetpoint, [&](const msg::UavSetpoint& s, const auto&) {
        if (s.header().vehicle_id() != vehicle) return;
        TandemSetpoint sp;
        for (int i = 0; i < 3; ++i) {
          sp.position_m(i) = s.position_m()[i];
          sp.velocity_ff_mps(i) = s.velocity_ff_mps()[i];
        }
        sp.yaw_rad = s.yaw_rad();
        sp.received_ns = clock.now_ns();
        std::lock_guard<std::mutex> lock(in.mutex);
        in.setpoint = sp;
        ++in.setpoints_rx;
      });
  spdlog::info("px4_bridge: PX4 topics {} .. {}, PX4's local origin at ({:.2f}, {:.2f}, {:.2f}) m in the world; "
               "offboard requested: {}, arming requested: {}",
               px4_topics.odometry().name, px4_topics.vehicle_command().name, config.px4_origin_in_world_m(0),
               config.px4_origin_in_world_m(1), config.px4_origin_in_world_m(2),
               config.offboard.request_offboard ? "yes" : "no", config.offboard.request_arm ? "yes" : "no");

  bridge::OffboardSupervisor supervisor(config.offboard);
  const std::int64_t start_ns = clock.now_ns();
  const std::int64_t period_ns = static_cast<std::int64_t>(config.stream_period_s * 1e9);
  std::int64_t next_tick_ns = start_ns, next_heartbeat_ns = start_ns;
  std::uint64_t setpoints_sent = 0;
  std::string last_state;
  while (!core::Shutdown::requested()) {
    const std::int64_t now = clock.now_ns();
    if (run_for_s > 0.0 && now - start_ns >= static_cast<std::int64_t>(run_for_s * 1e9)) break;
    std::optional<TandemSetpoint> setpoint;
    std::optional<std::int64_t> odometry_ns;
    std::optional<bridge::Px4Status> status;
    std::optional<std::uint64_t> px4_now_us;
    {
      std::lock_guard<std::mutex> lock(in.mutex);
      setpoint = in.setpoint;
      odometry_ns = in.last_odometry_ns;
      status = in.status;
      if (in.time.valid()) px4_now_us = in.time.to_px4_us(now);
    }
    const bridge::OffboardActions actions = supervisor.step(
        now, setpoint ? std::optional<std::int64_t>(setpoint->received_ns) : std::nullopt, odometry_ns, status);
    if (px4_now_us && setpoint && actions.stream) {
      auto heartbeat_msg = bridge::offboard_heartbeat(*px4_now_us);
      offboard_writer.write(heartbeat_msg);
      auto sp = bridge::trajectory_setpoint(setpoint->position_m, setpoint->velocity_ff_mps, setpoint->yaw_rad,
                                            config.px4_origin_in_world_m, *px4_now_us);
      setpoint_writer.write(sp);
      ++setpoints_sent;
    }
    if (px4_now_us && actions.request_mode) {
      auto c = bridge::vehicle_command(bridge::kPx4CommandSetMode, 1.0f, bridge::kPx4CustomMainModeOffboard,
                                       *px4_now_us, config.addresses);
      command_writer.write(c);
      spdlog::info("asked PX4 for offboard mode");
    }
    if (px4_now_us && actions.request_arm) {
      auto c = bridge::vehicle_command(bridge::kPx4CommandArmDisarm, 1.0f, 0.0f, *px4_now_us, config.addresses);
      command_writer.write(c);
      spdlog::info("asked PX4 to arm");
    }
    const std::string state = bridge::to_string(supervisor.state());
    if (state != last_state) {
      spdlog::info("status: {}", state);
      last_state = state;
    }
    if (now >= next_heartbeat_ns) {
      const bridge::OffboardState s = supervisor.state();
      const msg::Health health = s == bridge::OffboardState::kNoPx4 ? msg::HEALTH_ERROR
                                 : (s == bridge::OffboardState::kSetpointsStale ||
                                    s == bridge::OffboardState::kOverridden)
                                     ? msg::HEALTH_WARN
                                     : msg::HEALTH_OK;
      heartbeat.set_state(state, health);
      std::lock_guard<std::mutex> lock(in.mutex);
      std::uint64_t rejected = 0;
      for (const auto& [why, n] : in.rejected) rejected += n;
      heartbeat.set_value("px4_odometry_rx", static_cast<double>(in.odometry_rx));
      heartbeat.set_value("px4_odometry_rejected", static_cast<double>(rejected));
      heartbeat.set_value("px4_status_rx", static_cast<double>(in.status_rx));
      heartbeat.set_value("uav_states_published", static_cast<double>(in.states_published));
      heartbeat.set_value("setpoints_rx", static_cast<double>(in.setpoints_rx));
      heartbeat.set_value("px4_setpoints_sent", static_cast<double>(setpoints_sent));
      heartbeat.set_value("px4_mode_requests", static_cast<double>(supervisor.mode_requests()));
      heartbeat.set_value("px4_offboard_entries", static_cast<double>(supervisor.offboard_entries()));
      if (in.time.valid()) heartbeat.set_value("px4_clock_offset_s", static_cast<double>(in.time.offset_ns()) * 1e-9);
      heartbeat.publish();
      next_heartbeat_ns = now + static_cast<std::int64_t>(config.basics.heartbeat_period_s * 1e9);
    }
    next_tick_ns += period_ns;
    if (next_tick_ns < now) next_tick_ns = now + period_ns;  // fell behind: do not burst
    core::Shutdown::wait_for(std::chrono::nanoseconds(next_tick_ns - clock.now_ns()));
  }

  std::lock_guard<std::mutex> lock(in.mutex);
  std::string reasons;
  std::uint64_t rejected = 0;
  for (const auto& [why, n] : in.rejected) {
    reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", n, why);
    rejected += n;
  }
  spdlog::info("summary: received {} VehicleOdometry ({} rejected{}{}), {} VehicleStatus, {} UavSetpoint; "
               "published {} UavState; sent {} TrajectorySetpoint, {} offboard mode and {} arm requests; "
               "entered offboard {} times; PX4 clock restarts {}",
               in.odometry_rx, rejected, reasons.empty() ? "" : ": ", reasons, in.status_rx, in.setpoints_rx, in.states_published,
               setpoints_sent, supervisor.mode_requests(), supervisor.arm_requests(), supervisor.offboard_entries(),
               in.time.restarts());
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"px4_bridge: Tandem's UAV topics <-> PX4's DDS topics (uXRCE-DDS)"};
  tandem::dds::CommandLine cli;
  tandem::dds::add_common_options(app, cli, "config/px4_bridge.yaml");
  CLI11_PARSE(app, argc, argv);
  return tandem::dds::run_guarded("px4_bridge", [&] {
    auto config = tandem::bridge::load_px4_bridge_config(cli.config_path);
    tandem::dds::apply_command_line(cli, config.basics);
    tandem::dds::setup_logging(config.basics.node_name, cli.log_level);
    tandem::core::Shutdown::install();
    return tandem::run(config, cli.run_for_s);
  });
}
