// Mapping and planning off the control thread.
//
// The worker owns the USV's map and planner and runs them on a thread of its
// own: callers hand it obstacle clouds, range scans, the vessel's latest
// state and the goal, and collect finished plans from a mailbox. On wall
// time the control loop never waits for it (on simulated time the first
// plan of a goal is waited for, MissionController::wait_for_first_plan). It
// plans when
//  - a new goal arrives,
//  - the map changed and the remaining path now runs closer to an obstacle
//    than the inflation radius (an obstacle appeared on it), or
//  - the last attempt failed and the map has changed since (a failed replan
//    keeps the plan before it while that still clears the hull), or
//  - the caller asks (request_replan: usv_node does when the tracking error
//    passes its threshold).
// After a successful plan it optimises the planner's trajectory against the
// hull dynamics (the paper's GOP; `optimise`), on the same thread, and the
// update carries both: the initial trajectory and the optimised one, which
// is the one to track when the optimiser found a feasible trajectory. On its
// own threads (and with initial_first) the worker hands out the initial trajectory first (an update
// with optimisation_pending), so a new obstacle is avoided without waiting
// for the optimiser; the optimiser runs on a second thread, on a copy of the
// distance field, and the complete update of the same plan follows (unless
// a newer plan came first: then it is dropped). Mapping and planning never
// wait for the optimiser.
// No DDS types: usv_node converts messages into these inputs.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "shared/core/otter_model.hpp"
#include "shared/tracking/measurements.hpp"
#include "shared/tracking/tracker.hpp"
#include "usv_node/map_fusion.hpp"
#include "usv_node/operating_area.hpp"
#include "usv_node/optimisation/trajectory_optimiser.hpp"
#include "usv_node/planning/path_planner.hpp"

namespace tandem::usv {

// What moves, apart from what stands still: the clouds' clusters (and the
// range scans, when asked) go to a multi-target tracker (shared/tracking); the points of
// clusters that belong to a moving track stay out of the static map. The
// planner keeps clear of the moving tracks where they will be when the hull
// gets there (predict: planning/traffic.hpp); without the prediction their
// footprints, swept ahead along their velocity, are occupied in the
// distance field instead (until the next cloud), a wall down the lane a
// vessel is about to sail. Either way no trail is left.
struct MovingObstacleConfig {
  bool enabled = true;  // the tracker runs (and its tracks go out)
  // Keep the moving tracks apart from the static map (their points out of
  // the grid, their swept footprints in the distance field; false: every
  // cluster is mapped, the tracker running and publishing all the same).
  bool keep_apart = true;
  double keep_out_lead_s = 10.0;  // without predict: a moving footprint reaches this far ahead along its velocity ...
  double vessel_clear_m = 0.5;    // ... but ends this much more than a hull radius short of the vessel
  double min_extent_m = 2.0;      // and is at least this long and wide (a track seen by scans only has none)
  // A scan's return this close to a moving footprint (swept scan_lead_s
  // ahead, for the scan being newer than the track; keep_out_lead_s
  // without predict) is not a static hit.
  double scan_margin_m = 1.0;
  double scan_lead_s = 1.0;
  // When a track is flagged moving, the cells its clusters hit in the last
  // this many seconds are freed in the static map.
  double forget_history_s = 15.0;
  // The planner keeps out of where each moving track will be when the hull
  // gets there (its prediction at constant velocity: planning/traffic.hpp),
  // and a plan whose rest a new prediction crosses is replanned.
  bool predict = true;
  // Range scans into the tracker too (off: they only map, and their returns
  // on moving tracks are dropped). Off by default: seen from the moving
  // vessel the near side of a long wall moves with it and reads as a moving
  // track, and scans are fresher than the clouds (camera frames arrive some
  // 0.3 s old), so a cloud after a scan would be out of the tracker's order.
  bool track_scans = false;
  tracking::TrackerConfig tracker;
  tracking::MeasurementConfig measurements;
};

struct PlanningWorkerConfig {
  OperatingArea area;
  MapConfig map;
  PlannerConfig planner;
  bool optimise = true;  // run the trajectory optimiser after each plan
  OptimiserConfig optimiser;
  // On the worker's own threads: hand out the initial trajectory at once and
  // optimise on a second thread (else each plan goes out optimised). Off on
  // simulated time, where the optimiser's wall time would let the
  // simulation run past most results.
  bool initial_first = true;
  std::size_t max_queued_inputs = 16;  // older clouds / scans are dropped beyond this
  double path_check_spacing_m = 0.25;  // sampling of the remaining path for the replan check
  // After the same failure again, the map changes to wait for before the
  // next attempt double up to this (a cloud at 10 Hz changes the map each time).
  int max_retry_map_changes = 32;
  MovingObstacleConfig moving;
};

// Where and when a new plan should begin while one is being tracked: the
// tracked reference a little ahead (usv_node sets it every control step), so
// that the new plan takes over from the state the hull will be in, without a
// jump.
struct PlanStart {
  Pose2 pose;
  double surge_mps = 0.0;
  double time_s = 0.0;  // the mission time that pose is for
};

// What the worker is doing (for the node's state).
enum class WorkerPhase { kIdle, kPlanning, kOptimising };

struct PlanUpdate {
  std::uint32_t plan_id = 0;  // +1 per plan found; 0: the attempt failed
  // The mission time the trajectories' t = 0 stands for (from the PlanStart
  // it was planned from); NaN: from the vessel's pose when asked, at once.
  double start_time_s = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t goal_id = 0;
  // Why it was planned: "new goal", "obstacle on path", "map changed" (a
  // failed plan's map changed), or the reason a caller gave: "tracking
  // error", "UAV lost", "UAV back".
  std::string trigger;
  PlanResult result;
  // The optimiser's result on result.trajectory (absent: optimisation off or
  // the plan failed). Only an ok() result is a trajectory to track.
  std::optional<OptimiserResult> optimised;
  // The stamp of the newest obstacle cloud in the map it was planned on (0:
  // none): a camera frame's stamp, the start of its way to the thrusters.
  std::uint64_t map_stamp_ns = 0;
  double clearance_min_m = 0.0;  // smallest distance to a mapped obstacle along the path
  // A failed replan while a plan is in force: true when the rest of that
  // plan still clears every mapped obstacle by the hull's half-width (it may
  // cut into the safety margin), so it may be followed on while the worker
  // plans again at the next map change.
  bool previous_still_clear = false;
  // The other vessels it was planned against, predicted from the
  // trajectories' t = 0: the optimiser and the tracker keep clear of them too.
  std::vector<PredictedVessel> vessels;

