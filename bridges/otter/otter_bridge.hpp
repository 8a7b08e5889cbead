// OtterBridge: Tandem's vessel topics on one side, the Maritime Robotics
// Otter's on-board system (OBS, NMEA over TCP, otter_link.hpp) on the other,
// so that usv_node and uav_node sail the real vessel (or the simulator's
// emulation of its OBS) exactly as they sail sim_node's.
//   - the OBS's telemetry (GPS, IMU, motors) becomes VesselState on
//     tandem/usv/state, in the local plane around the configured origin, on
//     each new GPS or IMU sentence that is fresh enough;
//   - ThrusterCommands for the bridge's vehicle become the OBS's normalised
//     manual command at the link's rate; when they stop for longer than
//     link.command_timeout_s the OBS gets the abort (drift) command instead;
//   - a dropped TCP link is reconnected with back-off; NodeStatus says
//     "connected", "aborting" or "disconnected", with the link's counters
//     (connects, drops, sentences accepted and rejected, commands sent).
//
// Threading: the ThrusterCommand callback (DDS's listener thread) only leaves
// the latest command in an inbox under a mutex; everything else, the link
// included, runs on the thread that calls run().
//
// Time: the link runs on steady seconds since run() started; messages are
// stamped on the system clock.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "bridges/otter/otter_bridge_config.hpp"
#include "bridges/otter/otter_link.hpp"
#include "shared/core/clock.hpp"
#include "shared/core/otter_model.hpp"
#include "shared/core/rejection_counter.hpp"
#include "shared/core/schedule.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/topics.hpp"
#include "shared/dds/writer.hpp"

namespace tandem::bridge {

class OtterBridge {
 public:
  // Joins DDS and subscribes; the link connects on run()'s first step.
  explicit OtterBridge(const OtterBridgeConfig& config);
  OtterBridge(const OtterBridge&) = delete;
  OtterBridge& operator=(const OtterBridge&) = delete;

  // Steps the link until SIGINT / SIGTERM or, when run_for_s > 0, for that
  // many seconds; logs the summary and returns the exit code.
  int run(double run_for_s);

 private:
  // DDS's listener thread: keeps the latest command for this vehicle.
  void on_thrust_command(const msg::ThrusterCommand& command);
  // One pass of the loop at `now_s` (steady seconds since run() started).
  void step(double now_s);
  // Hands the inbox's command, if a new one arrived, to the link.
  void forward_thrust_command(double now_s);
  void log_link_change(double now_s);
  // Publishes the vessel's state when a new GPS or IMU sentence arrived.
  void publish_on_new_telemetry(double now_s);
  void publish_vessel_state(const VesselState& state, double now_s);
  void publish_heartbeat(double now_s);
  void log_summary();

  const OtterBridgeConfig config_;
  OtterLink link_;
  dds::Participant participant_;
  const core::SystemClock clock_;
  dds::Heartbeat heartbeat_;
  dds::Writer<msg::VesselState> state_writer_;

  // The inbox that the ThrusterCommand callback fills.
  std::mutex inbox_mutex_;
  std::optional<core::HullControl> pending_tau_;  // surge force N, yaw moment N m
  std::uint64_t thrust_commands_received_ = 0;
  core::RejectionCounter commands_refused_{{"future", "stale"}};

  // The loop's own state.
  core::Schedule heartbeat_due_;
  double last_gps_received_s_ = -1.0;
  double last_imu_received_s_ = -1.0;
  double last_state_s_ = -1.0;  // when the last VesselState was published
  double energy_j_ = 0.0;       // the motors' energy, integrated over the published states
  std::uint64_t states_published_ = 0;
  bool was_connected_ = false;
  msg::VesselState state_msg_;

  dds::Reader<msg::ThrusterCommand> thrust_reader_;  // last: it calls back as soon as it exists
};

}  // namespace tandem::bridge
