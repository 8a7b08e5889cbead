// Speed of the planner's parts (Google Benchmark): the distance field on
// the 800 x 400 grid, the obstacle-aware heuristic, and one whole plan()
// per scenario.
#include <benchmark/benchmark.h>

#include <string>

#include "shared/core/distance_field.hpp"
#include "sim/scenario.hpp"
#include "sim/world_raster.hpp"
#include "tests/usv_node/planning/planning_test_support.hpp"
#include "usv_node/planning/obstacle_heuristic.hpp"
#include "usv_node/planning/path_planner.hpp"

namespace tandem::usv {
namespace {

// The scenario maps the planner's tests use (true obstacles at 0.25 m).
using Map = test::ScenarioMap;

// The exact EDT of the 800 x 400 map (paper scenario).
void BM_DistanceField800x400(benchmark::State& state) {
  const Map map("paper");
  core::DistanceField field(map.geometry);
  for (auto _ : state) {
    field.compute(map.grid);
    benchmark::DoNotOptimize(field.data().data());
  }
  state.counters["cells"] = static_cast<double>(map.geometry.cells());
}
BENCHMARK(BM_DistanceField800x400)->Unit(benchmark::kMillisecond);

// The whole obstacle-aware heuristic (open cells + full Dijkstra), 0.5 m grid.
void BM_ObstacleHeuristicFull(benchmark::State& state) {
  const Map map("paper");
  const PlannerConfig config;
  const GridCollisionChecker checker(map.field, config.footprint.inflation_radius_m(), config.collision_min_step_m);
  ObstacleHeuristic heuristic(config.heuristic, config.penalties);
  const PlanGoal goal = map.request().goal;
  for (auto _ : state) {
    heuristic.invalidate();
    heuristic.prepare(checker, goal);
    benchmark::DoNotOptimize(heuristic.cost_to_go(0.5, 0.5));  // the far corner: the whole map
  }
}
BENCHMARK(BM_ObstacleHeuristicFull)->Unit(benchmark::kMillisecond);

// plan() from the scenario's start to its goal, heuristic recomputed.
void BM_Plan(benchmark::State& state, const char* name) {
  const Map map(name);
  PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
  const PlanRequest request = map.request();
  for (auto _ : state) {
    planner.map_changed();
    const PlanResult result = planner.plan(request);
    if (!result.ok()) state.SkipWithError(result.reason.c_str());
    benchmark::DoNotOptimize(result.path.length_m());
  }
}

int register_plans() {
  for (const char* name : test::kScenarioNames) {
    benchmark::RegisterBenchmark((std::string("BM_Plan/") + name).c_str(), BM_Plan, name)
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}
const int registered = register_plans();

}  // namespace
}  // namespace tandem::usv

BENCHMARK_MAIN();
