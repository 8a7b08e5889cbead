// optimiser_bench [max_time_s] [scenario...]: per scenario and algorithm,
// the optimiser's status, time, evaluations and cost (warm start -> result).
// lbfgs is the optimiser as configured by default (exact adjoint gradient,
// its own 0.2 s time-out; the time is the median of 5 runs); the ablation
// rows solve the same problem with max_time_s (default 1 s) and no
// evaluation limit: lbfgs_finite_difference (central differences, 2n
// rollouts per gradient) and subplex (derivative-free).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "shared/core/distance_field.hpp"
#include "sim/scenario.hpp"
#include "sim/world_raster.hpp"
#include "usv_node/optimisation/trajectory_optimiser.hpp"
#include "usv_node/planning/path_planner.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  const double max_time_s = argc > 1 ? std::atof(argv[1]) : 1.0;
  std::vector<std::string> names;
  for (int i = 2; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty()) {
    names = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
             "narrow_channel", "harbour",    "crossing_vessels", "random"};
  }
  const usv::OptimiserAlgorithm algorithms[] = {usv::OptimiserAlgorithm::kLbfgs,
                                                usv::OptimiserAlgorithm::kLbfgsFiniteDifference,
                                                usv::OptimiserAlgorithm::kSubplex};
  std::printf(
      "| scenario | samples | algorithm | status | time ms | evaluations | cost warm start | cost result | min "
      "clearance m |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : names) {
    const sim::Scenario sc = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
    const core::GridGeometry geometry = sim::grid_for_area(sc.world.area, 0.25);
    const core::OccupancyGrid grid = sim::rasterize_obstacles(sc.world.at(0.0), geometry);
    core::DistanceField field(geometry);
    field.compute(grid);
    core::OtterModel model;
    usv::PlannerConfig pc;
    usv::PathPlanner planner(field, model, pc);
    usv::PlanRequest r;
    r.start = {sc.start.x_m, sc.start.y_m, sc.start.psi_rad};
    r.goal.pose = {sc.goal.pose.x_m, sc.goal.pose.y_m, sc.goal.pose.psi_rad};
    r.goal.heading_free = sc.goal.heading_free;
    r.goal.tolerance_m = sc.goal.tolerance_m;
    r.time_budget_s = 2.0;
    const usv::PlanResult plan = planner.plan(r);
    if (!plan.ok() || plan.trajectory.size() < 2) {
      std::printf("| %s | - | - | plan failed | | | | | |\n", name.c_str());
      continue;
    }
    const usv::TrajectoryPoint& p = plan.trajectory.front();
    core::HullState x0;
    x0 << p.x_m, p.y_m, p.psi_rad, p.u_mps, p.v_mps, p.r_radps;
    for (usv::OptimiserAlgorithm a : algorithms) {
      usv::OptimiserConfig config;
      config.algorithm = a;
      const bool ablation = a != usv::OptimiserAlgorithm::kLbfgs;
      if (ablation) {
        config.max_time_s = max_time_s;
        config.max_evaluations = 100000000;
      }
      usv::TrajectoryOptimiser opt(model, config);
      usv::OptimiserResult res;
      std::vector<double> times;
      for (int rep = 0; rep < (ablation ? 1 : 5); ++rep) {
        res = opt.optimise(plan.trajectory, x0, &field, pc.footprint.inflation_radius_m());
        times.push_back(res.solve_time_s);
      }
      std::sort(times.begin(), times.end());
      res.solve_time_s = times[times.size() / 2];
      std::printf("| %s | %zu | %s | %s | %.1f | %d | %.4g | %.4g | %.3f |\n", name.c_str(), plan.trajectory.size(),
                  usv::to_string(a), usv::to_string(res.status), res.solve_time_s * 1e3, res.iterations,
                  res.cost_reference, res.cost_optimised, res.feasibility.min_clearance_m);
      std::fflush(stdout);
    }
  }
  return 0;
}
