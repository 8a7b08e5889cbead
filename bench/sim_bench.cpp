// Simulator speed without rendering: hull steps, whole-world steps, and the
// range sensor, on the paper-like scenario.
#include <benchmark/benchmark.h>

#include "sim/hull_plant.hpp"
#include "sim/range_sensor.hpp"
#include "sim/scenario.hpp"
#include "sim/uav_plant.hpp"

namespace tandem::sim {
namespace {

const Scenario& paper() {
  static const Scenario s = load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  return s;
}

// One 0.01 s hull step: propellers, disturbances, RK4 of the Otter model.
void BM_HullPlantStep(benchmark::State& state) {
  const core::OtterModel model;
  DisturbanceConfig d;
  d.wind.mean_speed_mps = 5.0;
  d.wind.gust_stddev_mps = 1.0;
  d.waves.significant_height_m = 0.3;
  d.current.mean_world_mps = Eigen::Vector2d(0.1, 0.05);
  HullPlant plant(model, HullPlantConfig{}, d, 1);
  plant.command(core::HullControl(120.0, 5.0), 1e12);
  for (auto _ : state) {
    plant.advance(0.01);
    benchmark::DoNotOptimize(plant.state());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["realtime_x"] = benchmark::Counter(0.01 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HullPlantStep);

// One 0.01 s step of hull and UAV together (what the simulator does between
// sensor outputs).
void BM_HullAndUavStep(benchmark::State& state) {
  const core::OtterModel model;
  HullPlant plant(model, HullPlantConfig{}, DisturbanceConfig{}, 1);
  UavPlant uav(UavPlantConfig{}, 1);
  plant.command(core::HullControl(120.0, 5.0), 1e12);
  UavSetpointCommand sp;
  sp.position_ned_m = Eigen::Vector3d(50, 20, -30);
  uav.set_setpoint(sp);
  for (auto _ : state) {
    plant.advance(0.01);
    uav.advance(0.01);
    benchmark::DoNotOptimize(uav.position_ned_m());
  }
  state.counters["realtime_x"] = benchmark::Counter(0.01 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HullAndUavStep);

// One 181-beam scan against the paper scenario's ~43 obstacles.
void BM_RangeScan(benchmark::State& state) {
  RangeSensor sensor(RangeSensorConfig{}, 1);
  const WorldSnapshot snap = paper().world.at(0.0);
  core::HullState x = core::HullState::Zero();
  x << paper().start.x_m, paper().start.y_m, 0.0, 0.0, 0.0, 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(sensor.scan(snap, x));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RangeScan);

}  // namespace
}  // namespace tandem::sim

BENCHMARK_MAIN();
