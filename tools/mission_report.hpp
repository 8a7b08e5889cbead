// A mission's report from its record (mission_log.hpp) and its scenario's
// world: the figures (core::compute_metrics on the true track against the
// tracked reference, plus mission time, replans, arrival), a map plot and a
// states-and-controls plot (PNG, drawn with OpenCV), and a Markdown table.
#pragma once

#include <Eigen/Core>
#include <string>

#include "shared/core/metrics.hpp"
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
  std::string title;
};

struct MissionFigures {
  core::RunMetrics metrics;  // over the mission: first plan to arrival (or the end)
  bool arrived = false;
  double mission_time_s = 0.0;
  int plans = 0;                 // distinct plan ids
  int replans = 0;               // plans after the first
  int optimised_plans = 0;       // plans tracked on an optimised trajectory
  double min_clearance_m = 0.0;  // hull centre to the nearest true obstacle
  std::size_t mapped_points = 0;
  // Camera frame to thrust: for each replan made because an obstacle
  // appeared on the path, from the stamp of the newest camera frame in the
  // map it was made on to its first thruster command (mission clock).
  int frame_to_command_count = 0;
  double frame_to_command_median_s = 0.0;
  double frame_to_command_max_s = 0.0;
};

// Where a scenario's mission ends: its last goal change's goal, or its goal.
const sim::ScenarioGoal& final_goal(const sim::Scenario& scenario);
// A report's inputs for a record of `scenario` (which must outlive them).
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
