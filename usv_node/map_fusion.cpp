#include "usv_node/map_fusion.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::usv {

ObstacleMap::ObstacleMap(double x_min_m, double x_max_m, double y_min_m, double y_max_m, const MapConfig& config)
    : grid_(core::GridGeometry::covering(x_min_m - config.margin_m, x_max_m + config.margin_m,
                                         y_min_m - config.margin_m, y_max_m + config.margin_m, config.resolution_m),
            config.log_odds),
      field_(grid_.geometry(), config.max_distance_m, true),
      cloud_stamp_(grid_.geometry().cells(), 0) {
  if (config.geofence) {
    const core::GridGeometry& g = grid_.geometry();
    outside_area_.assign(g.cells(), 0);
    for (int iy = 0; iy < g.size_y; ++iy) {
      for (int ix = 0; ix < g.size_x; ++ix) {
        const Eigen::Vector2d c = g.centre(ix, iy);
        const bool inside = c.x() >= x_min_m && c.x() <= x_max_m && c.y() >= y_min_m && c.y() <= y_max_m;
        outside_area_[g.index(ix, iy)] = inside ? 0 : 1;
      }
    }
  }
  compute_field();
}

void ObstacleMap::compute_field() {
  if (outside_area_.empty() && moving_cells_.empty()) {
    field_.compute(grid_);
    return;
  }
  std::vector<std::uint8_t> mask = grid_.occupancy_mask();
  for (std::size_t i = 0; i < outside_area_.size(); ++i) mask[i] |= outside_area_[i];
  for (std::size_t i : moving_cells_) mask[i] = 1;
  field_.compute(mask);
}

namespace {
// Calls cell(ix, iy) for every cell whose centre lies inside the polygon
// (even-odd rule, scan-converted row by row).
template <class Cell>
void for_each_cell_in(const core::GridGeometry& g, const std::vector<Eigen::Vector2d>& polygon, Cell&& cell) {
  if (polygon.size() < 3) return;
  double y_lo = polygon[0].y(), y_hi = polygon[0].y();
  for (const auto& v : polygon) {
    y_lo = std::min(y_lo, v.y());
    y_hi = std::max(y_hi, v.y());
  }
  const int iy0 = std::max(0, g.cell_y(y_lo)), iy1 = std::min(g.size_y - 1, g.cell_y(y_hi));
  std::vector<double> crossings;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double yc = g.centre(0, iy).y();
    crossings.clear();
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[j];
      if ((a.y() > yc) != (b.y() > yc)) {
        crossings.push_back(a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
      }
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const int ix0 = std::max(0, static_cast<int>(std::ceil((crossings[k] - g.origin_x_m) / g.resolution_m - 0.5)));
      const int ix1 = std::min(g.size_x - 1,
                               static_cast<int>(std::floor((crossings[k + 1] - g.origin_x_m) / g.resolution_m - 0.5)));
      for (int ix = ix0; ix <= ix1; ++ix) cell(ix, iy);
    }
  }
}
}  // namespace

void ObstacleMap::set_moving_obstacles(const std::vector<std::vector<Eigen::Vector2d>>& footprints) {
  const core::GridGeometry& g = grid_.geometry();
  std::vector<std::size_t> cells;
  for (const auto& f : footprints) for_each_cell_in(g, f, [&](int ix, int iy) { cells.push_back(g.index(ix, iy)); });
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  if (cells == moving_cells_) return;
  moving_cells_ = std::move(cells);
  moving_changed_ = true;
}

void ObstacleMap::add_cloud(const CloudInput& cloud) {
  const core::GridGeometry& g = grid_.geometry();
  ++cloud_counter_;
  for (const auto& p : cloud.points_m) {
    const int ix = g.cell_x(p.x()), iy = g.cell_y(p.y());
    if (!g.contains(ix, iy)) continue;
    std::uint32_t& stamp = cloud_stamp_[g.index(ix, iy)];
    if (stamp == cloud_counter_) continue;  // one hit per cell per cloud
    stamp = cloud_counter_;
    grid_.hit(ix, iy);
  }
  for_each_cell_in(g, cloud.observed_region_m, [&](int ix, int iy) {
    if (cloud_stamp_[g.index(ix, iy)] != cloud_counter_) grid_.miss(ix, iy);
  });
}

void ObstacleMap::trace_ray(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool hit_at_end) {
  const core::GridGeometry& g = grid_.geometry();
  int x = g.cell_x(from.x()), y = g.cell_y(from.y());
  const int x1 = g.cell_x(to.x()), y1 = g.cell_y(to.y());
  const int dx = std::abs(x1 - x), dy = -std::abs(y1 - y);
  const int sx = x < x1 ? 1 : -1, sy = y < y1 ? 1 : -1;
  int err = dx + dy;
  while (x != x1 || y != y1) {
    grid_.miss(x, y);
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
  if (hit_at_end) {
    grid_.hit(x1, y1);
  } else {
    grid_.miss(x1, y1);
  }
}

void ObstacleMap::add_scan(const ScanInput& scan) {
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = scan.heading_rad + scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const float r = scan.ranges_m[i];
    const bool hit = std::isfinite(r);
    if (!hit && !std::isinf(r)) continue;  // NaN: no information
    const double length = hit ? static_cast<double>(r) : scan.range_max_m;
    trace_ray(scan.origin_m, scan.origin_m + length * dir, hit);
  }
}

bool ObstacleMap::update_distance_field() {
  const bool grid_changed = grid_.take_changed();
  if (!grid_changed && !moving_changed_) return false;
  moving_changed_ = false;
  compute_field();
  ++version_;
  return true;
}

}  // namespace tandem::usv
