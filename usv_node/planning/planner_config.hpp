// Every setting of the path planner, with its default and where it comes
// from, and the loader for the YAML section that holds them (usv_node reads
// the section "planning" of config/usv_node.yaml; see README.md beside this
// file for the layout).
#pragma once

#include <string>

#include "shared/core/hull_footprint.hpp"

namespace tandem::usv {

// The OMPL state space the planner works in.
//  kDubins: the analytic expansion, the heuristic and the shortcuts sail
//    ahead (the default: reversing an Otter is slow and costly); the
//    lattice's own astern and pivot primitives (LatticeConfig) still let the
//    search back out or turn on the spot.
//  kReedsShepp: ahead and astern everywhere, the paper's option.
enum class MotionModelKind { kDubins, kReedsShepp };
const char* to_string(MotionModelKind kind);

// How the lattice's turning radius is derived from the hull model: the
// steady turn the Otter flies at the planning speed with the largest yaw
// moment its propellers allow (times `yaw_moment_fraction`).
struct TurnDerivationConfig {
  // Fraction of the largest yaw moment at the surge force that holds the
  // speed. 1.0 plans the tightest turn the hull can fly; less keeps yaw
  // authority in reserve for the tracking controller.
  double yaw_moment_fraction = 1.0;
  double simulation_step_s = 0.05;      // RK4 step (the hull's time constants are ~1 s)
  double max_settle_time_s = 300.0;     // give up on a steady state after this
  double steady_rate_tolerance = 1e-7;  // |d nu / dt| below this (SI units) counts as steady
  double speed_tolerance_mps = 1e-4;    // the bisection on the surge force stops here
  int max_bisection_steps = 60;
};

// The state lattice and its motion primitives.
struct LatticeConfig {
  int heading_bins = 72;  // 5 degree bins
  // x-y cell of the search's closed set: about half a primitive, so that a
  // step always leaves its cell (finer cells: more nodes, slower, rarely better).
  double resolution_m = 1.0;
  // Target arc length of a primitive. The tight turn turns a whole number of
  // heading bins at exactly the hull's radius, so its length is rounded to
  // the nearest multiple of (radius * bin width); the straight and the gentle
  // turns get the same length.
  double step_length_m = 2.0;  // at 1.6 m/s: 1.89 m at the Otter's 5.42 m radius (4 bins)
  bool gentle_turns = true;    // add turns of one heading bin per primitive
  // The rest of the hull's repertoire, in the same search (derived from the
  // hull model, motion_primitives.hpp); each is off at 0 / false:
  // slow tight turns: the tightest steady turn at this speed;
  double slow_turn_speed_mps = 0.8;
  // slow ahead: a straight line at this speed, expanded only when vessels
  // are predicted (a later arrival matters only against them): the search
  // may slow down and let a vessel pass instead of turning away;
  double slow_ahead_speed_mps = 0.6;
  // turns (nearly) on the spot: arcs of this radius, `pivot_bins` heading
  // bins each, at the speed that keeps the yaw rate within the hull's limit;
  double pivot_radius_m = 1.0;
  int pivot_bins = 6;
  // astern: straight, and the tightest steady turns astern, at
  // TrajectoryConfig::reverse_speed_mps (the Dubins lattice too; with
  // Reeds-Shepp every cruise primitive also has an astern twin).
  bool astern = true;
};

// Search limits and the analytic expansion.
struct SearchConfig {
  // The open list is ordered by g + weight * h. 1 is plain A* (the cheapest
  // path on the lattice, slowly); above 1 the search is greedier and the
  // path costs at most `weight` times the cheapest (weighted A*). The
  // heuristic h itself stays admissible either way.
  double heuristic_weight = 1.5;
  int max_expansions = 300000;          // a limit besides the time budget
  int termination_check_interval = 32;  // expansions between looks at the clock
  // The analytic expansion is tried every max(1, floor(h / spacing))
  // expansions, h the node's heuristic: rarely far away, at every node close in.
  double analytic_expansion_spacing_m = 3.0;
  // Heading-free goals: final headings the analytic expansion tries besides
  // those of the shortest curves to the goal point (evenly spaced).
  int goal_heading_candidates = 8;
  // At most this many candidate curves are collision-checked per attempt,
  // shortest first.
  int max_analytic_candidates_checked = 4;
  // Shortcut the found path with Dubins / Reeds-Shepp curves (path_shortcutter.hpp).
  bool shortcut_path = true;
  // Against moving vessels a state reached later is another state: the
  // closed set keeps, besides the cell and heading, how far the hull is
  // behind the cruise schedule there (the time its slow, pivot and astern
  // motions lost against the planning speed), in layers this wide, the
  // last one open-ended. Without vessels every state is in the first.
  double delay_layer_s = 2.0;
  int delay_layers = 8;
};

// The cost g, in metres sailed at the planning speed: a motion's length
// times (planning speed / its speed), so that a slow motion costs its time,
// times 1 plus the penalties below. Every penalty is >= 0 and no motion is
// faster than the planning speed, so the cost is never below the path length
// (the heuristics are lower bounds on length).
struct PenaltyConfig {
  double turn = 0.05;                 // added fraction of the length of an arc
  double turn_change = 0.10;          // added fraction when the turn flips side
  double reverse = 1.0;               // added fraction of the length driven astern
  double direction_change_m = 10.0;   // added at every change between ahead and astern
  double clearance = 0.5;             // added fraction of the length at zero clearance, ...
  double clearance_distance_m = 2.0;  // ... tapering linearly to nothing at this clearance
  // Energy: added fraction per unit of energy per metre above the cruise
  // line's (the steady thrust power over the speed, from the hull model).
  double energy = 0.5;
  // Added at every change of speed between motions, per m/s of change (the
  // time lost slowing down and speeding up again).
  double speed_change_m_per_mps = 5.0;
};

// The 2-D obstacle-aware heuristic.
struct HeuristicConfig {
  // Cell of the Dijkstra grid (a multiple of the map's is best). Finer cells
  // guide the search better through tight gaps but cost more: 0.5 m takes
  // about 4 times as long as 1 m on a 200 x 100 m map.
  double resolution_m = 1.0;
  // Charge the clearance penalty in the Dijkstra too (a lower bound of it).
  bool clearance_aware = true;
  int weight_quantum = 4;  // move weights in 1 / (5 * quantum) cell: rounding error <= 1/20 cell
};

// From path to time-parameterised trajectory.
struct TrajectoryConfig {
  double dt_s = 0.05;  // the paper's sampling period
  // Fractions of what the propellers can do: the surge acceleration at the
  // planning speed with full ahead thrust, and the deceleration of full
  // astern thrust (drag ignored, so a lower bound).
  double acceleration_fraction = 0.5;
  double deceleration_fraction = 0.5;
  double reverse_speed_mps = 0.5;  // speed astern
  double end_speed_mps = 0.0;      // speed at the end of the path (0: stop on the goal)
  double profile_step_m = 0.05;    // arc-length step of the speed profile
  // On arcs the speed keeps the course rate this fraction below the hull's
  // turn-rate limit, so that the sideslip can build up without the yaw rate
  // (course rate + sideslip rate) passing the limit.
  double yaw_rate_headroom = 0.1;
  double max_sideslip_rad = 0.6;       // search bracket of the steady-state sway solver
  int solver_iterations = 60;          // bisection steps of that solver
  double table_speed_step_mps = 0.05;  // steady-state table: speed spacing
};

// The keep-out from the predicted vessels (traffic.hpp).
struct TrafficConfig {
  double margin_m = 3.0;  // kept between the hull's disc and the vessel's, besides the uncertainty
  double sigmas = 1.0;    // k: standard deviations of the predicted position added to the keep-out
  // ... up to this: the velocity's uncertainty carried 40 s ahead (0.3 m/s
  // for a track of the clouds) would otherwise keep the hull 12 m further
  // off where a vessel may be in half a minute, which later plans, made as
  // it comes closer, know better.
  double max_uncertainty_m = 4.0;
  double horizon_s = 40.0;  // predictions further ahead are not checked
  double step_m = 0.5;      // the largest step between the points of a motion checked
  // The rules of the road (traffic.hpp): encounter thresholds and the cost
  // of the wrong side.
  double head_on_deg = 13.0;      // within this of dead ahead, on a course within this of reciprocal
  double overtaking_deg = 112.5;  // seen from the other vessel more than 22.5 deg abaft its beam
  double rules_range_m = 15.0;    // the rules' zone: this far beyond the keep-out (and either side of the track ahead)
  double rules_ahead_m = 80.0;    // crossing a give-way vessel's track this far ahead of its bow is crossing ahead
  double rules_weight = 3.0;      // a metre sailed on the wrong side costs this many metres more
  double rules_min_speed_mps = 0.3;  // a slower vessel is not under way: no encounter
  double stand_on_port_deg = 15.0;   // near a vessel stood on for, a course this far to port breaks Rule 17(c)
};

struct PlannerConfig {
  double planning_speed_mps = 1.6;  // cruise speed the turning radius is derived at
  TrafficConfig traffic;
  MotionModelKind motion_model = MotionModelKind::kDubins;
  core::HullFootprint footprint;  // the hull's half-width and safety margin
  // Escape: a start inside the safety margin (an obstacle came closer, a
  // vessel crossed, the map grew) is planned from with the clearance it has:
  // the search keeps at least the start's distance to the obstacles, never
  // less than the half-width plus this. Negative: no escape (such a start
  // fails as "start in collision").
  double escape_min_clearance_m = 0.1;
  double time_budget_s = 0.5;  // of the search in one plan() call (then: the best partial path)
  // Motions are checked at points no further apart than their clearance
  // allows, and never closer than this; the check is exact up to a
  // conservatism of sqrt(2) * min_step / 2 (0.07 m by default).
  double collision_min_step_m = 0.1;
  // OMPL's motion checks (for its own planners): state spacing in metres.
  double ompl_check_resolution_m = 0.1;
  // PathGeometric handed to OMPL: the segment ends, and states at most this
  // far apart along the path (OMPL measures the path by the Dubins curves
  // between consecutive states: these are the segments themselves, bar a
  // millimetre on gentle arcs; every state costs OMPL two curve lengths).
  double ompl_path_spacing_m = 2.0;

  TurnDerivationConfig turn;
  LatticeConfig lattice;
  SearchConfig search;
  PenaltyConfig penalties;
  HeuristicConfig heuristic;
  TrajectoryConfig trajectory;
};

// Throws std::invalid_argument naming the first setting out of range.
void validate(const PlannerConfig& config);

// Reads the keys of one YAML mapping (the "planning" section) into `config`;
// absent keys keep their value. Throws core::ConfigError naming the file, the
// key and what was expected. The caller calls finish() on the top reader.
void read_planner_config(core::ConfigReader& reader, PlannerConfig& config);

// from_file + section(section) + read_planner_config + finish(). An empty
// section name reads the whole file.
PlannerConfig load_planner_config(const std::string& yaml_path, const std::string& section = "planning");

}  // namespace tandem::usv
