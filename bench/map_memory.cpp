// What usv_node's map costs in memory per square kilometre of operating
// area: a PlanningWorker (map, distance field, planner) is made over areas of
// growing size and the process's resident memory is read after each; the
// table gives the bytes per map cell and the MiB per km^2 at the default
// resolution (0.25 m) and margin (5 m).
#include <cstdio>
#include <fstream>
#include <string>

#include "usv_node/planning_worker.hpp"

namespace {

double resident_mib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      status >> kib;
      return kib / 1024.0;
    }
    std::getline(status, key);
  }
  return 0.0;
}

}  // namespace

int main() {
  using namespace tandem;
  const core::OtterModel model;
  usv::PlanningWorkerConfig small;
  small.area = {0.0, 10.0, 0.0, 10.0};
  const double base = resident_mib();
  std::printf("| area (m) | cells | resident (MiB) | bytes per cell | MiB per km^2 |\n|---|---|---|---|---|\n");
  for (const double side : {200.0, 500.0, 1000.0}) {
    usv::PlanningWorkerConfig c;
    c.area = {0.0, side, 0.0, side / 2.0};
    const double before = resident_mib();
    auto worker = usv::PlanningWorker::synchronous(c, model);
    worker->update_vessel({10.0, 10.0, 0.0}, 0.0);
    usv::PlanGoal goal;
    goal.pose = {side - 10.0, side / 2.0 - 10.0, 0.0};
    goal.heading_free = true;
    worker->set_goal(1, goal);
    worker->step();  // one plan: the planner's grids exist too
    const double used = resident_mib() - before;
    const double cells =
        (side + 2 * c.map.margin_m) * (side / 2.0 + 2 * c.map.margin_m) / (c.map.resolution_m * c.map.resolution_m);
    const double km2 = side * side / 2.0 / 1e6;
    std::printf("| %.0f x %.0f | %.2g | %.0f | %.1f | %.0f |\n", side, side / 2.0, cells, used,
                used * 1024 * 1024 / cells, used / km2);
  }
  std::printf(
      "(process base %.0f MiB; estimate used by usv_node: %.0f bytes per cell)\n", base,
      usv::PlanningWorker::map_bytes_for({0, 1000, 0, 1000}, usv::MapConfig{}) / ((1010.0 * 1010.0) / (0.25 * 0.25)));
  return 0;
}
