#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::sim {

namespace {
constexpr double kEpsilon = 1e-12;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d centroid(const std::vector<Eigen::Vector2d>& polygon) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& v : polygon) sum += v;
  return polygon.empty() ? sum : Eigen::Vector2d(sum / double(polygon.size()));
}

// Position and heading along a polyline after travelling `s` metres.
void along_path(const Obstacle& o, double s, Eigen::Vector2d& position, double& heading, Eigen::Vector2d& velocity) {
  std::vector<Eigen::Vector2d> points = o.path_m;
  if (o.loop) points.push_back(o.path_m.front());
  double total = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) total += (points[i] - points[i - 1]).norm();
  if (total <= kEpsilon) {
    position = o.path_m.front();
    heading = 0.0;
    velocity.setZero();
    return;
  }
  bool stopped = false;
  if (o.loop) {
    s = std::fmod(s, total);
  } else if (s >= total) {
    s = total;
    stopped = true;
  }
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d seg = points[i] - points[i - 1];
    const double len = seg.norm();
    if (len <= kEpsilon) continue;
    if (s <= len || i + 1 == points.size()) {
      const double f = std::min(s / len, 1.0);
      position = points[i - 1] + f * seg;
      heading = std::atan2(seg.y(), seg.x());
      velocity = stopped ? Eigen::Vector2d::Zero() : Eigen::Vector2d(seg / len * o.speed_mps);
      return;
    }
    s -= len;
  }
}

}  // namespace

const char* to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kBlock:
      return "block";
    case ObstacleKind::kPier:
      return "pier";
    case ObstacleKind::kShoreline:
      return "shoreline";
    case ObstacleKind::kBoat:
      return "boat";
  }
  return "unknown";
}

std::vector<Eigen::Vector2d> box_footprint(const Eigen::Vector2d& centre_m, double length_m, double width_m,
                                           double yaw_rad) {
  const Eigen::Rotation2Dd rot(yaw_rad);
  const double hl = 0.5 * length_m, hw = 0.5 * width_m;
  return {centre_m + rot * Eigen::Vector2d(hl, -hw), centre_m + rot * Eigen::Vector2d(hl, hw),
          centre_m + rot * Eigen::Vector2d(-hl, hw), centre_m + rot * Eigen::Vector2d(-hl, -hw)};
}

bool point_in_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

double distance_to_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  if (point_in_polygon(polygon, p)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d ab = polygon[i] - polygon[j];
    const double len2 = ab.squaredNorm();
    const double t = len2 > kEpsilon ? std::clamp((p - polygon[j]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (polygon[j] + t * ab - p).norm());
  }
  return best;
}

WorldSnapshot::WorldSnapshot(std::vector<Prism> prisms) : prisms_(std::move(prisms)) {
  for (auto& prism : prisms_) {
    prism.bounds.setEmpty();
    for (const auto& v : prism.vertices_m) prism.bounds.extend(v);
  }
}

std::optional<RayHit> WorldSnapshot::raycast_obstacles(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                       double max_distance_m) const {
  std::optional<RayHit> best;
  double best_t = max_distance_m;
  const Eigen::Vector2d o2 = origin.head<2>();
  const Eigen::Vector2d d2 = direction.head<2>();
  // The ray's footprint in the plane, for a cheap rejection per prism.
  Eigen::AlignedBox2d ray_box(o2);
  ray_box.extend(o2 + max_distance_m * d2);

  for (const auto& prism : prisms_) {
    if (!ray_box.intersects(prism.bounds)) continue;
    const double top_z = -prism.height_m;
    // Top face: the plane z = -h, reached when going down from above it.
    if (origin.z() < top_z && direction.z() > kEpsilon) {
      const double t = (top_z - origin.z()) / direction.z();
      if (t >= 0.0 && t < best_t) {
        const Eigen::Vector2d q = o2 + t * d2;
        if (prism.bounds.contains(q) && point_in_polygon(prism.vertices_m, q)) {
          best_t = t;
          best = RayHit{t, prism.obstacle, origin + t * direction, Eigen::Vector3d(0, 0, -1), true};
        }
      }
    }
    // Walls: the ray crosses an edge in the plane at a height within the prism.
    const auto& v = prism.vertices_m;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
      const Eigen::Vector2d e = v[i] - v[j];
      const double denom = cross2(d2, e);
      if (std::abs(denom) < kEpsilon) continue;  // parallel (or vertical ray)
      const Eigen::Vector2d w = v[j] - o2;
      const double t = cross2(w, e) / denom;
      const double u = cross2(w, d2) / denom;
      if (t < 0.0 || t >= best_t || u < 0.0 || u > 1.0) continue;
      const double z = origin.z() + t * direction.z();
      if (z > 0.0 || z < top_z) continue;
      Eigen::Vector3d normal(e.y(), -e.x(), 0.0);
      normal.normalize();
      if (normal.head<2>().dot(d2) > 0.0) normal = -normal;  // face the ray
      best_t = t;
      best = RayHit{t, prism.obstacle, origin + t * direction, normal, false};
    }
  }
  return best;
}

std::optional<RayHit> WorldSnapshot::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                             double max_distance_m) const {
  double limit = max_distance_m;
  std::optional<RayHit> water;
  if (origin.z() < 0.0 && direction.z() > kEpsilon) {
    const double t = -origin.z() / direction.z();
    if (t < limit) {
      limit = t;
      Eigen::Vector3d p = origin + t * direction;
      p.z() = 0.0;
      water = RayHit{t, -1, p, Eigen::Vector3d(0, 0, -1), false};
    }
  }
  auto hit = raycast_obstacles(origin, direction, limit);
  return hit ? hit : water;
}

int WorldSnapshot::obstacle_at(const Eigen::Vector2d& p) const {
  for (const auto& prism : prisms_) {
    if (prism.bounds.contains(p) && point_in_polygon(prism.vertices_m, p)) return prism.obstacle;
  }
  return -1;
}

double WorldSnapshot::distance_to_obstacles(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& prism : prisms_) {
    if (prism.bounds.exteriorDistance(p) >= best) continue;
    best = std::min(best, distance_to_polygon(prism.vertices_m, p));
  }
  return best;
}

WorldSnapshot World::at(double t_s) const {
  std::vector<Prism> prisms;
  prisms.reserve(obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (!o.present_at(t_s)) continue;
    Prism prism;
    prism.height_m = o.height_m;
    prism.obstacle = static_cast<int>(i);
    if (!o.moving()) {
      prism.vertices_m = o.footprint_m;
    } else {
      // The footprint is given facing along the first path segment at the
      // start of its motion: t = 0, or when it appears.
      const double since_s = t_s - (std::isfinite(o.appears_at_s) ? std::max(0.0, o.appears_at_s) : 0.0);
      Eigen::Vector2d p0, p, v0, v;
      double h0 = 0.0, h = 0.0;
      along_path(o, 0.0, p0, h0, v0);
      along_path(o, o.speed_mps * since_s, p, h, v);
      const Eigen::Rotation2Dd turn(h - h0);
      const Eigen::Vector2d c = centroid(o.footprint_m);
      for (const auto& vertex : o.footprint_m) prism.vertices_m.push_back(p + turn * (vertex - c));
      prism.velocity_mps = v;
    }
    prisms.push_back(std::move(prism));
  }
  return WorldSnapshot(std::move(prisms));
}

}  // namespace tandem::sim
