// The cost the search minimises, in metres sailed at the planning speed: the
// time a motion takes (its length times the planning speed over its speed)
// times 1 plus penalties for turning, for flipping the turn from one side to
// the other, for driving astern, for energy beyond the cruise line's and for
// passing close to obstacles; plus a charge at every change between ahead
// and astern and at every change of speed (PenaltyConfig). All penalties are
// >= 0 and no motion is faster than the planning speed: cost >= length.
#pragma once

#include <array>

#include "usv_node/planning/path.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

// What came before a motion, for the penalties that depend on it.
struct MotionHistory {
  double heading_rate_1pm = 0.0;
  Direction direction = Direction::kForward;
  double speed_mps = 0.0;  // 0: the planning speed (astern: the reverse speed)
};

class SearchCost {
 public:
  // energy_ratio: energy per metre of each Manoeuvre over the cruise line's
  // (HullRepertoire::energy_ratio); the cruise set's is 1 by definition.
  // reverse_speed_mps: the speed of an astern motion that names none.
  SearchCost(const PenaltyConfig& penalties, double planning_speed_mps, double reverse_speed_mps,
             const std::array<double, kManoeuvreKinds>& energy_ratio = {1.0, 1.0, 1.0, 1.0, 1.0});

  // Cost of a motion of length_m with that heading rate and direction whose
  // smallest clearance (distance - hull radius) is min_clearance_m, sailed
  // at speed_mps (0: the planning speed ahead, the reverse speed astern).
  double motion_cost(double length_m, double heading_rate_1pm, Direction direction, double min_clearance_m,
                     const MotionHistory& before, double speed_mps = 0.0,
                     Manoeuvre manoeuvre = Manoeuvre::kCruise) const;
  double segment_cost(const PathSegment& seg, double min_clearance_m, const MotionHistory& before) const {
    return motion_cost(seg.length_m, seg.heading_rate_1pm, seg.direction, min_clearance_m, before, seg.speed_mps,
                       seg.manoeuvre);
  }
  static MotionHistory after(const PathSegment& seg) { return {seg.heading_rate_1pm, seg.direction, seg.speed_mps}; }

 private:
  double speed_of(double speed_mps, Direction direction) const;

  PenaltyConfig p_;
  double planning_speed_mps_;
  double reverse_speed_mps_;
  std::array<double, kManoeuvreKinds> energy_excess_;  // energy penalty fraction per manoeuvre
};

}  // namespace tandem::usv