  // The initial trajectory only: the optimiser is still at work on it, and
  // an update of the same plan_id with its result follows.
  bool optimisation_pending = false;

  bool has_optimised() const { return optimised.has_value() && optimised->ok(); }
  // The trajectory to track: the optimised one when feasible, else the initial one.
  const Trajectory& tracked() const { return has_optimised() ? optimised->trajectory : result.trajectory; }
};

struct WorkerStats {
  std::uint64_t clouds = 0;
  std::uint64_t scans = 0;
  std::uint64_t dropped_inputs = 0;
  std::uint64_t plans = 0;
  std::uint64_t failed_plans = 0;
  double last_plan_time_s = 0.0;
  std::uint64_t optimisations = 0;
  std::uint64_t failed_optimisations = 0;  // no feasible trajectory: the initial one is tracked
  double last_optimisation_time_s = 0.0;
  std::uint64_t tracks = 0;  // live tracks (tentative and confirmed)
  std::uint64_t confirmed_tracks = 0;
  std::uint64_t moving_tracks = 0;
  std::uint64_t moving_points = 0;       // cloud points kept out of the static map (on moving tracks)
  std::uint64_t moving_cells_freed = 0;  // occupied cells freed when their track was flagged moving
  // Refusals by reason, every reason from the start (at zero): clusters and
  // scan segments the tracker's measurement extractor refused
  // (MeasurementExtractor::rejection_reasons), and frames or measurements
  // the tracker refused (MultiTargetTracker::rejection_reasons).
  std::map<std::string, std::uint64_t> measurements_refused;
  std::map<std::string, std::uint64_t> tracker_refused;
};

// The tracker's view of a range scan (its time in seconds from the stamp).
tracking::Scan tracking_scan_of(const ScanInput& scan);

// The tracker's tracks after one sensor frame.
struct TrackSnapshot {
  std::uint64_t version = 0;  // +1 per frame the tracker took
  double t_s = 0.0;           // the frame's time (mission clock, s)
  std::vector<tracking::Track> tracks;
  std::string rejections;  // the tracker's and the extractor's refusals ("none")
};

class PlanningWorker {
 public:
  PlanningWorker(const PlanningWorkerConfig& config, const core::OtterModel& model);
  ~PlanningWorker();
  PlanningWorker(const PlanningWorker&) = delete;
  PlanningWorker& operator=(const PlanningWorker&) = delete;

