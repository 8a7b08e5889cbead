// Px4Bridge: Tandem's UAV topics on one side, PX4's own DDS topics (its
// uXRCE-DDS bridge, shared/dds/px4_topics.hpp) on the other, so that uav_node
// flies a PX4 drone (or sim_node's emulation of one) exactly as it flies
// sim_node's.
//   - PX4's vehicle_odometry becomes UavState on tandem/uav/state, in
//     Tandem's world and on Tandem's clock (px4_offboard.hpp);
//   - UavSetpoints for the bridge's vehicle become PX4's trajectory_setpoint,
//     streamed with the offboard heartbeat while they are fresh; when they
//     stop the stream stops and PX4 falls back to its own failsafe;
//   - when configured, it asks PX4 for offboard mode (and to arm), never
//     again after someone else took PX4 out of offboard;
//   - NodeStatus says no_px4, waiting_for_setpoints, streaming, offboard,
//     setpoints_stale or overridden, with its counters.
//
// Threading: the three DDS callbacks (the listener threads) and the loop
// share the callbacks' state under one mutex; the offboard supervisor and the
// stream run on the thread that calls run(), one tick per stream period.
//
// Time: PX4's stamps are mapped onto the bridge's system clock (Px4TimeMap),
// which also stamps the UavStates; the loop is paced on the steady clock.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "bridges/px4/px4_bridge_config.hpp"
#include "bridges/px4/px4_offboard.hpp"
#include "shared/core/clock.hpp"
#include "shared/core/schedule.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/px4_topics.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"

namespace tandem::bridge {

class Px4Bridge {
 public:
  // Joins DDS, creates PX4's and Tandem's writers and subscribes.
  explicit Px4Bridge(const Px4BridgeConfig& config);
  Px4Bridge(const Px4Bridge&) = delete;
  Px4Bridge& operator=(const Px4Bridge&) = delete;

  // Ticks once per stream period until SIGINT / SIGTERM or, when
  // run_for_s > 0, for that many seconds; logs the summary and returns the
  // exit code.
  int run(double run_for_s);

 private:
  // Tandem's latest setpoint, world NED, and when it arrived (system clock).
  struct TandemSetpoint {
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity_ff_mps = Eigen::Vector3d::Zero();
    double yaw_rad = 0.0;
    std::int64_t received_ns = 0;
  };
  // What one tick reads of the callbacks' state.
  struct TickInputs {
    std::optional<TandemSetpoint> setpoint;
    std::optional<std::int64_t> last_odometry_ns;
    std::optional<Px4Status> status;
    std::optional<std::uint64_t> px4_now_us;  // none until PX4's clock is known
  };

  // DDS's listener threads.
  void on_odometry(const px4::VehicleOdometry_& px4_odometry);
  void on_status(const px4::VehicleStatus_& px4_status);
  void on_setpoint(const msg::UavSetpoint& setpoint);
  // With mutex_ held: UavState on tandem/uav/state.
  void publish_uav_state(const UavOdometry& odometry);

  // One offboard tick at `now_ns` (system clock).
  void offboard_tick(std::int64_t now_ns);
  TickInputs read_tick_inputs(std::int64_t now_ns);
  void stream_setpoint(const TandemSetpoint& setpoint, std::uint64_t px4_now_us);
  void send_requests(const OffboardActions& actions, std::uint64_t px4_now_us);
  void log_state_change();
  void publish_heartbeat();
  // Sleeps until the next stream period (or a stop request).
  void wait_for_next_period(core::SteadyClock::time_point tick_started);
  void log_summary();

  const Px4BridgeConfig config_;
  const core::SystemClock clock_;
  dds::Participant participant_;
  dds::Heartbeat heartbeat_;
  const dds::Px4Topics px4_topics_;  // the writers' and readers' topic names point into it
  dds::Writer<msg::UavState> state_writer_;
  dds::Writer<px4::TrajectorySetpoint_> setpoint_writer_;
  dds::Writer<px4::OffboardControlMode_> offboard_writer_;
  dds::Writer<px4::VehicleCommand_> command_writer_;

  // What the callbacks share with the loop, under mutex_.
  std::mutex mutex_;
  Px4TimeMap time_map_;
  std::optional<std::int64_t> last_odometry_ns_;
  std::optional<Px4Status> status_;
  std::optional<TandemSetpoint> setpoint_;
  std::uint64_t odometry_rx_ = 0;
  std::uint64_t states_published_ = 0;
  std::uint64_t setpoints_rx_ = 0;
  std::uint64_t status_rx_ = 0;
  std::map<std::string, std::uint64_t> odometry_rejected_;  // by reason
  msg::UavState state_msg_;

  // The loop's own state.
  OffboardSupervisor supervisor_;
  core::Schedule heartbeat_due_;  // on steady seconds since run() started
  const core::SteadyClock::duration stream_period_;
  core::SteadyClock::time_point next_period_;
  std::uint64_t setpoints_sent_ = 0;
  std::string last_state_;

  // Last: they call back as soon as they exist.
  dds::Reader<px4::VehicleOdometry_> odometry_reader_;
  dds::Reader<px4::VehicleStatus_> status_reader_;
  dds::Reader<msg::UavSetpoint> setpoint_reader_;
};

}  // namespace tandem::bridge
