// Small plane-geometry helpers on simple polygons (world x, y), for the
// observed regions the tracker is given.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace tandem::tracking {

// Even-odd rule; false for fewer than 3 vertices.
bool inside_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
// Distance from p to the polygon's boundary (its nearest edge); +inf for
// fewer than 2 vertices. `edge`, when given, receives the nearest edge's
// index (edge i runs from vertex i to vertex i + 1, wrapping).
double distance_to_boundary(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p, int* edge = nullptr);
// Unit normal of edge i pointing out of the polygon (either orientation of
// the vertices); zero for a degenerate edge.
Eigen::Vector2d outward_normal(const std::vector<Eigen::Vector2d>& polygon, int edge);
// Whether every vertex is finite.
bool all_finite(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace tandem::tracking