  void add_cloud(CloudInput cloud);
  void add_scan(ScanInput scan);
  void update_vessel(const Pose2& pose, double surge_mps);
  // Plans made from now on begin at `start` (cleared: from the vessel's pose).
  void set_plan_start(const PlanStart& start);
  void clear_plan_start();
  WorkerPhase phase() const {
    return planning_ ? WorkerPhase::kPlanning : optimising_ ? WorkerPhase::kOptimising : WorkerPhase::kIdle;
  }
  // A new goal (the same goal again plans again). Its trajectories sail no
  // faster than `cruise_speed_mps` (infinity: the planning speed, the top
  // speed of every trajectory).
  void set_goal(std::uint32_t goal_id, const PlanGoal& goal,
                double cruise_speed_mps = std::numeric_limits<double>::infinity());
  // Plans again for the current goal at the next step, with `reason` as the
  // trigger, from the vessel's pose (not from a PlanStart).
  void request_replan(const std::string& reason);
  // Plans from now on sail no faster than `max_speed_mps` (infinity: the
  // planning speed); a change replans the current goal, with `reason` as
  // the trigger, from the plan start (the hull slows along its own path).
  void set_speed_limit(double max_speed_mps, const std::string& reason);
  void cancel_goal();

  // The operating area a goal brings: the map (and with it the planner) is
  // made anew over it at the worker's next step, empty, when it differs from
  // the area in use. map_bytes_for() is what a map over an area costs.
  void set_area(const OperatingArea& area);
  OperatingArea area() const;
  static double map_bytes_for(const OperatingArea& area, const MapConfig& map);

  // The id the next plan found gets (ids increase by one per plan found);
  // set before the first goal to continue the numbering of an earlier run.
  std::uint32_t next_plan_id() const { return next_plan_id_; }
  void set_next_plan_id(std::uint32_t id) { next_plan_id_ = id; }

  // The newest plan not yet taken.
  std::optional<PlanUpdate> take_plan();
  // The same, waiting up to `timeout` for one (on simulated time the node
  // waits for the first plan of a goal instead of letting the simulation
  // run on while the planner works).
  std::optional<PlanUpdate> wait_for_plan(std::chrono::milliseconds timeout);
  // Whether a plan waits to be taken, waiting until `until` for one (it
  // stays in the mailbox).
  bool plan_waiting_by(std::chrono::steady_clock::time_point until);
  WorkerStats stats() const;
  // The newest tracks (version 0: none yet).
  TrackSnapshot tracks() const;
  // The map, between steps of a synchronous worker only (tests): the
  // worker's thread owns it.
  const ObstacleMap& map() const { return *map_; }
  // The top speed of every trajectory (PlannerConfig::planning_speed_mps).
  double planning_speed_mps() const { return config_.planner.planning_speed_mps; }
  // The vessels `plan` was made against, with the margin a plan already made
  // keeps to (Traffic::relaxed; none for a plan that spent the margin).
  Traffic traffic_of(const PlanUpdate& plan) const;
  // Runs mapping and planning once on the caller's thread (tests, the
  // in-process runner); the worker thread is not started then.
  static std::unique_ptr<PlanningWorker> synchronous(const PlanningWorkerConfig& config, const core::OtterModel& model);
  void step();

