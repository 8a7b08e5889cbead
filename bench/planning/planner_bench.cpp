// The lattice planner against OMPL's own planners, on every scenario of
// config/scenarios/ (t = 0 snapshot), on exactly the same problem: the same
// state space (Dubins at the Otter's radius), validity checker (the grid),
// goal region and objective (path length). The lattice has the hull's
// whole repertoire (slow turns, pivots, astern: usv_node's default); where
// its path uses any of it, the row says so.
//
// For each scenario: the lattice planner's median time over repeated calls
// (heuristic recomputed every time, as for a new goal or map; the path
// alone, compared with OMPL, and with the trajectory, for the 20 ms goal)
// and its path length L; for RRT*, Informed RRT*, BIT* (anytime, one run each) and
// RRTConnect + PathSimplifier (restarted until the budget ends): time to
// the first solution and its length, time to a path within 2 % of L, and
// the best length within the budget. Then the distance field's compute time
// on the 800 x 400 grid.
//
//   planner_bench [--budget SECONDS] [--repeats N] [--scenario NAME]
//
// OMPL's RNG is seeded (ompl::RNG::setSeed) so runs repeat.
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "shared/core/distance_field.hpp"
#include "sim/scenario.hpp"
#include "sim/world_raster.hpp"
#include "usv_node/planning/ompl_bridge.hpp"
#include "usv_node/planning/path_planner.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using tandem::usv::PathPlanner;
using tandem::usv::PlannerConfig;
using tandem::usv::PlanRequest;
using tandem::usv::PlanResult;
using Clock = std::chrono::steady_clock;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kWithin = 1.02;  // "a path within 2 % of the lattice planner's length"
constexpr double kMapResolutionM = 0.25;
constexpr std::uint32_t kSeed = 1;
constexpr const char* kScenarios[] = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
                                      "narrow_channel", "harbour",    "crossing_vessels", "random"};

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct OmplResult {
  std::string planner;
  double first_time_s = kInfinity;
  double first_length_m = kInfinity;
  double within_time_s = kInfinity;  // to a path within 2 % of the lattice length
  double best_length_m = kInfinity;
};

ob::ProblemDefinitionPtr make_problem(const ob::SpaceInformationPtr& si, const PlanRequest& r) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::State* start = si->allocState();
  tandem::usv::to_state(r.start, start);
  pdef->addStartState(start);
  si->freeState(start);
  pdef->setGoal(std::make_shared<tandem::usv::PoseGoalRegion>(si, r.goal));
  pdef->setOptimizationObjective(std::make_shared<tandem::usv::PathLengthObjective>(si));
  return pdef;
}

// An anytime planner, one run of `budget_s`, stopped early once within 2 %.
OmplResult run_anytime(const std::string& name, const ob::PlannerPtr& planner, const ob::SpaceInformationPtr& si,
                       const PlanRequest& request, double target_m, double budget_s) {
  OmplResult out;
  out.planner = name;
  auto pdef = make_problem(si, request);
  const Clock::time_point t0 = Clock::now();
  double best = kInfinity;
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost cost) {
        const double t = seconds(t0);
        if (!std::isfinite(out.first_time_s)) {
          out.first_time_s = t;
          out.first_length_m = cost.value();
        }
        best = std::min(best, cost.value());
        if (best <= target_m && !std::isfinite(out.within_time_s)) out.within_time_s = t;
      });
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerTerminationCondition ptc =
      ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(budget_s),
                                        ob::PlannerTerminationCondition([&] { return best <= target_m; }));
  planner->solve(ptc);
  if (pdef->hasExactSolution()) {
    const double length = pdef->getSolutionPath()->length();
    best = std::min(best, length);
    if (!std::isfinite(out.first_time_s)) {  // a planner that reports no intermediate solutions
      out.first_time_s = seconds(t0);
      out.first_length_m = length;
    }
  }
  out.best_length_m = best;
  return out;
}

