// usv_node's mission: the state machine between a goal and the thrust.
//
// Each control step takes the vessel's state and returns the thrust to
// command and the mission's state:
//
//   waiting_for_state  no vessel state yet        (the node's own state)
//   state_lost         the vessel state went stale (the node's own state)
//   idle               no goal, or it was cancelled
//   waiting_for_map    a goal, but no obstacle cloud from the UAV yet: planning
//                      waits up to wait_for_map_s, then goes on with the range
//                      scans alone
//   planning           the planner works on the first plan of the goal
//   optimising         the optimiser works on it
//   tracking           following the plan in force with the tracker
//   replanning         following it while a new plan is made or waits to take over
//   tracking_fallback  the NMPC fell back to its safe command this step
//   arrived            within the goal's tolerance: zero thrust (the hull drifts with the current)
//   aborted            no path to the goal now (planned again when the map changes)
//
// Plans come from the PlanningWorker (off this thread, or stepped by the
// caller in an in-process run). A replan begins at the tracked reference
// replan_lead_s ahead (a PlanStart set every step), so the hull does not
// jerk when it takes over; a plan ready later than that takes over at once,
// a little way along. It replans when the map changes on the remaining path
// (the worker), when the tracking error passes replan_tracking_error_m
// (here), and when the goal changes. A failed replan keeps the plan in force
// while the rest of it still clears the hull (PlanUpdate::previous_still_clear:
// the map grew into the safety margin, not onto the path); otherwise the hull
// stops (aborted) until the map changes and a plan is found.
// No DDS types: usv_node and the in-process runner drive it the same way.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <string>

#include "shared/core/otter_model.hpp"
#include "usv_node/control/current_estimator.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/goal_seeking_controller.hpp"
#include "usv_node/path_follower.hpp"
#include "usv_node/planning_worker.hpp"

namespace tandem::usv {

// The mission's state, as listed above (NodeStatus.state carries its name).
enum class MissionState {
  kWaitingForState,
  kStateLost,
  kIdle,
  kWaitingForMap,
  kPlanning,
  kOptimising,
  kTracking,
  kReplanning,
  kTrackingFallback,
  kArrived,
  kAborted,
};
const char* to_string(MissionState state);
// The state named `name` (as to_string writes it); nullopt for any other name.
std::optional<MissionState> mission_state_from_string(const std::string& name);
// States an operator should look at: the vessel's state stale, the NMPC on
// its safe command, no path to the goal.
bool is_degraded(MissionState state);

// How the plan is tracked.
enum class TrackerKind {
  kNmpc,          // the paper's NMPC
  kPid,           // its PID + line-of-sight baseline
  kPathFollower,  // look-ahead on the path only, no timing
};
const char* to_string(TrackerKind kind);  // nmpc, pid, path_follower
// Throws std::invalid_argument for a name to_string does not write.
TrackerKind tracker_from_string(const std::string& name);

struct MissionConfig {
  // The speed a goal that asks for none (cruise_speed_mps <= 0) is sailed at.
  double default_cruise_speed_mps = 1.9;
  // A replan begins where the tracked reference will be this far ahead (s):
  // about what planning and optimising take.
  double replan_lead_s = 0.05;
  // Plan again (from the hull's pose) when the tracking error passes this (m),
  // at most once per tracking_error_replan_interval_s.
  double replan_tracking_error_m = 1.5;
  double tracking_error_replan_interval_s = 2.0;
  // With a new goal and no obstacle cloud yet, wait this long for the UAV's
  // map before planning (0: plan at once).
  double wait_for_map_s = 5.0;
  // Without the UAV (its node lost) the map grows from the vessel's own
  // range scans only, which see less far: plans sail no faster than this
  // until it is back (0: no change).
  double speed_without_uav_mps = 1.2;
  // A state older than this is not predicted forward to now (s).
  double max_prediction_s = 1.0;
  TrackerKind tracker = TrackerKind::kNmpc;
  NmpcConfig nmpc;
  CurrentEstimatorConfig current_estimator;  // the current the NMPC predicts with
  PidConfig pid;
  GoalSeekingConfig goal_seeking;
  PathFollowerConfig path_following;
};

// A mission goal (from a MissionGoal message).
struct GoalRequest {
  std::uint32_t goal_id = 0;
  PlanGoal goal;
  // The speed asked for: the trajectories sail no faster (and never above
  // the planning speed); <= 0: MissionConfig::default_cruise_speed_mps.
  double cruise_speed_mps = 0.0;
  bool cancel = false;
};

// The same goal asked for again: id, cancel and every field equal. A goal
// whose content changed under the same id is a new goal (planned again).
bool same_request(const GoalRequest& a, const GoalRequest& b);

struct ControlStep {
  MissionState state = MissionState::kIdle;
  core::HullControl tau = core::HullControl::Zero();
  std::uint32_t plan_id = 0;    // the plan in force (0: none)
  bool plan_took_over = false;  // this is the first step of plan_id
  double control_time_s = 0.0;  // wall time the tracker took
  double distance_to_go_m = std::numeric_limits<double>::quiet_NaN();
  double tracking_error_m = std::numeric_limits<double>::quiet_NaN();
};

class MissionController {
 public:
  // The model and the worker must outlive the controller.
  MissionController(const MissionConfig& config, const core::OtterModel& model, PlanningWorker& planning);

