// A planned path: a chain of circular arcs and straight lines, each driven
// ahead or astern. Every part of the planner speaks this form: motion
// primitives, Dubins and Reeds-Shepp curves are all made of such segments, so
// the geometry is exact (no polyline), the curvature of every point is known
// and a path can be sampled as densely as anyone likes.
//
// A segment starts at a pose and runs `length_m` metres (always > 0, the
// distance travelled) with the heading changing at `heading_rate_1pm` radians
// per metre travelled (> 0 turns the bow to starboard; the geometric
// curvature is its absolute value); the hull moves along +heading ahead and
// along -heading astern. `speed_mps` is the speed the segment is sailed at
// at most (0: the planning speed), `manoeuvre` the part of the hull's
// repertoire it comes from.
#pragma once

#include <vector>

#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

struct PathSegment {
  Pose2 start;
  double length_m = 0.0;
  double heading_rate_1pm = 0.0;
  Direction direction = Direction::kForward;
  double speed_mps = 0.0;
  Manoeuvre manoeuvre = Manoeuvre::kCruise;

  // The pose after travelling s metres (0 <= s <= length_m) along the segment.
  Pose2 pose_at(double s_m) const;
  Pose2 end() const { return pose_at(length_m); }
  double curvature_1pm() const;  // |heading_rate_1pm|
};

// The pose after travelling s metres from `start` with constant heading rate.
Pose2 advance(const Pose2& start, double s_m, double heading_rate_1pm, Direction direction);

class Path {
 public:
  Path() = default;
  explicit Path(std::vector<PathSegment> segments);

  // Appends a segment; merges it into the last one when it continues it
  // (same heading rate and direction, starting where the last one ends).
  void append(const PathSegment& segment);
  void append(const Path& other);

  bool empty() const { return segments_.empty(); }
  const std::vector<PathSegment>& segments() const { return segments_; }
  double length_m() const;
  Pose2 start() const;
  Pose2 end() const;
  // The pose at arc length s from the start (clamped to [0, length]).
  Pose2 pose_at(double s_m) const;
  // The segment holding arc length s, and s within it.
  std::size_t segment_at(double s_m, double* s_in_segment_m = nullptr) const;
  // Poses no further apart than spacing_m along the path, both ends included.
  std::vector<Pose2> sample(double spacing_m) const;
  // Number of changes between ahead and astern.
  int direction_changes() const;
  // The largest curvature of any segment.
  double max_curvature_1pm() const;
  // Metres of the path sailed as that manoeuvre.
  double length_of(Manoeuvre m) const;

 private:
  std::vector<PathSegment> segments_;
};

}  // namespace tandem::usv
