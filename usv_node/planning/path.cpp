#include "usv_node/planning/path.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::usv {

namespace {
// Below this heading change the arc formulas lose precision: use the series.
constexpr double kSmallAngleRad = 1e-9;
// Two poses closer than this count as the same point when merging segments.
constexpr double kMergePositionToleranceM = 1e-6;
constexpr double kMergeAngleToleranceRad = 1e-6;
constexpr double kMergeRateTolerance1pm = 1e-9;
}  // namespace

Pose2 advance(const Pose2& start, double s_m, double heading_rate_1pm, Direction direction) {
  const double sign = direction_sign(direction);
  const double dpsi = heading_rate_1pm * s_m;
  // Body-frame displacement of an arc: (sin(k s) / k, (1 - cos(k s)) / k).
  double forward, lateral;
  if (std::abs(dpsi) < kSmallAngleRad) {
    forward = s_m;
    lateral = 0.5 * dpsi * s_m;
  } else {
    forward = std::sin(dpsi) / heading_rate_1pm;
    lateral = (1.0 - std::cos(dpsi)) / heading_rate_1pm;
  }
  // Astern the hull travels along -heading: mirror the displacement.
  forward *= sign;
  lateral *= sign;
  const double c = std::cos(start.psi_rad);
  const double s = std::sin(start.psi_rad);
  Pose2 p;
  p.x_m = start.x_m + c * forward - s * lateral;
  p.y_m = start.y_m + s * forward + c * lateral;
  p.psi_rad = wrap_angle(start.psi_rad + dpsi);
  return p;
}

Pose2 PathSegment::pose_at(double s_m) const {
  return advance(start, std::clamp(s_m, 0.0, length_m), heading_rate_1pm, direction);
}

double PathSegment::curvature_1pm() const { return std::abs(heading_rate_1pm); }

Path::Path(std::vector<PathSegment> segments) {
  for (const auto& s : segments) append(s);
}

void Path::append(const PathSegment& segment) {
  if (!(segment.length_m > 0.0)) return;
  if (!segments_.empty()) {
    PathSegment& last = segments_.back();
    const Pose2 end = last.end();
    const bool continues = last.direction == segment.direction && last.speed_mps == segment.speed_mps &&
                           last.manoeuvre == segment.manoeuvre &&
                           std::abs(last.heading_rate_1pm - segment.heading_rate_1pm) < kMergeRateTolerance1pm &&
                           distance_m(end, segment.start) < kMergePositionToleranceM &&
                           std::abs(wrap_angle(end.psi_rad - segment.start.psi_rad)) < kMergeAngleToleranceRad;
    if (continues) {
      last.length_m += segment.length_m;
      return;
    }
  }
  segments_.push_back(segment);
}

void Path::append(const Path& other) {
  for (const auto& s : other.segments_) append(s);
}

double Path::length_m() const {
  double total = 0.0;
  for (const auto& s : segments_) total += s.length_m;
  return total;
}

Pose2 Path::start() const { return segments_.empty() ? Pose2{} : segments_.front().start; }
Pose2 Path::end() const { return segments_.empty() ? Pose2{} : segments_.back().end(); }

std::size_t Path::segment_at(double s_m, double* s_in_segment_m) const {
  double remaining = std::max(0.0, s_m);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    if (remaining <= segments_[i].length_m || i + 1 == segments_.size()) {
      if (s_in_segment_m) *s_in_segment_m = std::min(remaining, segments_[i].length_m);
      return i;
    }
    remaining -= segments_[i].length_m;
  }
  if (s_in_segment_m) *s_in_segment_m = 0.0;
  return 0;
}

Pose2 Path::pose_at(double s_m) const {
  if (segments_.empty()) return Pose2{};
  double local = 0.0;
  const std::size_t i = segment_at(s_m, &local);
  return segments_[i].pose_at(local);
}

std::vector<Pose2> Path::sample(double spacing_m) const {
  std::vector<Pose2> poses;
  if (segments_.empty() || !(spacing_m > 0.0)) return poses;
  for (const auto& seg : segments_) {
    const int n = std::max(1, static_cast<int>(std::ceil(seg.length_m / spacing_m)));
    if (poses.empty()) poses.push_back(seg.start);
    for (int k = 1; k <= n; ++k) poses.push_back(seg.pose_at(seg.length_m * k / n));
  }
  return poses;
}

int Path::direction_changes() const {
  int changes = 0;
  for (std::size_t i = 1; i < segments_.size(); ++i) {
    if (segments_[i].direction != segments_[i - 1].direction) ++changes;
  }
  return changes;
}

double Path::max_curvature_1pm() const {
  double k = 0.0;
  for (const auto& s : segments_) k = std::max(k, s.curvature_1pm());
  return k;
}

double Path::length_of(Manoeuvre m) const {
  double total = 0.0;
  for (const auto& s : segments_) total += s.manoeuvre == m ? s.length_m : 0.0;
  return total;
}

const char* to_string(Manoeuvre m) {
  switch (m) {
    case Manoeuvre::kCruise:
      return "cruise";
    case Manoeuvre::kSlowTurn:
      return "slow turn";
    case Manoeuvre::kPivot:
      return "pivot";
    case Manoeuvre::kAstern:
      return "astern";
    case Manoeuvre::kSlowAhead:
      return "slow ahead";
  }
  return "unknown";
}

}  // namespace tandem::usv