  // A new goal or a cancel; thread-safe (DDS callbacks call it).
  void set_goal(const GoalRequest& goal);
  // The UAV's node lost (false) or back (true): the speed limit above.
  void set_uav_available(bool available);
  bool uav_available() const { return uav_available_; }
  // Times the reference waited for a hull that fell far behind it.
  std::uint64_t reference_waits() const { return reference_waits_; }
  // Called from step() with each plan the worker hands out, before it is
  // tracked (the node publishes it); start_time_s is set. A plan may come
  // twice: first its initial trajectory (optimisation_pending), then with
  // its optimised one, which replaces the initial one from the same start.
  void on_new_plan(std::function<void(const PlanUpdate&)> callback) { on_new_plan_ = std::move(callback); }
  // Simulated time: the first plan of a goal is waited for (up to `timeout`
  // of wall time), since the simulation does not run on while the planner works.
  void wait_for_first_plan(std::chrono::milliseconds timeout) { first_plan_wait_ = timeout; }

  // One control step: `x` is the vessel's state for mission time
  // `state_time_s`, and `now_s` is the time now (a state a little old is
  // predicted forward to now with the command in force).
  ControlStep step(const core::HullState& x, double state_time_s, double now_s);

  // The plan in force (its start_time_s is the mission time of its t = 0).
  const std::optional<PlanUpdate>& plan() const { return plan_; }
  // The mission time a replan taken from the worker waits for to take over
  // (NaN: none waits).
  double pending_start_s() const {
    return pending_ ? pending_->start_time_s : std::numeric_limits<double>::quiet_NaN();
  }
  std::uint64_t tracker_calls() const { return tracker_calls_; }
  double tracker_time_s() const { return tracker_time_s_; }

 private:
  std::uint64_t reference_waits_ = 0;
  bool uav_available_ = true;
  void take_plans(bool wait_for_first, double state_time_s);
  // The speed `goal` is sailed at: its own, else the configured default,
  // never above the planning speed.
  double cruise_speed_of(const GoalRequest& goal) const;
  // The speed `goal` asks for: its own, else the configured default.
  double asked_speed_of(const GoalRequest& goal) const;
  core::HullControl track(const core::HullState& x_now, double t_now, double cruise_mps, double tolerance_m,
                          ControlStep& out);

  MissionConfig config_;
  const core::OtterModel& model_;
  PlanningWorker& planning_;
  GoalSeekingController goal_seeking_;
  PathFollower follower_;
  NmpcTracker nmpc_;
  CurrentEstimator current_;
  PidLosTracker pid_;
  std::function<void(const PlanUpdate&)> on_new_plan_;
  std::optional<std::chrono::milliseconds> first_plan_wait_;

  mutable std::mutex goal_mutex_;
  std::optional<GoalRequest> goal_;                                // the latest goal asked for
  std::optional<GoalRequest> forwarded_;                           // the goal the worker plans for
  double goal_seen_s_ = std::numeric_limits<double>::quiet_NaN();  // when the waiting goal was first seen
  std::optional<PlanUpdate> plan_;                                 // the plan in force
  std::optional<PlanUpdate> pending_;                              // a plan waiting for its start time
  Traffic plan_traffic_;            // the plan in force's vessels, kept clear of by the NMPC
  double plan_traffic_t0_s_ = 0.0;  // the mission time of their prediction's t = 0
  core::HullControl last_tau_ = core::HullControl::Zero();
  double last_error_replan_s_ = -std::numeric_limits<double>::infinity();
  std::uint64_t tracker_calls_ = 0;
  double tracker_time_s_ = 0.0;
};

}  // namespace tandem::usv
