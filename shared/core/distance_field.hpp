// Euclidean distance from every cell to the nearest occupied cell, exact
// (Felzenszwalb & Huttenlocher's two-pass squared-distance transform), in
// metres, with bilinear interpolation and its gradient for continuous
// queries (the optimiser's clearance constraint needs both).
//
// Distances are between cell centres; a cell that is occupied has distance 0.
// With no occupied cell at all, every distance is `max_distance_m`.
// Cells outside the grid count as occupied when `outside_is_occupied` (the
// edge of the operating area is a wall), else as free.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "shared/core/occupancy_grid.hpp"

namespace tandem::core {

class DistanceField {
 public:
  explicit DistanceField(const GridGeometry& geometry, double max_distance_m = 50.0, bool outside_is_occupied = true);

  // Recomputes from the grid's occupied cells (O(cells)).
  void compute(const OccupancyGrid& grid);
  // Recomputes from a mask (1 = occupied), row-major by iy then ix.
  void compute(const std::vector<std::uint8_t>& occupied_mask);

  const GridGeometry& geometry() const { return geometry_; }
  // Distance at a cell centre (metres, capped at max_distance_m).
  float cell_distance(int ix, int iy) const;
  // Bilinear interpolation between cell centres; `gradient` (optional) gets
  // d distance / d (x, y). Outside the grid: 0 (or max when outside is free).
  double distance(double x_m, double y_m, Eigen::Vector2d* gradient = nullptr) const;
  double max_distance_m() const { return max_distance_m_; }
  const std::vector<float>& data() const { return distance_m_; }

 private:
  GridGeometry geometry_;
  double max_distance_m_;
  bool outside_is_occupied_;
  std::vector<float> distance_m_;
  // Work buffers of the transform: the first pass's squared distances
  // (column by column, over the padded grid) and one column's envelope.
  std::vector<float> padded_, d_, z_;
  std::vector<int> v_;
};

}  // namespace tandem::core
