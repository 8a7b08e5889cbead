#include "usv_node/planning/traffic.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::usv {

const char* to_string(Encounter encounter) {
  switch (encounter) {
    case Encounter::kNone:
      return "none";
    case Encounter::kHeadOn:
      return "head-on";
    case Encounter::kGiveWay:
      return "crossing, give way";
    case Encounter::kStandOn:
      return "crossing, stand on";
    case Encounter::kOvertaking:
      return "overtaking";
    case Encounter::kOvertaken:
      return "overtaken";
  }
  return "unknown";
}

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}  // namespace

double Traffic::keep_out_m(const PredictedVessel& v, double t_s) const {
  const double sigma = v.position_sigma_m + v.velocity_sigma_mps * std::max(t_s, 0.0);
  return v.radius_m + hull_radius_m_ + config_.margin_m + std::min(config_.sigmas * sigma, config_.max_uncertainty_m);
}

double Traffic::margin_m(const Eigen::Vector2d& p, double t_s, Eigen::Vector2d* gradient) const {
  double margin = std::numeric_limits<double>::infinity();
  if (gradient) gradient->setZero();
  if (t_s > config_.horizon_s) return margin;
  for (const PredictedVessel& v : vessels_) {
    const Eigen::Vector2d r = p - position_at(v, t_s);
    const double d = r.norm();
    const double m = d - keep_out_m(v, t_s);
    if (m >= margin) continue;
    margin = m;
    if (gradient) *gradient = d > 1e-9 ? Eigen::Vector2d(r / d) : Eigen::Vector2d::Zero();
  }
  return margin;
}

double Traffic::segment_duration_s(const PathSegment& segment, double speed_mps) {
  const double speed = segment.speed_mps > 0.0 ? segment.speed_mps : speed_mps;
  return speed > 0.0 ? segment.length_m / speed : 0.0;
}

bool Traffic::segment_clear(const PathSegment& segment, double t0_s, double speed_mps, double* end_time_s) const {
  const double duration = segment_duration_s(segment, speed_mps);
  if (end_time_s) *end_time_s = t0_s + duration;
  if (vessels_.empty() || t0_s > config_.horizon_s) return true;
  const int steps = std::max(1, static_cast<int>(std::ceil(segment.length_m / config_.step_m)));
  const auto at = [&](int i) {
    const double s = segment.length_m * static_cast<double>(i) / steps;
    const Pose2 pose = segment.pose_at(s);
    return margin_m(Eigen::Vector2d(pose.x_m, pose.y_m), t0_s + duration * static_cast<double>(i) / steps);
  };
  double previous = at(0);
  const bool escaping = previous < 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double m = at(i);
    if (escaping ? m < previous - 1e-9 : m < 0.0) return false;
    previous = m;
    if (escaping && m >= 0.0) {
      // Out of every keep-out: from here on, the ordinary rule.
      for (int j = i + 1; j <= steps; ++j) {
        if (at(j) < 0.0) return false;
      }
      return true;
    }
  }
  return true;
}

bool Traffic::path_clear(const Path& path, double t0_s, double speed_mps) const {
  double t = t0_s;
  for (const PathSegment& s : path.segments()) {
    double end = t;
    if (!segment_clear(s, t, speed_mps, &end)) return false;
    t = end;
  }
  return true;
}

