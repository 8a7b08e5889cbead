// The simulated UAV behind PX4's own DDS topics, as a PX4 autopilot with its
// uXRCE-DDS bridge would show it: vehicle_odometry and vehicle_status out
// (best-effort, transient-local, microsecond stamps on PX4's clock, local
// NED around PX4's origin), offboard_control_mode, trajectory_setpoint and
// vehicle_command in. With it, sim_node publishes no tandem/uav/state and
// takes no tandem/uav/setpoint: px4_bridge does, as on the real drone.
//
// Px4ModeLogic is the part of PX4's commander that Tandem depends on:
//   - it starts armed and hovering in position mode (the pilot has taken off
//     and hands over);
//   - it enters offboard on a set-mode command only while the offboard
//     heartbeat arrives (position control) and a setpoint has come;
//   - in offboard it flies the newest trajectory setpoint (NaN position:
//     hold);
//   - when the heartbeat stops for offboard_loss_timeout_s (PX4's
//     COM_OF_LOSS_T) it fails safe to hold (loiter) where it is, and stays
//     there until offboard is asked for again.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "shared/dds/px4_topics.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "sim/uav_plant.hpp"

namespace tandem::sim {

struct Px4EmulatorConfig {
  std::string px4_namespace;  // as PX4's uXRCE-DDS client's -n
  // Where PX4's local origin lies in the simulator's world NED.
  Eigen::Vector3d local_origin_in_world_m = Eigen::Vector3d::Zero();
  double boot_time_s = 37.0;             // PX4's clock at the simulation's start (it booted earlier)
  double offboard_loss_timeout_s = 1.0;  // COM_OF_LOSS_T
  double status_period_s = 0.2;          // vehicle_status
};

// PX4's mode logic on the simulation's clock (seconds).
class Px4ModeLogic {
 public:
  explicit Px4ModeLogic(const Px4EmulatorConfig& config) : config_(config) {}

  void on_heartbeat(double t_s, const dds::px4::OffboardControlMode_& heartbeat);
  void on_setpoint(double t_s, const dds::px4::TrajectorySetpoint_& setpoint);
  // Returns true when the command was accepted.
  bool on_command(double t_s, const dds::px4::VehicleCommand_& command);

  // Advances the mode logic to `t_s` and returns what the position
  // controller follows now, in the world frame (`position_world` and `yaw`:
  // where the vehicle is, for a hold that starts now).
  UavSetpointCommand step(double t_s, const Eigen::Vector3d& position_world, double yaw_rad);

  bool armed() const { return armed_; }
  std::uint8_t nav_state() const { return nav_state_; }
  std::uint8_t nav_state_user_intention() const { return user_intention_; }
  double nav_state_since_s() const { return nav_state_since_s_; }
  std::uint64_t commands_denied() const { return commands_denied_; }
  std::uint64_t offboard_losses() const { return offboard_losses_; }

 private:
  bool heartbeat_fresh(double t_s) const;
  void set_nav_state(std::uint8_t state, double t_s);

  Px4EmulatorConfig config_;
  bool armed_ = true;
  std::uint8_t nav_state_ = 2;  // position mode
  std::uint8_t user_intention_ = 2;
  double nav_state_since_s_ = 0.0;
  std::optional<double> last_heartbeat_s_;
  bool heartbeat_position_ = false;
  std::optional<dds::px4::TrajectorySetpoint_> setpoint_;
  std::optional<UavSetpointCommand> hold_;  // where a hold (position mode or failsafe) keeps it
  std::uint64_t commands_denied_ = 0, offboard_losses_ = 0;
};

// The logic on DDS, on sim_node's participant.
class Px4Emulator {
 public:
  Px4Emulator(dds::Participant& participant, const Px4EmulatorConfig& config);

  // Publishes the vehicle's odometry (and its status when due) at
  // simulation time `t_s`, then returns the setpoint the plant follows.
  UavSetpointCommand step(double t_s, const UavPlant& uav);

  struct Stats {
    std::uint64_t heartbeats_rx = 0, setpoints_rx = 0, commands_rx = 0, commands_accepted = 0;
    std::uint64_t offboard_losses = 0, odometry_tx = 0;
    std::uint8_t nav_state = 0;
    bool armed = false;
  };
  Stats stats() const;

 private:
  std::uint64_t px4_us(double t_s) const;

  Px4EmulatorConfig config_;
  dds::Px4Topics topics_;
  mutable std::mutex mutex_;
  Px4ModeLogic logic_;
  double now_s_ = 0.0;  // the simulation time of the last step (the callbacks' clock)
  Stats stats_;
  double next_status_s_ = 0.0;
  dds::Writer<dds::px4::VehicleOdometry_> odometry_writer_;
  dds::Writer<dds::px4::VehicleStatus_> status_writer_;
  std::unique_ptr<dds::Reader<dds::px4::OffboardControlMode_>> heartbeat_reader_;
  std::unique_ptr<dds::Reader<dds::px4::TrajectorySetpoint_>> setpoint_reader_;
  std::unique_ptr<dds::Reader<dds::px4::VehicleCommand_>> command_reader_;
};

}  // namespace tandem::sim
