#include "shared/core/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::core {

int GridGeometry::cell_x(double x_m) const { return static_cast<int>(std::floor((x_m - origin_x_m) / resolution_m)); }

int GridGeometry::cell_y(double y_m) const { return static_cast<int>(std::floor((y_m - origin_y_m) / resolution_m)); }

Eigen::Vector2d GridGeometry::centre(int ix, int iy) const {
  return Eigen::Vector2d(origin_x_m + (ix + 0.5) * resolution_m, origin_y_m + (iy + 0.5) * resolution_m);
}

GridGeometry GridGeometry::covering(double x_min_m, double x_max_m, double y_min_m, double y_max_m,
                                    double resolution_m) {
  GridGeometry g;
  g.origin_x_m = x_min_m;
  g.origin_y_m = y_min_m;
  g.resolution_m = resolution_m;
  g.size_x = std::max(1, static_cast<int>(std::ceil((x_max_m - x_min_m) / resolution_m - 1e-9)));
  g.size_y = std::max(1, static_cast<int>(std::ceil((y_max_m - y_min_m) / resolution_m - 1e-9)));
  return g;
}

OccupancyGrid::OccupancyGrid(const GridGeometry& geometry, const LogOddsParams& params)
    : geometry_(geometry), params_(params), log_odds_(geometry.cells(), 0.0f) {}

std::vector<std::uint8_t> OccupancyGrid::occupancy_mask() const {
  std::vector<std::uint8_t> mask(log_odds_.size());
  for (std::size_t i = 0; i < log_odds_.size(); ++i) {
    mask[i] = log_odds_[i] > params_.occupied_threshold ? 1 : 0;
  }
  return mask;
}

void OccupancyGrid::add(int ix, int iy, float delta) {
  if (!geometry_.contains(ix, iy)) return;
  float& l = log_odds_[geometry_.index(ix, iy)];
  const bool before = l > params_.occupied_threshold;
  l = std::clamp(l + delta, params_.min, params_.max);
  if ((l > params_.occupied_threshold) != before) changed_ = true;
}

void OccupancyGrid::hit(int ix, int iy) { add(ix, iy, params_.hit); }
void OccupancyGrid::miss(int ix, int iy) { add(ix, iy, params_.miss); }

void OccupancyGrid::set_occupied(int ix, int iy, bool occupied) {
  if (!geometry_.contains(ix, iy)) return;
  float& l = log_odds_[geometry_.index(ix, iy)];
  const bool before = l > params_.occupied_threshold;
  l = occupied ? params_.max : params_.min;
  if (occupied != before) changed_ = true;
}

bool OccupancyGrid::take_changed() {
  const bool was = changed_;
  changed_ = false;
  return was;
}

}  // namespace tandem::core