 private:
  PlanningWorker(const PlanningWorkerConfig& config, const core::OtterModel& model, bool start_thread);
  void loop();
  void optimiser_loop();
  // The worker's thread: a map (and planner) over the area set_area asked for.
  void apply_new_area();
  void make_planners();
  // Optimises `update`'s initial trajectory on `field` and fills update.optimised.
  void optimise(PlanUpdate& update, const core::DistanceField& field) const;
  void count_optimisation(const OptimiserResult& result);
  bool remaining_path_blocked() const;
  // Smallest distance from the rest of current_'s path (from the sample
  // closest to the vessel) to a mapped obstacle.
  double remaining_path_distance_m() const;
  // The worker's thread: one cloud or scan into the tracker and the map.
  void take_cloud(const CloudInput& cloud);
  // Before a track is flagged moving its clusters are mapped; when it is
  // flagged, the cells they hit in the last forget_history_s are freed
  // (but those a static cluster of the same cloud hits): a vessel leaves
  // no trail from the seconds before the tracker knew it moved.
  void remember_track_cells(const CloudInput& cloud, const std::vector<tracking::Measurement>& measurements,
                            const tracking::UpdateResult& result, double t_s);
  void forget_cells_of_new_moving_tracks(const CloudInput& still);
  void take_scan(ScanInput scan);
  void publish_tracks(double t_s);
  std::vector<std::vector<Eigen::Vector2d>> moving_footprints(double lead_s) const;
  // The confirmed moving tracks predicted to the mission time t_s (a plan's
  // start), or at the tracker's newest frame where t_s is not later.
  std::vector<PredictedVessel> predicted_vessels(double t_s) const;
  // Whether a vessel predicted from the newest frame comes within half the
  // traffic margin of the rest of the plan in force (timed from the hull's
  // place on it).
  bool remaining_path_crossed_by_traffic() const;
  Traffic traffic_of(const PlanResult& result, std::vector<PredictedVessel> vessels) const;

  PlanningWorkerConfig config_;
  const core::OtterModel& model_;
  // Touched by the worker only; made anew when the operating area changes.
  std::unique_ptr<ObstacleMap> map_;
  std::unique_ptr<PathPlanner> planner_;
  std::optional<OperatingArea> new_area_;  // guarded by mutex_: set_area's, for the next step
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable plan_ready_;
  std::deque<CloudInput> clouds_;
  std::deque<ScanInput> scans_;
  std::optional<Pose2> vessel_;
  std::optional<PlanStart> plan_start_;
  std::atomic<bool> planning_{false};    // the worker thread is planning
  std::atomic<bool> optimising_{false};  // the optimiser works (or has a plan waiting)
  double surge_mps_ = 0.0;
  std::optional<std::pair<std::uint32_t, PlanGoal>> goal_;
  double goal_cruise_mps_ = std::numeric_limits<double>::infinity();  // the goal's speed
  bool goal_changed_ = false;
  std::string replan_reason_;  // non-empty: a replan asked for
  double speed_limit_mps_ = std::numeric_limits<double>::infinity();
  std::string speed_limit_reason_;  // non-empty: the limit changed, replan from the plan start
  std::optional<PlanUpdate> mailbox_;
  WorkerStats stats_;
  bool stop_ = false;
  // Worker-thread state.
  std::optional<PlanUpdate> current_;
  bool last_failed_ = false;
  std::uint64_t traffic_checked_version_ = 0;  // the tracks frame the plan in force was last checked against
  std::uint64_t newest_cloud_ns_ = 0;
  struct TrackCells {
    double t_s = 0.0;
    std::vector<std::pair<int, int>> cells;  // (ix, iy) its cluster's points hit
  };
  std::map<std::uint64_t, std::deque<TrackCells>> track_cells_;  // by track id, while not moving
  std::vector<std::uint64_t> moving_ids_;                        // sorted: the tracks moving after the last cloud
  tracking::MeasurementExtractor extractor_;
  tracking::MultiTargetTracker tracker_;
  TrackSnapshot tracks_;                 // guarded by mutex_
  std::optional<Pose2> vessel_at_step_;  // the worker's thread: the vessel's pose this step
  std::atomic<std::uint32_t> next_plan_id_{1};
  bool goal_has_plan_ = false;  // the worker's thread: a plan was found for the current goal
  // The worker's thread: after a failed attempt, the map changes seen and
  // the number to wait for before the next attempt (doubling while it fails
  // the same way).
  int map_changes_since_failure_ = 0;
  int retry_after_map_changes_ = 1;
  std::optional<PlanStatus> last_failure_status_;
  bool async_optimiser_ = false;  // its own thread, initial trajectories first
  // The optimiser's job: the newest plan to optimise, on its map.
  struct OptimiserJob {
    PlanUpdate update;
    std::shared_ptr<const core::DistanceField> field;
  };
  std::optional<OptimiserJob> job_;   // guarded by mutex_
  std::uint32_t latest_plan_id_ = 0;  // guarded by mutex_: the newest plan handed out
  std::condition_variable job_ready_;
  std::thread thread_;
  std::thread optimiser_thread_;
};

}  // namespace tandem::usv
