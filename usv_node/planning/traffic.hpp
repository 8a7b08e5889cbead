// Other vessels where they will be: the planner's space-time check.
//
// Each moving vessel (a confirmed moving track of the tracker) is predicted
// at constant velocity from the plan's start: at time t after it, it is at
// p + v t, and the hull must keep out of a disc about that point whose
// radius is the vessel's own (half its diagonal), the hull's inflation
// radius, a margin, and k standard deviations of the prediction's position
// (sigma_p + sigma_v t, the velocity's uncertainty carried forward; at
// most max_uncertainty_m), so the keep-out widens with the time ahead. Beyond horizon_s a prediction is not
// trusted and not checked (the next plans will be).
//
// The rules of the road (COLREGs) are costs on top: at the plan's start each
// vessel's encounter is classified from the own vessel's pose and the
// vessel's relative bearing and course (classify(); thresholds in
// TrafficConfig), where there is a risk of collision (Rule 7: at both
// vessels' present velocities they close, to a closest approach within the
// keep-out and rules_range_m; a vessel beside on a parallel course at the
// same speed, one drawing away or one passing far off has no encounter and
// is only kept out of): head-on (Rule 14: both alter to starboard, so the own
// vessel passes on the other's port side), crossing with the other on the
// own starboard side (Rule 15: the own vessel gives way and passes astern of
// it, never across its bow), crossing with the other on the port side (the
// own vessel stands on), overtaking (Rule 13: the overtaking vessel keeps
// clear, on either side) or being overtaken. Near a vessel (within its
// keep-out and rules_range_m more) a motion on the wrong side of a head-on
// vessel, across the track ahead of one the own vessel gives way to (within
// rules_ahead_m of its bow), or, near one it stands on for, on a course
// altered to port by more than stand_on_port_deg (Rule 17(c): the stand-on
// vessel that must act does not turn to port for a vessel on its port side)
// costs rules_weight times its length more: the search chooses the seaman's
// side where it can, and the other where nothing else is free.
//
// A motion is checked at points along it (at most step_m apart), each at
// the time the hull reaches it (the motion's own speed from the time the
// search reached its start). A start already inside a keep-out (the vessel
// came closer than the margin) is an escape, not a failure: a motion from
// there is clear if its margin never decreases along it.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

#include "usv_node/planning/path.hpp"
#include "usv_node/planning/planner_config.hpp"

namespace tandem::usv {

enum class Encounter : std::uint8_t { kNone, kHeadOn, kGiveWay, kStandOn, kOvertaking, kOvertaken };
const char* to_string(Encounter encounter);

struct PredictedVessel {
  std::uint64_t id = 0;                                    // the track's
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();    // at the plan's start
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  // constant
  double radius_m = 1.0;                                   // its own extent: half its diagonal
  double position_sigma_m = 0.0;                           // at the plan's start
  double velocity_sigma_mps = 0.0;
  Encounter encounter = Encounter::kNone;  // set by Traffic::classify
};

class Traffic {
 public:
  Traffic() = default;
  Traffic(const TrafficConfig& config, double hull_radius_m) : config_(config), hull_radius_m_(hull_radius_m) {}

  // The same vessels with half the margin: what a plan already made keeps
  // to (its optimisation, its tracking, the check of the plan in force), so
  // that using up the plan's own slack is not a vessel on its path.
  Traffic relaxed() const {
    Traffic t = *this;
    t.config_.margin_m *= 0.5;
    return t;
  }

  // The same vessels with no margin: the keep-outs are the vessels' extent,
  // the hull's inflation and the predictions' uncertainty.
  Traffic without_margin() const {
    Traffic t = *this;
    t.config_.margin_m = 0.0;
    return t;
  }

  void set(std::vector<PredictedVessel> vessels) { vessels_ = std::move(vessels); }
  const std::vector<PredictedVessel>& vessels() const { return vessels_; }
  bool empty() const { return vessels_.empty(); }
  const TrafficConfig& config() const { return config_; }

  Eigen::Vector2d position_at(const PredictedVessel& v, double t_s) const {
    return v.position_m + t_s * v.velocity_mps;
  }
  // The distance the hull's centre keeps from the vessel's predicted centre at t_s.
  double keep_out_m(const PredictedVessel& v, double t_s) const;
  // The smallest (distance - keep-out) over the vessels predicted at t_s
  // (negative: inside one's keep-out); +infinity with none within the horizon.
  // `gradient` (optional) gets its derivative in p: the unit vector away
  // from the nearest vessel's predicted centre (zero with none).
  double margin_m(const Eigen::Vector2d& p, double t_s, Eigen::Vector2d* gradient = nullptr) const;
  // Whether a motion starting at t0_s is clear (see above); `speed_mps`
  // times a segment whose own speed is unset. `end_time_s` (optional) gets
  // the time at its end.
  bool segment_clear(const PathSegment& segment, double t0_s, double speed_mps, double* end_time_s = nullptr) const;
  // The time a motion takes at its own speed (`speed_mps` when it names none).
  static double segment_duration_s(const PathSegment& segment, double speed_mps);
  bool path_clear(const Path& path, double t0_s, double speed_mps) const;

  // Each vessel's encounter with the own vessel at `own` sailing at
  // own_speed_mps; with require_risk false also where there is no risk of
  // collision (the encounter a scenario was laid out as, for its score).
  void classify(const Pose2& own, double own_speed_mps, bool require_risk = true);
  // The rules' extra cost of a motion starting at t0_s (0: none broken).
  double rules_cost(const PathSegment& segment, double t0_s, double speed_mps) const;
  double rules_cost(const Path& path, double t0_s, double speed_mps) const;

 private:
  TrafficConfig config_{};
  double hull_radius_m_ = 0.0;
  double own_course_rad_ = 0.0;  // at classify()
  std::vector<PredictedVessel> vessels_;
};

}  // namespace tandem::usv
