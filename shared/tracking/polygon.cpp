#include "shared/tracking/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::tracking {

bool inside_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double distance_to_boundary(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p, int* edge) {
  const std::size_t n = polygon.size();
  double best = std::numeric_limits<double>::infinity();
  if (edge) *edge = -1;
  if (n < 2) return best;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + s * ab - p).norm();
    if (d < best) {
      best = d;
      if (edge) *edge = static_cast<int>(i);
    }
  }
  return best;
}

Eigen::Vector2d outward_normal(const std::vector<Eigen::Vector2d>& polygon, int edge) {
  const std::size_t n = polygon.size();
  if (n < 3 || edge < 0 || static_cast<std::size_t>(edge) >= n) return Eigen::Vector2d::Zero();
  // Signed area (shoelace): > 0 when the vertices turn from x towards y.
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const std::size_t i = static_cast<std::size_t>(edge);
  const Eigen::Vector2d ab = polygon[(i + 1) % n] - polygon[i];
  const double len = ab.norm();
  if (len <= 0.0) return Eigen::Vector2d::Zero();
  // Right of the edge is outside for a positive (x towards y) orientation.
  const Eigen::Vector2d right(ab.y() / len, -ab.x() / len);
  return area2 >= 0.0 ? right : Eigen::Vector2d(-right);
}

bool all_finite(const std::vector<Eigen::Vector2d>& polygon) {
  for (const auto& v : polygon) {
    if (!v.allFinite()) return false;
  }
  return true;
}

}  // namespace tandem::tracking
