// SimNode: the world as a DDS participant (the body of sim_node).
//
// It simulates the scenario's obstacles, the Otter, the UAV, the UAV's camera
// and the USV's range sensor, publishes what real sensors would, and takes
// the USV's thruster commands and the UAV's setpoints. One step of the loop:
// log the obstacles that came or went and publish the goal changes that are
// due, publish the sensors' view of this time, (lockstep) wait for the USV's
// answer to it, take the latest commands, advance the world by one step.
//
// Two modes: in real time the loop runs at a fixed wall-clock rate (times
// real_time_factor); in lockstep each step waits for the USV's command to the
// last state, so the pair runs as fast as both can go. With the Otter's or
// PX4's interface emulated, the vessel's state and commands (or the UAV's)
// go through the emulation instead of Tandem's own topics, as on the real
// vehicles.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "shared/core/clock.hpp"
#include "shared/core/otter_model.hpp"
#include "shared/core/schedule.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "sim/otter_emulator.hpp"
#include "sim/px4_emulator.hpp"
#include "sim/scenario.hpp"
#include "sim/sim_messages.hpp"
#include "sim/sim_node_config.hpp"
#include "sim/sim_node_runtime.hpp"
#include "sim/simulation.hpp"

namespace tandem::sim {

class SimNode {
 public:
  // Creates the DDS entities and the emulations, publishes the scenario's
  // first goal (when sim_node stands in for the operator) and logs the
  // scenario. The loop starts with run().
  explicit SimNode(const SimNodeConfig& config);
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  // The loop, until SIGINT / SIGTERM, `run_for_s` wall seconds (0: no limit)
  // or the config's duration_s of simulated time; then logs the summary.
  // Returns the exit code.
  int run(double run_for_s);

 private:
  // What the DDS callbacks hand to the simulation thread.
  struct Inputs {
    std::mutex mutex;
    std::condition_variable command_arrived;
    std::optional<msg::ThrusterCommand> thrust;
    std::uint64_t thrust_stamp_ns = 0;
    std::optional<UavSetpointCommand> setpoint;
    std::uint64_t thrust_rx = 0;
    std::uint64_t setpoint_rx = 0;
  };

  // DDS callbacks (on DDS threads).
  void on_thrust_command(const msg::ThrusterCommand& command);
  void on_uav_setpoint(const msg::UavSetpoint& setpoint);

  // Set-up, before the loop.
  void start_emulators();
  void log_scenario() const;
  void wait_for_usv();

  // One step of the loop; the steps' parts, at simulated time t_s (the
  // sensors' data stamped stamp_ns).
  void step();
  void log_obstacle_changes(double t_s);
  void publish_goal_changes(double t_s);
  void publish_goal(std::uint32_t goal_id, const ScenarioGoal& goal);
  void on_goal(const msg::MissionGoal& goal, const eprosima::fastdds::dds::SampleInfo& info);
  void withdraw_superseded_goal();
  void wait_for_goal_acknowledgement();
  void publish_sensors(double t_s, std::uint64_t stamp_ns);
  void publish_vessel_state();
  void publish_uav(double t_s);
  void publish_clock(double t_s);
  void publish_scan();
  void publish_ground_truth();
  void publish_true_tracks();
  void publish_camera(double t_s, std::uint64_t stamp_ns);
  void publish_otter_state();
  void wait_for_answer(std::uint64_t stamp_ns);
  void take_commands();
  void take_otter_command();
  void advance();

  // Reporting.
  void publish_heartbeat();
  std::uint64_t camera_frames_tx() const;
  void log_emulator_summaries() const;
  void log_summary(double wall_s) const;

  const SimNodeConfig config_;
  const bool lockstep_;
  const double step_s_;  // simulated seconds per step
  const core::SystemClock wall_clock_;
  SimulationClock clock_;
  const core::OtterModel model_;
  Simulation simulation_;

  dds::Participant participant_;
  dds::Heartbeat heartbeat_;
  dds::PeerMonitor peers_;
  dds::Writer<msg::VesselState> state_writer_;
  dds::Writer<msg::VesselState> true_state_writer_;
  dds::Writer<msg::UavState> uav_writer_;
  dds::Writer<msg::CameraFrame> camera_writer_;
  dds::Writer<msg::RangeScan> scan_writer_;
  dds::Writer<msg::Clock> clock_writer_;
  dds::Writer<msg::ObstacleTracks> tracks_true_writer_;  // the moving obstacles' truth, at the camera rate
  // The scenario's goals: one writer among others on the goal topic. Once
  // another writer's newer goal (or cancel) is seen it is withdrawn, so a
  // late joiner never reads a superseded scenario goal; a later goal change
  // of the scenario makes it again.
  std::optional<dds::Writer<msg::MissionGoal>> goal_writer_;
  std::uint64_t scenario_goal_stamp_ns_ = 0;            // the last goal the scenario published
  std::atomic<std::uint64_t> newest_other_goal_ns_{0};  // the newest goal from another writer
  // Only when asked for: with DDS Security, obstacle clouds are the UAV's to publish.
  std::optional<dds::Writer<msg::ObstacleCloud>> truth_writer_;

  Inputs inputs_;  // before the readers, whose callbacks fill it
  dds::Reader<msg::ThrusterCommand> thrust_reader_;
  dds::Reader<msg::UavSetpoint> setpoint_reader_;
  dds::Reader<msg::MissionGoal> goal_reader_;

  // With PX4's topics emulated the UAV's state and setpoints go through them
  // (px4_bridge carries them to and from Tandem's), as on the real drone.
  std::unique_ptr<Px4Emulator> px4_;
  // With the Otter's interface emulated the vessel's navigation state and
  // commands go through it (otter_bridge carries them), as on the real vessel.
  std::unique_ptr<OtterEmulator> otter_;

  // The scenario's goal changes, published as the simulation time passes them
  // (only when sim_node stands in for the operator).
  GoalChangeSchedule goal_changes_;
  // The obstacles that come or go, and whether each was there at the last step (for the log).
  std::vector<std::pair<std::size_t, bool>> timed_obstacles_;

  // Real time only: renders off the simulation thread (after the simulation
  // and the camera writer it uses).
  std::optional<CameraWorker> camera_;
  core::Schedule camera_due_;
  core::Schedule scan_due_;
  core::Schedule truth_due_;
  core::Schedule tracks_true_due_;
  std::uint64_t frame_index_ = 0;
  std::uint64_t lockstep_timeouts_ = 0;
  std::uint64_t last_thrust_stamp_ns_ = 0;
  core::SteadyClock::time_point next_heartbeat_;

  // Reused messages.
  msg::VesselState state_msg_;
  msg::VesselState true_msg_;
  msg::ObstacleTracks tracks_true_msg_;
  msg::UavState uav_msg_;
  msg::RangeScan scan_msg_;
  msg::CameraFrame frame_msg_;
  msg::Clock clock_msg_;
  msg::ObstacleCloud truth_msg_;
};

}  // namespace tandem::sim
