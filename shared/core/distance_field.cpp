#include "shared/core/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::core {

namespace {
constexpr float kInfinity = 1e20f;

// 1-D squared distance transform (Felzenszwalb & Huttenlocher 2012) over the
// finite entries of f only: d[q] = min over p with f[p] < kInfinity of
// (q - p)^2 + f[p], kInfinity where f has no finite entry. Skipping the
// entries the cap made infinite leaves fewer parabolas in the envelope.
void transform_1d(const float* f, int n, float* d, int* v, float* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kInfinity) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInfinity;
      z[1] = kInfinity;
      continue;
    }
    float s;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola dominates from the start
      v[0] = q;
      z[0] = -kInfinity;
      z[1] = kInfinity;
      k = 0;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInfinity;
  }
  if (k < 0) {
    std::fill(d, d + n, kInfinity);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}
}  // namespace

DistanceField::DistanceField(const GridGeometry& geometry, double max_distance_m, bool outside_is_occupied)
    : geometry_(geometry),
      max_distance_m_(max_distance_m),
      outside_is_occupied_(outside_is_occupied),
      distance_m_(geometry.cells(), static_cast<float>(max_distance_m)) {
  // With the outside occupied, the transform runs on a grid padded by one
  // ring of occupied cells.
  const int n = std::max(geometry.size_x, geometry.size_y) + 2;
  d_.resize(static_cast<std::size_t>(n));
  z_.resize(static_cast<std::size_t>(n) + 1);
  v_.resize(static_cast<std::size_t>(n));
}

void DistanceField::compute(const OccupancyGrid& grid) { compute(grid.occupancy_mask()); }

void DistanceField::compute(const std::vector<std::uint8_t>& mask) {
  const int pad = outside_is_occupied_ ? 1 : 0;
  const int nx = geometry_.size_x + 2 * pad;
  const int ny = geometry_.size_y + 2 * pad;
  const float res = static_cast<float>(geometry_.resolution_m);
  const float cap = static_cast<float>(max_distance_m_);
  // A cell farther than the cap (in cells) from the nearest occupied cell of
  // its column cannot bring any distance under the cap: it stays infinite.
  const int cap_cells = static_cast<int>(std::ceil(cap / res)) + 1;
  // Pass 1, along each column: the distance (in cells) to the nearest
  // occupied cell of the column, all columns at once row by row (a sweep
  // down, then one up), so that memory is read and written in order.
  std::vector<float>& g = padded_;
  g.resize(static_cast<std::size_t>(nx) * ny);
  std::vector<int>& nearest = v_;  // per column: the row of the last occupied cell swept
  std::fill(nearest.begin(), nearest.begin() + nx, -cap_cells - 1);
  for (int y = 0; y < ny; ++y) {
    const int iy = y - pad;
    const bool row_inside = iy >= 0 && iy < geometry_.size_y;
    const std::uint8_t* m = row_inside ? &mask[geometry_.index(0, iy)] : nullptr;
    float* row = &g[static_cast<std::size_t>(y) * nx];
    for (int x = 0; x < nx; ++x) {
      const int ix = x - pad;
      if (!row_inside || ix < 0 || ix >= geometry_.size_x || m[ix] != 0) nearest[x] = y;
      row[x] = float(y - nearest[x]);
    }
  }
  std::fill(nearest.begin(), nearest.begin() + nx, ny + cap_cells + 1);
  for (int y = ny - 1; y >= 0; --y) {
    float* row = &g[static_cast<std::size_t>(y) * nx];
    for (int x = 0; x < nx; ++x) {
      if (row[x] == 0.0f) nearest[x] = y;
      const float cells = std::min(row[x], float(nearest[x] - y));
      row[x] = cells > float(cap_cells) ? kInfinity : cells * cells;
    }
  }
  // Pass 2, along each row: the lower envelope of the columns' parabolas.
  for (int iy = 0; iy < geometry_.size_y; ++iy) {
    transform_1d(&g[static_cast<std::size_t>(iy + pad) * nx], nx, d_.data(), v_.data(), z_.data());
    float* out = &distance_m_[geometry_.index(0, iy)];
    for (int ix = 0; ix < geometry_.size_x; ++ix) {
      const float sq = d_[ix + pad];
      out[ix] = sq >= kInfinity * 0.5f ? cap : std::min(cap, std::sqrt(sq) * res);
    }
  }
}

float DistanceField::cell_distance(int ix, int iy) const {
  if (!geometry_.contains(ix, iy)) return outside_is_occupied_ ? 0.0f : static_cast<float>(max_distance_m_);
  return distance_m_[geometry_.index(ix, iy)];
}

double DistanceField::distance(double x_m, double y_m, Eigen::Vector2d* gradient) const {
  const double res = geometry_.resolution_m;
  // Continuous cell coordinates with cell centres at integers.
  const double gx = (x_m - geometry_.origin_x_m) / res - 0.5;
  const double gy = (y_m - geometry_.origin_y_m) / res - 0.5;
  const int x0 = static_cast<int>(std::floor(gx));
  const int y0 = static_cast<int>(std::floor(gy));
  const double fx = gx - x0, fy = gy - y0;
  const double d00 = cell_distance(x0, y0), d10 = cell_distance(x0 + 1, y0);
  const double d01 = cell_distance(x0, y0 + 1), d11 = cell_distance(x0 + 1, y0 + 1);
  if (gradient) {
    gradient->x() = ((d10 - d00) * (1 - fy) + (d11 - d01) * fy) / res;
    gradient->y() = ((d01 - d00) * (1 - fx) + (d11 - d10) * fx) / res;
  }
  return (d00 * (1 - fx) + d10 * fx) * (1 - fy) + (d01 * (1 - fx) + d11 * fx) * fy;
}

}  // namespace tandem::core