// RRTConnect + path simplification, restarted until within 2 % or the budget ends.
OmplResult run_connect(const ob::SpaceInformationPtr& si, const PlanRequest& request, double target_m,
                       double budget_s) {
  OmplResult out;
  out.planner = "RRTConnect+simplify";
  og::PathSimplifier simplifier(si);
  const Clock::time_point t0 = Clock::now();
  while (seconds(t0) < budget_s) {
    auto pdef = make_problem(si, request);
    og::RRTConnect planner(si);
    planner.setProblemDefinition(pdef);
    planner.setup();
    const double left = budget_s - seconds(t0);
    if (planner.solve(ob::timedPlannerTerminationCondition(left)) != ob::PlannerStatus::EXACT_SOLUTION) break;
    auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
    simplifier.simplifyMax(*path);
    const double length = path->length();
    const double t = seconds(t0);
    if (!std::isfinite(out.first_time_s)) {
      out.first_time_s = t;
      out.first_length_m = length;
    }
    out.best_length_m = std::min(out.best_length_m, length);
    if (out.best_length_m <= target_m) {
      out.within_time_s = t;
      break;
    }
  }
  return out;
}

std::string ms(double s) {
  if (!std::isfinite(s)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, s < 0.01 ? "%.2f" : "%.1f", s * 1e3);
  return b;
}
std::string metres(double m) {
  if (!std::isfinite(m)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", m);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  double budget_s = 3.0;
  int repeats = 21;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--budget")) budget_s = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--scenario")) only = argv[i + 1];
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line: the table grows while it runs
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(kSeed);
  const tandem::core::OtterModel model;
  const PlannerConfig config;

  std::printf(
      "Lattice planner vs OMPL planners: same Dubins space (R from the Otter model), grid validity checker,\n"
      "goal region and path-length objective; t = 0 snapshot of each scenario; map 0.25 m.\n"
      "Lattice: median of %d calls, heuristic recomputed each call. OMPL: budget %.1f s per planner, seed %u.\n"
      "'to 2%%' = time to a path no longer than 1.02 x the lattice length L (- : not within the budget).\n\n",
      repeats, budget_s, kSeed);
  std::printf("%-17s %-20s %10s %9s %10s %9s %10s\n", "scenario", "planner", "first ms", "first m", "to 2% ms",
              "best m", "speed-up");
  std::vector<double> lattice_medians;
  int goals_met = 0, scenarios = 0;
  std::vector<double> field_times;
  int comparable = 0;
  for (const char* name : kScenarios) {
    if (!only.empty() && only != name) continue;
    const tandem::sim::Scenario scenario =
        tandem::sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
    const tandem::core::GridGeometry geometry = tandem::sim::grid_for_area(scenario.world.area, kMapResolutionM);
    const tandem::core::OccupancyGrid grid = tandem::sim::rasterize_obstacles(scenario.world.at(0.0), geometry);
    tandem::core::DistanceField field(geometry);
    for (int k = 0; k < 5; ++k) {
      const Clock::time_point t0 = Clock::now();
      field.compute(grid);
      field_times.push_back(seconds(t0));
    }
    PathPlanner planner(field, model, config);
    PlanRequest request;
    request.start = {scenario.start.x_m, scenario.start.y_m, scenario.start.psi_rad};
    request.goal.pose = {scenario.goal.pose.x_m, scenario.goal.pose.y_m, scenario.goal.pose.psi_rad};
    request.goal.heading_free = scenario.goal.heading_free;
    request.goal.tolerance_m = scenario.goal.tolerance_m;

    // Path time (what OMPL's planners are compared with: they make paths
    // only) and total time (path + the trajectory usv_node gets).
    std::vector<double> path_times, total_times;
    PlanResult result;
    for (int k = 0; k < repeats; ++k) {
      planner.map_changed();
      result = planner.plan(request);
      path_times.push_back(result.total_time_s - result.trajectory_time_s);
      total_times.push_back(result.total_time_s);
    }
    const double t_lattice = median(path_times);
    lattice_medians.push_back(median(total_times));
    ++scenarios;
    if (!result.ok()) {
      std::printf("%-17s %-20s failed: %s\n", name, "lattice", result.reason.c_str());
      continue;
    }
    const double length = result.path.length_m();
    std::printf("%-17s %-20s %10s %9s %10s %9s %10s\n", name, "TandemLattice", ms(t_lattice).c_str(),
                metres(length).c_str(), ms(t_lattice).c_str(), metres(length).c_str(), "");
    std::printf("%-17s %-20s %10s %9s\n", "", "  + trajectory", ms(median(total_times)).c_str(), "");
    // OMPL's planners sail the Dubins space (the cruise set); a lattice path
    // that also pivots, turns slowly or backs is not the same problem.
    const double beyond_cruise = result.path.length_of(tandem::usv::Manoeuvre::kSlowTurn) +
                                 result.path.length_of(tandem::usv::Manoeuvre::kPivot) +
                                 result.path.length_of(tandem::usv::Manoeuvre::kAstern);
    std::printf("%-17s %-20s %10s %9s%s\n", "", "  beyond cruise", "", metres(beyond_cruise).c_str(),
                beyond_cruise > 0.0 ? "  (not comparable with OMPL's Dubins paths)" : "");
    comparable += beyond_cruise == 0.0;

    const ob::SpaceInformationPtr& si = planner.space_information();
    const double target = kWithin * length;
    std::vector<OmplResult> runs;
    runs.push_back(run_anytime("RRT*", std::make_shared<og::RRTstar>(si), si, request, target, budget_s));
    runs.push_back(
        run_anytime("InformedRRT*", std::make_shared<og::InformedRRTstar>(si), si, request, target, budget_s));
    runs.push_back(run_anytime("BIT*", std::make_shared<og::BITstar>(si), si, request, target, budget_s));
    runs.push_back(run_connect(si, request, target, budget_s));
    double best_within = kInfinity;
    for (const OmplResult& r : runs) best_within = std::min(best_within, r.within_time_s);
    for (const OmplResult& r : runs) {
      std::printf("%-17s %-20s %10s %9s %10s %9s %10s\n", "", r.planner.c_str(), ms(r.first_time_s).c_str(),
                  metres(r.first_length_m).c_str(), ms(r.within_time_s).c_str(), metres(r.best_length_m).c_str(), "");
    }
    char speedup[64];
    if (std::isfinite(best_within)) {
      std::snprintf(speedup, sizeof speedup, "%.0fx", best_within / t_lattice);
    } else {
      std::snprintf(speedup, sizeof speedup, ">%.0fx", budget_s / t_lattice);
    }
    const bool met = (std::isfinite(best_within) ? best_within : budget_s) >= 10.0 * t_lattice;
    goals_met += met;
    std::printf("%-17s %-20s %10s %9s %10s %9s %10s\n", "", "-> lattice vs best", "", "", "", "", speedup);
  }
  const double overall = median(lattice_medians);
  std::printf("\nLattice median planning time over the scenarios (path + trajectory): %.1f ms (goal <= 20 ms: %s)\n",
              overall * 1e3, overall <= 0.020 ? "met" : "NOT met");
  std::printf("Lattice paths of the cruise set alone (the same problem as OMPL's): %d of %d scenarios\n", comparable,
              scenarios);
  std::printf("At least 10x faster than the best OMPL planner to a path within 2 %%: %d of %d scenarios%s\n", goals_met,
              scenarios, goals_met == scenarios ? "" : " (NOT met everywhere)");
  std::printf("Distance field, 800 x 400 cells (EDT, 0.25 m): median %.2f ms over %zu computes\n",
              median(field_times) * 1e3, field_times.size());
  return 0;
}
