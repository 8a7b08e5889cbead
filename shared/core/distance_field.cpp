#include "shared/core/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::core {

namespace {
constexpr float kInfinity = 1e20f;

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012):
// d[q] = min_p ((q - p)^2 + f[p]).
void transform_1d(const float* f, int n, float* d, int* v, float* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInfinity;
  z[1] = kInfinity;
  for (int q = 1; q < n; ++q) {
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
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}
}  // namespace

DistanceField::DistanceField(const GridGeometry& geometry, double max_distance_m,
                             bool outside_is_occupied)
    : geometry_(geometry),
      max_distance_m_(max_distance_m),
      outside_is_occupied_(outside_is_occupied),
      distance_m_(geometry.cells(), static_cast<float>(max_distance_m)) {
  // With the outside occupied, the transform runs on a grid padded by one
  // ring of occupied cells.
  const int n = std::max(geometry.size_x, geometry.size_y) + 2;
  f_.resize(static_cast<std::size_t>(n));
  d_.resize(static_cast<std::size_t>(n));
  z_.resize(static_cast<std::size_t>(n) + 1);
  v_.resize(static_cast<std::size_t>(n));
}

void DistanceField::compute(const OccupancyGrid& grid) { compute(grid.occupancy_mask()); }

void DistanceField::compute(const std::vector<std::uint8_t>& mask) {
  const int pad = outside_is_occupied_ ? 1 : 0;
  const int nx = geometry_.size_x + 2 * pad;
  const int ny = geometry_.size_y + 2 * pad;
  std::vector<float>& g = padded_;
  g.assign(static_cast<std::size_t>(nx) * ny, kInfinity);
  auto at = [&](int x, int y) -> float& { return g[static_cast<std::size_t>(y) * nx + x]; };
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const int ix = x - pad, iy = y - pad;
      const bool inside = geometry_.contains(ix, iy);
      if (!inside || mask[geometry_.index(ix, iy)]) at(x, y) = 0.0f;
    }
  }
  // Columns (along x for fixed y), then rows.
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) f_[x] = at(x, y);
    transform_1d(f_.data(), nx, d_.data(), v_.data(), z_.data());
    for (int x = 0; x < nx; ++x) at(x, y) = d_[x];
  }
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) f_[y] = at(x, y);
    transform_1d(f_.data(), ny, d_.data(), v_.data(), z_.data());
    for (int y = 0; y < ny; ++y) at(x, y) = d_[y];
  }
  const float res = static_cast<float>(geometry_.resolution_m);
  const float cap = static_cast<float>(max_distance_m_);
  for (int iy = 0; iy < geometry_.size_y; ++iy) {
    for (int ix = 0; ix < geometry_.size_x; ++ix) {
      const float sq = at(ix + pad, iy + pad);
      distance_m_[geometry_.index(ix, iy)] = sq >= kInfinity * 0.5f ? cap : std::min(cap, std::sqrt(sq) * res);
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