void Traffic::classify(const Pose2& own, double own_speed_mps, bool require_risk) {
  own_course_rad_ = own.psi_rad;
  const Eigen::Vector2d p(own.x_m, own.y_m);
  for (PredictedVessel& v : vessels_) {
    const double speed = v.velocity_mps.norm();
    if (speed < config_.rules_min_speed_mps) {
      v.encounter = Encounter::kNone;
      continue;
    }
    const double course = std::atan2(v.velocity_mps.y(), v.velocity_mps.x());
    const Eigen::Vector2d to_other = v.position_m - p;
    // Rule 7: the rules bind where there is a risk of collision. At both
    // vessels' present velocities: closing, to a closest approach inside
    // the rules' zone. A vessel beside on a parallel course at the same
    // speed, or one drawing away, is kept out of and no more.
    const Eigen::Vector2d closing =
        v.velocity_mps - own_speed_mps * Eigen::Vector2d(std::cos(own.psi_rad), std::sin(own.psi_rad));
    const double closing2 = closing.squaredNorm();
    const double t_cpa = closing2 > 1e-9 ? -to_other.dot(closing) / closing2 : 0.0;
    const double cpa_m = (to_other + t_cpa * closing).norm();
    if (require_risk && (!(t_cpa > 0.0) || cpa_m > keep_out_m(v, 0.0) + config_.rules_range_m)) {
      v.encounter = Encounter::kNone;
      continue;
    }
    // Headings from north towards east: a positive bearing is to starboard.
    const double bearing = wrap_angle(std::atan2(to_other.y(), to_other.x()) - own.psi_rad);
    const double bearing_from_other = wrap_angle(std::atan2(-to_other.y(), -to_other.x()) - course);
    const double relative_course = wrap_angle(course - own.psi_rad);
    if (std::abs(bearing) < config_.head_on_deg * kDeg &&
        std::abs(wrap_angle(relative_course - kPi)) < config_.head_on_deg * kDeg) {
      v.encounter = Encounter::kHeadOn;
    } else if (std::abs(bearing_from_other) > config_.overtaking_deg * kDeg && own_speed_mps > speed) {
      v.encounter = Encounter::kOvertaking;  // the own vessel comes up from abaft its beam
    } else if (std::abs(bearing) > config_.overtaking_deg * kDeg && speed > own_speed_mps) {
      v.encounter = Encounter::kOvertaken;
    } else if (bearing > 0.0) {
      v.encounter = Encounter::kGiveWay;  // on the own starboard side
    } else {
      v.encounter = Encounter::kStandOn;
    }
  }
}

double Traffic::rules_cost(const PathSegment& segment, double t0_s, double speed_mps) const {
  if (vessels_.empty() || config_.rules_weight <= 0.0 || t0_s > config_.horizon_s) return 0.0;
  const double speed = segment.speed_mps > 0.0 ? segment.speed_mps : speed_mps;
  const double duration = speed > 0.0 ? segment.length_m / speed : 0.0;
  const int steps = std::max(1, static_cast<int>(std::ceil(segment.length_m / config_.step_m)));
  double wrong_m = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double s = segment.length_m * (static_cast<double>(i) + 0.5) / steps;
    const double t = t0_s + duration * (static_cast<double>(i) + 0.5) / steps;
    if (t > config_.horizon_s) break;
    const Pose2 pose = segment.pose_at(s);
    const Eigen::Vector2d p(pose.x_m, pose.y_m);
    for (const PredictedVessel& v : vessels_) {
      if (v.encounter != Encounter::kHeadOn && v.encounter != Encounter::kGiveWay &&
          v.encounter != Encounter::kStandOn) {
        continue;
      }
      const Eigen::Vector2d r = p - position_at(v, t);
      const Eigen::Vector2d ahead = v.velocity_mps.normalized();
      const Eigen::Vector2d starboard(-ahead.y(), ahead.x());
      const double zone = keep_out_m(v, t) + config_.rules_range_m;
      bool wrong = false;
      if (v.encounter == Encounter::kHeadOn) {
        wrong = r.norm() <= zone && r.dot(starboard) > 0.0;  // near it, on its starboard side
      } else if (v.encounter == Encounter::kStandOn) {
        // Rule 17(c): while it comes (within rules_ahead_m), no course altered
        // to port (it is on the port side).
        wrong = r.norm() <= keep_out_m(v, t) + config_.rules_ahead_m &&
                wrap_angle(pose.psi_rad - own_course_rad_) < -config_.stand_on_port_deg * kDeg;
      } else {
        // Across its bow: on its track line ahead of it, however far.
        wrong = r.dot(ahead) > 0.0 && r.dot(ahead) < config_.rules_ahead_m && std::abs(r.dot(starboard)) <= zone;
      }
      if (wrong) {
        wrong_m += segment.length_m / steps;
        break;
      }
    }
  }
  return config_.rules_weight * wrong_m;
}

double Traffic::rules_cost(const Path& path, double t0_s, double speed_mps) const {
  double cost = 0.0;
  double t = t0_s;
  for (const PathSegment& s : path.segments()) {
    cost += rules_cost(s, t, speed_mps);
    const double speed = s.speed_mps > 0.0 ? s.speed_mps : speed_mps;
    t += speed > 0.0 ? s.length_m / speed : 0.0;
  }
  return cost;
}

}  // namespace tandem::usv
