// Shared helpers of the planning tests (header-only, so that no source is
// compiled into two test executables).
#pragma once

#include <memory>
#include <string>

#include "shared/core/distance_field.hpp"
#include "shared/core/occupancy_grid.hpp"
#include "sim/scenario.hpp"
#include "sim/world_raster.hpp"
#include "usv_node/planning/path_planner.hpp"

namespace tandem::usv::test {

inline constexpr const char* kScenarioNames[] = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
                                                 "narrow_channel", "harbour",    "crossing_vessels", "random"};
inline constexpr double kMapResolutionM = 0.25;

inline std::string scenario_path(const std::string& name) {
  return std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

// A scenario's map at t = 0 (moving boats frozen where they start).
struct ScenarioMap {
  sim::Scenario scenario;
  sim::WorldSnapshot snapshot;
  core::GridGeometry geometry;
  core::OccupancyGrid grid;
  core::DistanceField field;

  explicit ScenarioMap(const std::string& name)
      : scenario(sim::load_scenario(scenario_path(name))),
        snapshot(scenario.world.at(0.0)),
        geometry(sim::grid_for_area(scenario.world.area, kMapResolutionM)),
        grid(sim::rasterize_obstacles(snapshot, geometry)),
        field(geometry) {
    field.compute(grid);
  }
  ScenarioMap(const ScenarioMap&) = delete;  // planners point at `field`
  ScenarioMap& operator=(const ScenarioMap&) = delete;

  PlanRequest request() const {
    PlanRequest r;
    r.start = {scenario.start.x_m, scenario.start.y_m, scenario.start.psi_rad};
    r.goal.pose = {scenario.goal.pose.x_m, scenario.goal.pose.y_m, scenario.goal.pose.psi_rad};
    r.goal.heading_free = scenario.goal.heading_free;
    r.goal.tolerance_m = scenario.goal.tolerance_m;
    return r;
  }
};

// An empty map (only the area's edge is a wall).
struct OpenWater {
  core::GridGeometry geometry;
  core::OccupancyGrid grid;
  core::DistanceField field;

  explicit OpenWater(double size_x_m = 200.0, double size_y_m = 100.0)
      : geometry(core::GridGeometry::covering(0.0, size_x_m, 0.0, size_y_m, kMapResolutionM)),
        grid(geometry),
        field(geometry) {
    field.compute(grid);
  }
  OpenWater(const OpenWater&) = delete;
  OpenWater& operator=(const OpenWater&) = delete;
  // Marks an axis-aligned box occupied and recomputes the field.
  void add_box(double x0_m, double x1_m, double y0_m, double y1_m) {
    for (int iy = geometry.cell_y(y0_m); iy <= geometry.cell_y(y1_m); ++iy) {
      for (int ix = geometry.cell_x(x0_m); ix <= geometry.cell_x(x1_m); ++ix) grid.set_occupied(ix, iy, true);
    }
    field.compute(grid);
  }
};

}  // namespace tandem::usv::test
