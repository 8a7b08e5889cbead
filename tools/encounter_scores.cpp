#include "tools/encounter_scores.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <map>

#include "usv_node/planning/traffic.hpp"

namespace tandem::report {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The own vessel's sample nearest in time to t_s (samples in time order).
const VesselSample& own_at(const std::vector<VesselSample>& own, double t_s) {
  const auto it =
      std::lower_bound(own.begin(), own.end(), t_s, [](const VesselSample& s, double t) { return s.t_s < t; });
  if (it == own.end()) return own.back();
  if (it == own.begin()) return *it;
  return (t_s - std::prev(it)->t_s) <= (it->t_s - t_s) ? *std::prev(it) : *it;
}

// From the point p to the vessel's hull: its rectangle, oriented along its course.
double distance_to_hull(const Eigen::Vector2d& p, const TrackSample& v) {
  const Eigen::Vector2d c(v.x_m, v.y_m);
  const double speed = std::hypot(v.vx_mps, v.vy_mps);
  const Eigen::Vector2d along =
      speed > 1e-9 ? Eigen::Vector2d(v.vx_mps / speed, v.vy_mps / speed) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d r = p - c;
  const double dx = std::max(0.0, std::abs(r.dot(along)) - 0.5 * v.length_m);
  const double dy = std::max(0.0, std::abs(r.dot(across)) - 0.5 * v.width_m);
  return std::hypot(dx, dy);
}

}  // namespace

