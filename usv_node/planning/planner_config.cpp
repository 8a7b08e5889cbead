#include "usv_node/planning/planner_config.hpp"

#include <cmath>
#include <stdexcept>

#include "shared/core/config_reader.hpp"

namespace tandem::usv {

namespace {

// Accepted ranges: wide enough for any sensible setting, narrow enough to
// catch a unit mistake (a speed in knots, a margin in centimetres).
constexpr double kMaxSpeedMps = 3.0;  // the Otter's top speed is 3.09 m/s
constexpr double kMaxDistanceM = 100.0;
constexpr double kMaxTimeS = 60.0;
constexpr int kMinHeadingBins = 72;  // 5 degrees or finer
constexpr int kMaxHeadingBins = 720;
constexpr double kMaxPenalty = 100.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("PlannerConfig: " + what);
}

}  // namespace

const char* to_string(MotionModelKind kind) { return kind == MotionModelKind::kDubins ? "dubins" : "reeds_shepp"; }

void validate(const PlannerConfig& c) {
  require(c.planning_speed_mps > 0.0 && c.planning_speed_mps <= kMaxSpeedMps, "planning_speed_mps must be in (0, 3]");
  core::validate(c.footprint);
  require(c.time_budget_s > 0.0, "time_budget_s must be positive");
  require(c.collision_min_step_m > 0.0, "collision_min_step_m must be positive");
  require(c.ompl_check_resolution_m > 0.0, "ompl_check_resolution_m must be positive");
  require(c.ompl_path_spacing_m > 0.0, "ompl_path_spacing_m must be positive");
  require(c.turn.yaw_moment_fraction > 0.0 && c.turn.yaw_moment_fraction <= 1.0,
          "turn.yaw_moment_fraction must be in (0, 1]");
  require(c.turn.simulation_step_s > 0.0 && c.turn.max_settle_time_s > c.turn.simulation_step_s,
          "turn: simulation_step_s must be positive and below max_settle_time_s");
  require(c.turn.steady_rate_tolerance > 0.0 && c.turn.speed_tolerance_mps > 0.0 && c.turn.max_bisection_steps > 0,
          "turn: tolerances and max_bisection_steps must be positive");
  require(c.lattice.heading_bins >= kMinHeadingBins && c.lattice.heading_bins <= kMaxHeadingBins,
          "lattice.heading_bins must be in [72, 720]");
  require(c.lattice.resolution_m > 0.0, "lattice.resolution_m must be positive");
  require(c.lattice.step_length_m > 0.0, "lattice.step_length_m must be positive");
  require(c.lattice.slow_turn_speed_mps >= 0.0 && c.lattice.slow_turn_speed_mps < c.planning_speed_mps,
          "lattice.slow_turn_speed_mps must be in [0, planning_speed_mps) (0: no slow turns)");
  require(c.lattice.slow_ahead_speed_mps >= 0.0 && c.lattice.slow_ahead_speed_mps < c.planning_speed_mps,
          "lattice.slow_ahead_speed_mps must be in [0, planning_speed_mps) (0: no slow ahead)");
  require(c.search.delay_layer_s > 0.0 && c.search.delay_layers >= 1,
          "search.delay_layer_s must be > 0 and search.delay_layers >= 1");
  require(c.lattice.pivot_radius_m >= 0.0 && c.lattice.pivot_bins >= 1,
          "lattice.pivot_radius_m must be >= 0 (0: no pivots) and lattice.pivot_bins >= 1");
  require(c.search.heuristic_weight >= 1.0, "search.heuristic_weight must be >= 1");
  require(c.search.max_expansions > 0 && c.search.termination_check_interval > 0,
          "search: max_expansions and termination_check_interval must be positive");
  require(c.search.analytic_expansion_spacing_m > 0.0, "search.analytic_expansion_spacing_m must be positive");
  require(c.search.goal_heading_candidates >= 0 && c.search.max_analytic_candidates_checked > 0,
          "search: goal_heading_candidates >= 0, max_analytic_candidates_checked > 0");
  const PenaltyConfig& p = c.penalties;
  require(p.turn >= 0.0 && p.turn_change >= 0.0 && p.reverse >= 0.0 && p.direction_change_m >= 0.0 &&
              p.clearance >= 0.0 && p.energy >= 0.0 && p.speed_change_m_per_mps >= 0.0,
          "penalties must be >= 0 (the heuristics rely on it)");
  require(p.clearance_distance_m > 0.0, "penalties.clearance_distance_m must be positive");
  require(c.heuristic.resolution_m > 0.0, "heuristic.resolution_m must be positive");
  require(c.heuristic.weight_quantum >= 1, "heuristic.weight_quantum must be >= 1");
  const TrajectoryConfig& t = c.trajectory;
  require(t.dt_s > 0.0, "trajectory.dt_s must be positive");
  require(t.acceleration_fraction > 0.0 && t.acceleration_fraction <= 1.0 && t.deceleration_fraction > 0.0 &&
              t.deceleration_fraction <= 1.0,
          "trajectory: acceleration and deceleration fractions must be in (0, 1]");
  require(t.reverse_speed_mps > 0.0 && t.reverse_speed_mps <= kMaxSpeedMps,
          "trajectory.reverse_speed_mps must be in (0, 3]");
  require(t.end_speed_mps >= 0.0 && t.end_speed_mps <= c.planning_speed_mps,
          "trajectory.end_speed_mps must be in [0, planning_speed_mps]");
  require(t.profile_step_m > 0.0 && t.table_speed_step_mps > 0.0 && t.solver_iterations > 0,
          "trajectory: profile_step_m, table_speed_step_mps and solver_iterations must be positive");
  require(t.yaw_rate_headroom >= 0.0 && t.yaw_rate_headroom < 1.0, "trajectory.yaw_rate_headroom must be in [0, 1)");
  require(t.max_sideslip_rad > 0.0 && t.max_sideslip_rad < 1.5, "trajectory.max_sideslip_rad must be in (0, 1.5)");
}

