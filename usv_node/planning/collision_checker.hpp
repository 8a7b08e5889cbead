// Collision checking against the distance field: the one place that decides
// whether the hull may be somewhere.
//
// The hull is a disc of radius `inflation_radius_m` (half-width + safety
// margin) about its centre. A position is valid when it lies inside the map
// and DistanceField::distance() there is at least that radius; clearance is
// the difference (negative when invalid).
//
// Motions (segments) are checked everywhere, not at a few samples: the
// bilinear distance field is Lipschitz with constant sqrt(2) (each axis
// difference of the exact EDT between neighbouring cells is at most one
// cell), so a point with clearance c makes every point within c / sqrt(2)
// valid too. The check walks the segment in steps of that size, never
// smaller than min_step / 2, and asks for a clearance of at least
// sqrt(2) * min_step / 2 where it has to step that finely. In open water a
// 1.5 m primitive costs one or two look-ups.
#pragma once

#include "shared/core/distance_field.hpp"
#include "usv_node/planning/path.hpp"

namespace tandem::usv {

class GridCollisionChecker {
 public:
  // `field` must outlive the checker (and see every map update).
  GridCollisionChecker(const core::DistanceField& field, double inflation_radius_m, double min_step_m);

  const core::DistanceField& field() const { return *field_; }
  const core::GridGeometry& geometry() const { return field_->geometry(); }
  double inflation_radius_m() const { return radius_m_; }

  bool inside(double x_m, double y_m) const;
  // distance - radius; -radius outside the map.
  double clearance(double x_m, double y_m) const;
  bool valid(double x_m, double y_m) const { return clearance(x_m, y_m) >= 0.0; }

  // True when every point of the segment is valid. `min_clearance_m`
  // (optional) gets the smallest clearance among the points looked at: a
  // cheap estimate for cost penalties, not the exact minimum.
  bool segment_valid(const PathSegment& segment, double* min_clearance_m = nullptr) const;
  bool path_valid(const Path& path) const;

 private:
  // Distance from a point inside the map to the map's edge.
  double edge_distance(double x_m, double y_m) const;

  const core::DistanceField* field_;
  double radius_m_;
  double min_half_step_m_;
  double x_max_m_, y_max_m_;
};

}  // namespace tandem::usv
