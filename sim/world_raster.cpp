#include "sim/world_raster.hpp"

#include <algorithm>

namespace tandem::sim {

core::GridGeometry grid_for_area(const Area& area, double resolution_m) {
  return core::GridGeometry::covering(area.x_min_m, area.x_max_m, area.y_min_m, area.y_max_m, resolution_m);
}

core::OccupancyGrid rasterize_obstacles(const WorldSnapshot& world, const core::GridGeometry& g) {
  core::OccupancyGrid grid(g);
  for (const auto& prism : world.prisms()) {
    // Only the cells under the footprint's bounding box can be inside it.
    const int x0 = std::max(0, g.cell_x(prism.bounds.min().x()));
    const int x1 = std::min(g.size_x - 1, g.cell_x(prism.bounds.max().x()));
    const int y0 = std::max(0, g.cell_y(prism.bounds.min().y()));
    const int y1 = std::min(g.size_y - 1, g.cell_y(prism.bounds.max().y()));
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        if (point_in_polygon(prism.vertices_m, g.centre(ix, iy))) grid.set_occupied(ix, iy, true);
      }
    }
  }
  grid.take_changed();
  return grid;
}

}  // namespace tandem::sim