void read_planner_config(core::ConfigReader& reader, PlannerConfig& config) {
  PlannerConfig c = config;                                 // `config` is left alone when a value is rejected
  reader.read("planning_speed_mps", c.planning_speed_mps);  // ranges of these: validate()
  std::string model = to_string(c.motion_model);
  reader.read("motion_model", model, core::one_of({"dubins", "reeds_shepp"}));
  c.motion_model = model == "dubins" ? MotionModelKind::kDubins : MotionModelKind::kReedsShepp;
  core::read_hull_footprint(reader, c.footprint);
  reader.read("escape_min_clearance_m", c.escape_min_clearance_m, core::in_range(-1.0, kMaxDistanceM));
  reader.read("time_budget_s", c.time_budget_s, core::in_range(1e-4, kMaxTimeS));
  reader.read("collision_min_step_m", c.collision_min_step_m, core::in_range(1e-3, 1.0));
  reader.read("ompl_check_resolution_m", c.ompl_check_resolution_m, core::in_range(1e-3, 1.0));
  reader.read("ompl_path_spacing_m", c.ompl_path_spacing_m, core::in_range(1e-2, 10.0));

  auto turn = reader.section("turn");
  turn.read("yaw_moment_fraction", c.turn.yaw_moment_fraction, core::in_range(0.05, 1.0));
  turn.read("simulation_step_s", c.turn.simulation_step_s, core::in_range(1e-3, 0.2));
  turn.read("max_settle_time_s", c.turn.max_settle_time_s, core::in_range(1.0, 3600.0));

  auto lattice = reader.section("lattice");
  lattice.read("heading_bins", c.lattice.heading_bins, core::in_range(kMinHeadingBins, kMaxHeadingBins));
  lattice.read("resolution_m", c.lattice.resolution_m, core::in_range(0.05, 5.0));
  lattice.read("step_length_m", c.lattice.step_length_m, core::in_range(0.1, 20.0));
  lattice.read("gentle_turns", c.lattice.gentle_turns);
  lattice.read("slow_turn_speed_mps", c.lattice.slow_turn_speed_mps, core::in_range(0.0, kMaxSpeedMps));
  lattice.read("slow_ahead_speed_mps", c.lattice.slow_ahead_speed_mps, core::in_range(0.0, kMaxSpeedMps));
  lattice.read("pivot_radius_m", c.lattice.pivot_radius_m, core::in_range(0.0, 20.0));
  lattice.read("pivot_bins", c.lattice.pivot_bins, core::in_range(1, 360));
  lattice.read("astern", c.lattice.astern);

  auto search = reader.section("search");
  search.read("heuristic_weight", c.search.heuristic_weight, core::in_range(1.0, 10.0));
  search.read("max_expansions", c.search.max_expansions, core::positive<int>());
  search.read("analytic_expansion_spacing_m", c.search.analytic_expansion_spacing_m, core::in_range(0.01, 1000.0));
  search.read("goal_heading_candidates", c.search.goal_heading_candidates, core::in_range(0, 360));
  search.read("max_analytic_candidates_checked", c.search.max_analytic_candidates_checked, core::in_range(1, 400));
  search.read("shortcut_path", c.search.shortcut_path);
  search.read("delay_layer_s", c.search.delay_layer_s, core::in_range(0.01, 600.0));
  search.read("delay_layers", c.search.delay_layers, core::in_range(1, 64));

  auto traffic = reader.section("traffic");
  traffic.read("margin_m", c.traffic.margin_m, core::in_range(0.0, 100.0));
  traffic.read("sigmas", c.traffic.sigmas, core::in_range(0.0, 10.0));
  traffic.read("max_uncertainty_m", c.traffic.max_uncertainty_m, core::in_range(0.0, 1000.0));
  traffic.read("horizon_s", c.traffic.horizon_s, core::in_range(0.0, 600.0));
  traffic.read("step_m", c.traffic.step_m, core::in_range(0.05, 5.0));
  traffic.read("head_on_deg", c.traffic.head_on_deg, core::in_range(0.0, 90.0));
  traffic.read("overtaking_deg", c.traffic.overtaking_deg, core::in_range(90.0, 180.0));
  traffic.read("rules_range_m", c.traffic.rules_range_m, core::in_range(0.0, 200.0));
  traffic.read("rules_weight", c.traffic.rules_weight, core::in_range(0.0, 100.0));
  traffic.read("rules_ahead_m", c.traffic.rules_ahead_m, core::in_range(0.0, 1000.0));
  traffic.read("stand_on_port_deg", c.traffic.stand_on_port_deg, core::in_range(0.0, 180.0));

  auto penalties = reader.section("penalties");
  penalties.read("turn", c.penalties.turn, core::in_range(0.0, kMaxPenalty));
  penalties.read("turn_change", c.penalties.turn_change, core::in_range(0.0, kMaxPenalty));
  penalties.read("reverse", c.penalties.reverse, core::in_range(0.0, kMaxPenalty));
  penalties.read("direction_change_m", c.penalties.direction_change_m, core::in_range(0.0, 1000.0));
  penalties.read("clearance", c.penalties.clearance, core::in_range(0.0, kMaxPenalty));
  penalties.read("clearance_distance_m", c.penalties.clearance_distance_m, core::in_range(0.01, kMaxDistanceM));
  penalties.read("energy", c.penalties.energy, core::in_range(0.0, kMaxPenalty));
  penalties.read("speed_change_m_per_mps", c.penalties.speed_change_m_per_mps, core::in_range(0.0, 1000.0));

  auto heuristic = reader.section("heuristic");
  heuristic.read("resolution_m", c.heuristic.resolution_m, core::in_range(0.05, 5.0));
  heuristic.read("clearance_aware", c.heuristic.clearance_aware);

  auto trajectory = reader.section("trajectory");
  trajectory.read("dt_s", c.trajectory.dt_s, core::in_range(1e-3, 1.0));
  trajectory.read("acceleration_fraction", c.trajectory.acceleration_fraction, core::in_range(0.01, 1.0));
  trajectory.read("deceleration_fraction", c.trajectory.deceleration_fraction, core::in_range(0.01, 1.0));
  trajectory.read("reverse_speed_mps", c.trajectory.reverse_speed_mps);
  trajectory.read("end_speed_mps", c.trajectory.end_speed_mps);
  trajectory.read("yaw_rate_headroom", c.trajectory.yaw_rate_headroom);

  try {
    validate(c);  // the rules that tie several keys together
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError(reader.file() + ": " + e.what());
  }
  config = c;
}

PlannerConfig load_planner_config(const std::string& yaml_path, const std::string& section) {
  core::ConfigReader reader = core::ConfigReader::from_file(yaml_path);
  PlannerConfig config;
  if (section.empty()) {
    read_planner_config(reader, config);
    reader.finish();
  } else {
    core::ConfigReader part = reader.section(section);
    read_planner_config(part, config);
    part.finish();  // unknown keys inside the section only
  }
  return config;
}

}  // namespace tandem::usv
