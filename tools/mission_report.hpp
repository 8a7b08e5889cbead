// A mission's report from its record (mission_log.hpp) and its scenario's
// world: how the mission ended (mission_outcome: the one rule every report
// uses), whether the true hull touched a true obstacle, the figures
// (core::compute_metrics on the true track against the tracked reference,
// while a plan was tracked, plus time to arrival and replans), a map plot and
// a states-and-controls plot (PNG, drawn with OpenCV), and a Markdown table.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>

#include "shared/core/hull_footprint.hpp"
#include "shared/core/metrics.hpp"
#include "shared/tracking/gospa.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "tools/mission_log.hpp"

namespace tandem::report {

struct ReportInputs {
  MissionLog log;
  const sim::World* world = nullptr;  // the true obstacles
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();  // where the mission ends (its last goal)
  double goal_tolerance_m = 2.0;
  // The hull touches an obstacle when its centre is closer than this (the
  // planner's footprint: planning.hull_half_width_m of usv_node.yaml).
  double hull_half_width_m = core::HullFootprint{}.half_width_m;
  std::string usv_node = "usv_node";  // the node whose states say whether a plan is tracked
  // Non-empty: the run was stopped before its time limit, for this reason
  // (the demo: "usv_node exited early"); a mission that did not collide,
  // arrive or abort is then aborted for it rather than timed out.
  std::string stopped_because;
  std::string title;
};

// Times in a report are mission time: seconds from the first plan's start
// (from the record's first vessel state when there is no plan), as on the
// axis of states.png.
constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

// Did the true hull touch a true obstacle: over the whole record, its
// centre's distance to the nearest true obstacle (the world at each vessel
// state's time) against the hull's half-width.
struct CollisionCheck {
  bool touched = false;
  double first_contact_s = kNotAvailable;  // mission time of the first vessel state closer than the half-width
  double min_clearance_m = std::numeric_limits<double>::infinity();  // hull centre to the nearest true obstacle
  double min_clearance_at_s = kNotAvailable;                         // mission time of that minimum
  double hull_half_width_m = 0.0;
};

// How a mission ended; one of them, in this order of precedence:
//  - collided: the true hull touched a true obstacle (CollisionCheck), whatever came after;
//  - arrived: the true hull came within the last goal's tolerance after the
//    first plan, or usv_node's last state in the record is `arrived`;
//  - aborted (reason): usv_node's last state before the record ends is one
//    in which it tracks no plan and will not without a change (`aborted`: no
//    path to the goal; `state_lost`; `idle`: no goal), or the run was stopped
//    (ReportInputs::stopped_because); the record holds no vessel state;
//  - timed out: the record ends with the mission still going.
enum class Outcome { kCollided, kArrived, kAborted, kTimedOut };

struct MissionOutcome {
  Outcome kind = Outcome::kTimedOut;
  std::string reason;           // kAborted: why
  double at_s = kNotAvailable;  // mission time: first contact, arrival, the abort or the record's end
  CollisionCheck collision;
};

// The one rule (above), from the record and the scenario's world.
MissionOutcome mission_outcome(const ReportInputs& in);
// "collided", "arrived", "aborted (<reason>)" or "timed out".
std::string outcome_text(const MissionOutcome& o);
// The outcome with its time, and for a collision the minimum clearance:
// "collided at 23.4 s (minimum clearance 0.21 m at 23.9 s)", "arrived at 35.3 s",
// "aborted (no path to the goal) at 20.1 s", "timed out at 60.0 s". It starts
// with the outcome's words (scripts/run_demo.sh reads them).
std::string outcome_line(const MissionOutcome& o);
// The collision row's value: "no (minimum clearance 1.81 m at 20.3 s)" or
// "yes, first at 23.4 s (minimum clearance 0.21 m at 23.9 s)".
std::string collision_text(const CollisionCheck& c);

struct MissionFigures {
  MissionOutcome outcome;
  // Measured while usv_node tracked a plan (tracking, replanning,
  // tracking_fallback), from the first plan to arrival: not while it was
  // aborted, idle or without the vessel's state, nor after arrival. A record
  // without usv_node's states is measured from the first plan to arrival
  // (or its end).
  core::RunMetrics metrics;
  double tracked_time_s = 0.0;  // the time measured
  bool arrived = false;         // the hull reached the goal (the outcome may still be collided)
  // First plan to the hull reaching the goal; kNotAvailable when it did not.
  double mission_time_s = kNotAvailable;
  // The mission time to arrival reports give: mission_time_s when the
  // outcome is arrived, kNotAvailable otherwise (a collision on the way too).
  double time_to_arrival_s() const { return outcome.kind == Outcome::kArrived ? mission_time_s : kNotAvailable; }
  int plans = 0;                 // distinct plan ids
  int replans = 0;               // plans after the first
  int optimised_plans = 0;       // plans tracked on an optimised trajectory
  double min_clearance_m = 0.0;  // hull centre to the nearest true obstacle, over the whole record
  std::size_t mapped_points = 0;
  // Camera frame to thrust: for each replan made because an obstacle
  // appeared on the path, from the stamp of the newest camera frame in the
  // map it was made on to its first thruster command (mission clock).
  int frame_to_command_count = 0;
  double frame_to_command_median_s = 0.0;
  double frame_to_command_max_s = 0.0;
  // usv_node's moving tracks against the simulator's moving obstacles, when
  // the record has both (tracking_scores()).
  std::optional<tracking::TrackScores> tracking;
};

// The moving-obstacle tracker scored on a record: at each tracks message, the
// confirmed moving tracks against the true moving obstacles of the nearest
// truth sample (within 0.1 s) that the UAV has seen (from the first time
// an obstacle's centre came within `seen_radius_m` of the UAV: inside its
// camera's footprint from 30 m), GOSPA with c = 5 m, p = 2. Nothing when the
// record has no tracks or no truth.
std::optional<tracking::TrackScores> tracking_scores(const MissionLog& log, double seen_radius_m = 14.0);

// Where a scenario's mission ends: its last goal change's goal, or its goal.
const sim::ScenarioGoal& final_goal(const sim::Scenario& scenario);
// A report's inputs for a record of `scenario` (which must outlive them),
// with the default hull half-width (set hull_half_width_m for another hull).
ReportInputs report_inputs(const MissionLog& log, const sim::Scenario& scenario);

// The reference being tracked at mission time t: the latest plan started at
// or before t (its optimised trajectory when it has one), sampled at
// t - start; false when no plan has started yet.
bool tracked_reference_at(const MissionLog& log, double t_s, PlanPoint& out);

MissionFigures compute_figures(const ReportInputs& in);
std::string figures_markdown(const MissionFigures& f);
// The map: true obstacles, the UAV's mapped points, the initial path and the
// optimised trajectory of the plan tracked longest, the sailed track and the
// UAV's track.
void draw_map(const ReportInputs& in, const std::string& png_path);
// x, y, psi, u, v, r, tau_u, tau_r against time: sailed and reference.
void draw_states(const ReportInputs& in, const std::string& png_path);
// map.png, states.png and metrics.md in `dir` (created); returns the figures.
MissionFigures write_report(const ReportInputs& in, const std::string& dir);

}  // namespace tandem::report
