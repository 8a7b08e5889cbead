#include "usv_node/planning/analytic_expansion.hpp"

#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "usv_node/planning/dubins_curve.hpp"
#include "usv_node/planning/nonholonomic_heuristic.hpp"
#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {

namespace ob = ompl::base;

Path shortest_curve(const ob::StateSpace& space, MotionModelKind kind, double radius_m, const Pose2& from,
                    const Pose2& to, ob::State* scratch_from, ob::State* scratch_to) {
  Path path;
  Pose2 pose = from;
  auto add = [&](double length_units, double rate_1pm_forward_sign, bool astern) {
    const double length_m = std::abs(length_units) * radius_m;
    if (!(length_m > 0.0)) return;
    PathSegment seg;
    seg.start = pose;
    seg.length_m = length_m;
    seg.direction = astern ? Direction::kReverse : Direction::kForward;
    // Astern, a left (increasing yaw) word decreases yaw per metre travelled.
    seg.heading_rate_1pm = astern ? -rate_1pm_forward_sign : rate_1pm_forward_sign;
    path.append(seg);
    pose = seg.end();
  };
  if (kind == MotionModelKind::kDubins) {
    return dubins_path(from, to, radius_m);  // not OMPL's dubins(): see dubins_curve.hpp
  } else {
    // OMPL's words: LEFT turns to increasing yaw (starboard in Tandem's
    // frame), lengths in radii, negative astern.
    to_state(from, scratch_from);
    to_state(to, scratch_to);
    const auto& rs = static_cast<const ob::ReedsSheppStateSpace&>(space);
    const ob::ReedsSheppStateSpace::ReedsSheppPath word = rs.reedsShepp(scratch_from, scratch_to);
    for (int i = 0; i < 5; ++i) {
      double rate = 0.0;
      if (word.type_[i] == ob::ReedsSheppStateSpace::RS_NOP) continue;
      if (word.type_[i] == ob::ReedsSheppStateSpace::RS_LEFT) rate = 1.0 / radius_m;
      if (word.type_[i] == ob::ReedsSheppStateSpace::RS_RIGHT) rate = -1.0 / radius_m;
      add(word.length_[i], rate, word.length_[i] < 0.0);
    }
  }
  return path;
}

AnalyticExpansion::AnalyticExpansion(ob::StateSpacePtr space, MotionModelKind kind, double radius_m,
                                     const SearchConfig& config)
    : space_(std::move(space)), kind_(kind), radius_m_(radius_m), config_(config) {
  from_ = space_->allocState();
  to_ = space_->allocState();
}

AnalyticExpansion::~AnalyticExpansion() {
  space_->freeState(from_);
  space_->freeState(to_);
}

void AnalyticExpansion::collect_candidates(const Pose2& from, const PlanGoal& goal) {
  candidates_.clear();
  auto add = [&](double heading_rad) {
    Pose2 target = goal.pose;
    target.psi_rad = heading_rad;
    double length_m;
    if (kind_ == MotionModelKind::kDubins) {
      length_m = dubins_length(from, target, radius_m_);
    } else {
      to_state(from, from_);
      to_state(target, to_);
      length_m = space_->distance(from_, to_);
    }
    candidates_.push_back({length_m, heading_rad});
  };
  if (!goal.heading_free) {
    add(goal.pose.psi_rad);
    return;
  }
  if (kind_ == MotionModelKind::kDubins) {
    for (int side : {1, -1}) {
      const PointCurve c = cs_curve_to_point(from, goal.pose.x_m, goal.pose.y_m, radius_m_, side);
      if (c.exists) add(c.final_heading_rad);
    }
  }
  add(std::atan2(goal.pose.y_m - from.y_m, goal.pose.x_m - from.x_m));
  for (int k = 0; k < config_.goal_heading_candidates; ++k) {
    add(wrap_angle(kTwoPi * k / config_.goal_heading_candidates));
  }
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [](const Candidate& a, const Candidate& b) { return a.length_m < b.length_m; });
}

bool AnalyticExpansion::connect(const Pose2& from, const MotionHistory& before, const PlanGoal& goal,
                                const GridCollisionChecker& checker, const SearchCost& cost_model, Path& curve,
                                double& cost) {
  collect_candidates(from, goal);
  const int checks = std::min<int>(config_.max_analytic_candidates_checked, static_cast<int>(candidates_.size()));
  for (int i = 0; i < checks; ++i) {
    Pose2 target = goal.pose;
    target.psi_rad = candidates_[static_cast<std::size_t>(i)].heading_rad;
    Path candidate = shortest_curve(*space_, kind_, radius_m_, from, target, from_, to_);
    double total = 0.0;
    MotionHistory history = before;
    bool free = true;
    for (const PathSegment& seg : candidate.segments()) {
      double clearance = 0.0;
      if (!checker.segment_valid(seg, &clearance)) {
        free = false;
        break;
      }
      total += cost_model.segment_cost(seg, clearance, history);
      history = SearchCost::after(seg);
    }
    if (free) {
      curve = std::move(candidate);
      cost = total;
      return true;
    }
  }
  return false;
}

}  // namespace tandem::usv
