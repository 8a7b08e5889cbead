// usv_node: the vessel's mind over DDS.
//
// UsvNode wires the middleware-free libraries to the topics: VesselState,
// ObstacleCloud, RangeScan and MissionGoal come in (each checked before it
// is used, input_validation.hpp), the PlanningWorker fuses the map and plans
// off the control thread, the MissionController answers each vessel state
// with thrust, and ThrusterCommand, Trajectory (the plans) and NodeStatus go
// out. On wall time the control loop runs on a fixed period; on simulated
// time (time_source: sim) every new vessel state is one control step.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "MissionGoal.h"
#include "ObstacleCloud.h"
#include "RangeScan.h"
#include "ThrusterCommand.h"
#include "Trajectory.h"
#include "VesselState.h"
#include "shared/core/clock.hpp"
#include "shared/core/latest_sample.hpp"
#include "shared/core/otter_model.hpp"
#include "shared/core/rejection_counter.hpp"
#include "shared/core/schedule.hpp"
#include "shared/dds/mission_clock.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "usv_node/goal_arbiter.hpp"
#include "usv_node/input_validation.hpp"
#include "usv_node/mission_controller.hpp"
#include "usv_node/planning_worker.hpp"
#include "usv_node/state_file.hpp"
#include "usv_node/usv_messages.hpp"
#include "usv_node/usv_node_config.hpp"

namespace tandem::usv {

class UsvNode {
 public:
  explicit UsvNode(const UsvNodeConfig& config);

  // The control loop, until SIGINT / SIGTERM or `run_for_s` (0: no limit);
  // logs the summary and returns the exit code.
  int run(double run_for_s);

 private:
  using TakenState = core::LatestSample<core::HullState>::Taken;

  // The topics' callbacks (on Fast DDS's threads).
  void on_vessel_state(const msg::VesselState& state);
  void on_goal(const msg::MissionGoal& goal);
  void on_cloud(const msg::ObstacleCloud& cloud);
  void on_scan(const msg::RangeScan& scan);
  void on_peer(const std::string& node_name, bool up);
  void refuse(core::RejectionCounter& counter, const char* what, const char* reason);

  // The control thread's steps.
  void restore_state();
  // The goals that came in, through the rules; `state_stamp_ns`: the vessel
  // state's stamp, the time on simulated time before the first Clock.
  void handle_goals(std::uint64_t state_stamp_ns);
  void take_goal(const StampedGoal& goal);
  bool settled();
  void use_area(const OperatingArea& area);
  OperatingArea cloud_area() const;
  void save_state();
  TakenState take_state();
  // Until the next control step is due (wall time only).
  void wait_for_next_step(core::Ticker& ticker, bool state_fresh);
  void handle_uav_news();
  void control_step(const TakenState& taken);
  void set_state(MissionState state);
  void publish_command(const TakenState& taken);
  void publish_plan(const PlanUpdate& update);
  void publish_cancel();
  void log_progress(const core::HullState& x);
  void publish_heartbeat();
  void publish_tracks();
  void log_summary() const;

  UsvNodeConfig config_;
  bool sim_time_;
  core::OtterModel model_;
  PlanningWorker planning_;
  MissionController mission_;

  dds::Participant participant_;
  core::SystemClock wall_clock_;
  std::unique_ptr<dds::MissionClock> mission_clock_;  // on simulated time only
  const core::Clock& clock_;                          // the one stamps come from
  dds::Heartbeat heartbeat_;
  dds::Writer<msg::ThrusterCommand> thrust_writer_;
  dds::Writer<msg::Trajectory> plan_writer_;
  dds::Writer<msg::ObstacleTracks> tracks_writer_;
  msg::ObstacleTracks tracks_msg_;
  std::uint64_t tracks_version_ = 0;
  std::string tracks_rejections_ = "none";
  PlanMessages plan_messages_;
  GoalArbiter goals_;                               // the control thread's: which goal is in force
  std::optional<StateFile> state_file_;             // what is kept across restarts (when configured)
  std::optional<std::uint32_t> cancel_to_publish_;  // a cancel taken: its empty plan pair goes out
  std::uint32_t plan_logged_ = 0;                   // the last plan whose outcome was logged
  std::string failure_logged_;                      // the last failed attempt's outcome logged since
  msg::ThrusterCommand command_;

  // The control loop's view.
  core::LatestSample<core::HullState> vessel_;
  ControlStep out_;
  std::optional<MissionState> state_;  // the state last logged and published
  double distance_to_go_m_;
  double tracking_error_m_;
  double frame_to_command_s_;  // the newest camera frame in the map to the first command of a plan
  core::Schedule progress_due_;
  core::Schedule heartbeat_due_;
  core::Stopwatch since_start_;

  // Written by the callbacks.
  core::RejectionCounter clouds_refused_{cloud_refusal_reasons()};
  core::RejectionCounter goals_refused_;
  mutable std::mutex area_mutex_;
  OperatingArea cloud_area_;  // the area clouds are checked against (the map's)
  std::mutex incoming_goals_mutex_;
  std::vector<StampedGoal> incoming_goals_;  // checked, waiting for the control thread's rules
  std::uint64_t goals_taken_ = 0;            // the control thread's
  std::uint64_t goals_repeated_ = 0;         // the sample held, delivered again
  bool settled_ = false;                     // the first goals may be decided on (settled())
  int goal_writers_seen_ = 0;
  double settle_until_s_ = 0.0;
  std::atomic<std::uint64_t> goals_for_other_vehicles_{0};  // on a shared domain: not ours, not refused
  std::atomic<std::uint64_t> clouds_accepted_{0};           // counted on arrival (the worker fuses them later)
  std::atomic<int> uav_news_{0};                            // 0 nothing new, 1 back, 2 lost
  std::atomic<bool> uav_marked_lost_{false};
  std::atomic<bool> cloud_while_lost_logged_{false};
  // How old the clouds are when they arrive (the camera frame's stamp to
  // here: rendering or exposure, transport, the UAV's perception).
  mutable std::mutex cloud_age_mutex_;
  double cloud_age_sum_s_ = 0.0;
  double cloud_age_max_s_ = 0.0;
  std::uint64_t cloud_ages_ = 0;

  // Last: they call back as soon as they exist.
  dds::PeerMonitor peers_;
  dds::Reader<msg::VesselState> state_reader_;
  dds::Reader<msg::MissionGoal> goal_reader_;
  dds::Reader<msg::ObstacleCloud> cloud_reader_;
  dds::Reader<msg::RangeScan> scan_reader_;
};

}  // namespace tandem::usv
