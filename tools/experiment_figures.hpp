// Figures of the experiment runner's method comparison (PNG, drawn with
// OpenCV like the mission report's): the tracks of several methods' runs of
// one scenario and seed on one map, and the states and controls of runs that
// differ in their tracker against time.
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "tools/mission_log.hpp"

namespace tandem::report {

// One method's run of the same scenario and seed.
struct MethodRun {
  std::string method;  // e.g. "LOP", "GP+LOP", "GOP+LOP", "GOP+LP"
  MissionLog log;
};

// The paper's trajectory comparison: the scenario's true obstacles (grey; those
// that appear later lighter, where they appear; a moving one where it is at
// the start, its path thin), start and final goal (report::final_goal, its
// tolerance circle), and each run's sailed track (vessel samples) in its own
// colour with a legend naming the method. Zoomed to the region the tracks,
// start and goal cover plus a margin, equal scale on both axes, east (y) to
// the right and north (x) up as draw_map does. Throws std::runtime_error when
// the PNG cannot be written.
void draw_method_comparison(const sim::Scenario& scenario, const std::vector<MethodRun>& runs, const std::string& title,
                            const std::string& png_path);

// The paper's tracker comparison (execution states and controls of PID against
// NMPC): six panels against mission time from each run's first plan until
// usv_node reports arrival (or the record ends): surge speed u, yaw rate r,
// heading psi (unwrapped), tracking error (distance to the tracked reference
// at the same time, report::tracked_reference_at), thrust tau_u and yaw
// moment tau_r (the commands); one colour per run, the first run's reference
// thin in grey under u, r and psi. Throws std::runtime_error when the PNG
// cannot be written.
void draw_tracker_comparison(const std::vector<MethodRun>& runs, const std::string& title, const std::string& png_path);

}  // namespace tandem::report