std::vector<EncounterScore> score_encounters(const MissionLog& log, const EncounterThresholds& th) {
  std::vector<EncounterScore> out;
  if (log.vessel.empty()) return out;
  std::map<std::uint32_t, std::vector<const TrackSample*>> by_vessel;
  for (const TrackSample& s : log.true_tracks) {
    if (s.moving) by_vessel[s.id].push_back(&s);
  }
  for (auto& [id, samples] : by_vessel) {
    std::sort(samples.begin(), samples.end(),
              [](const TrackSample* a, const TrackSample* b) { return a->t_s < b->t_s; });
    // Classified when it first comes within classify_range_m of the own
    // vessel under way (a target already near at the start is classified
    // once the own vessel has its speed).
    std::size_t first = samples.size();
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const VesselSample& o = own_at(log.vessel, samples[k]->t_s);
      if (o.u_mps >= th.under_way_mps &&
          std::hypot(samples[k]->x_m - o.x_m, samples[k]->y_m - o.y_m) < th.classify_range_m) {
        first = k;
        break;
      }
    }
    if (first == samples.size()) continue;
    EncounterScore score;
    score.vessel = id;
    const TrackSample& seen = *samples[first];
    const VesselSample& own0 = own_at(log.vessel, seen.t_s);
    usv::Traffic traffic(usv::TrafficConfig{}, 0.0);
    usv::PredictedVessel v;
    v.position_m = Eigen::Vector2d(seen.x_m, seen.y_m);
    v.velocity_mps = Eigen::Vector2d(seen.vx_mps, seen.vy_mps);
    traffic.set({v});
    traffic.classify(usv::Pose2{own0.x_m, own0.y_m, own0.psi_rad}, std::max(own0.u_mps, 0.1), false);
    const usv::Encounter encounter = traffic.vessels().front().encounter;
    score.encounter = usv::to_string(encounter);

    // The closest point of approach, and when the own vessel first acted.
    double acted_s = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = first; k < samples.size(); ++k) {
      const TrackSample& s = *samples[k];
      const VesselSample& o = own_at(log.vessel, s.t_s);
      const double d = distance_to_hull(Eigen::Vector2d(o.x_m, o.y_m), s);
      if (d < score.cpa_m) {
        score.cpa_m = d;
        score.cpa_time_s = s.t_s;
      }
    }
    double to_starboard = 0.0, to_port = 0.0;  // the largest course changes before the CPA (deg)
    for (const VesselSample& o : log.vessel) {
      if (o.t_s < seen.t_s || o.t_s > score.cpa_time_s) continue;
      const double change = usv::wrap_angle(o.psi_rad - own0.psi_rad) / kDeg;
      to_starboard = std::max(to_starboard, change);
      to_port = std::min(to_port, change);
      if (std::isnan(acted_s) &&
          (std::abs(change) > th.acted_course_deg || std::abs(o.u_mps - own0.u_mps) > th.acted_speed_mps)) {
        acted_s = o.t_s;
      }
    }
    score.course_change_deg = to_starboard >= -to_port ? to_starboard : to_port;
    if (!std::isnan(acted_s)) score.acted_before_cpa_s = score.cpa_time_s - acted_s;

    // The rules.
    const VesselSample& at_cpa = own_at(log.vessel, score.cpa_time_s);
    const TrackSample* target_at_cpa = samples[first];
    for (std::size_t k = first; k < samples.size(); ++k) {
      if (samples[k]->t_s <= score.cpa_time_s) target_at_cpa = samples[k];
    }
    const double bearing_at_cpa =
        usv::wrap_angle(std::atan2(target_at_cpa->y_m - at_cpa.y_m, target_at_cpa->x_m - at_cpa.x_m) - at_cpa.psi_rad);
    const bool turned_to_port = to_port < -th.acted_course_deg;
    switch (encounter) {
      case usv::Encounter::kHeadOn:
        if (bearing_at_cpa > 0.0) score.broken.push_back("Rule 14: passed starboard to starboard");
        if (turned_to_port) score.broken.push_back("Rule 14: altered course to port");
        break;
      case usv::Encounter::kGiveWay: {
        // Where the own track crosses the vessel's track line: ahead of it is across its bow.
        double previous = std::numeric_limits<double>::quiet_NaN();
        bool ahead = false;
        for (std::size_t k = first; k < samples.size(); ++k) {
          const TrackSample& s = *samples[k];
          const VesselSample& o = own_at(log.vessel, s.t_s);
          const double speed = std::hypot(s.vx_mps, s.vy_mps);
          if (speed < 1e-9) continue;
          const Eigen::Vector2d along(s.vx_mps / speed, s.vy_mps / speed);
          const Eigen::Vector2d r(o.x_m - s.x_m, o.y_m - s.y_m);
          const double side = along.x() * r.y() - along.y() * r.x();
          if (!std::isnan(previous) && (side > 0.0) != (previous > 0.0) && r.dot(along) > 0.0) ahead = true;
          previous = side;
        }
        if (ahead) score.broken.push_back("Rule 15: crossed ahead of its bow");
        if (std::max(to_starboard, -to_port) < th.readily_apparent_deg && score.cpa_m < th.preferred_cpa_m) {
          score.broken.push_back("Rule 16: no readily apparent action");
        }
        break;
      }
      case usv::Encounter::kStandOn:
        if (turned_to_port) score.broken.push_back("Rule 17: altered course to port for a vessel on the port side");
        break;
      case usv::Encounter::kOvertaking:
        if (score.cpa_m < th.minimum_cpa_m) score.broken.push_back("Rule 13: did not keep clear");
        break;
      case usv::Encounter::kOvertaken:
      case usv::Encounter::kNone:
        break;
    }
    double safety = 0.0;
    if (score.cpa_m < th.near_miss_m) {
      safety = 1.0;
    } else if (score.cpa_m < th.minimum_cpa_m) {
      safety = 0.5 + 0.5 * (th.minimum_cpa_m - score.cpa_m) / (th.minimum_cpa_m - th.near_miss_m);
    } else if (score.cpa_m < th.preferred_cpa_m) {
      safety = 0.5 * (th.preferred_cpa_m - score.cpa_m) / (th.preferred_cpa_m - th.minimum_cpa_m);
    }
    score.score = std::max(0.0, 1.0 - 0.5 * static_cast<double>(score.broken.size()) - safety);
    out.push_back(std::move(score));
  }
  return out;
}

}  // namespace tandem::report
