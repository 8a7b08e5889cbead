// The true obstacles drawn into an occupancy grid: the map a perfect sensor
// would give. For tests, benchmarks and the ground-truth experiment variant.
#pragma once

#include "shared/core/occupancy_grid.hpp"
#include "sim/world.hpp"

namespace tandem::sim {

// A cell is occupied when its centre lies inside an obstacle footprint.
core::OccupancyGrid rasterize_obstacles(const WorldSnapshot& world, const core::GridGeometry& geometry);

// The grid covering a world's operating area.
core::GridGeometry grid_for_area(const Area& area, double resolution_m);

}  // namespace tandem::sim
