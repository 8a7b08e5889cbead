// The motion model of the lattice: the primitives the search expands a node
// with, built from the hull's turning radius (hull_turning.hpp).
//
// Headings are binned (72 bins of 5 degrees by default) and every primitive
// turns a whole number of bins, so a search that starts at heading psi0
// only ever meets headings psi0 + k * bin: the heading of a node is exact
// and its bin is an integer sum.
//  - straight: length L
//  - tight turns, port and starboard: k bins at exactly the hull's radius R,
//    k = round(step / (R * bin)), L = k * bin * R
//  - gentle turns (optional, when k >= 2): one bin over the same length L,
//    radius k * R
// With reversing allowed (Reeds-Shepp) each has an astern twin.
#pragma once

#include <vector>

#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

struct MotionPrimitive {
  double length_m = 0.0;
  double heading_rate_1pm = 0.0;  // > 0 to starboard, see path.hpp
  Direction direction = Direction::kForward;
  int heading_bins = 0;  // signed heading change in bins
};

class MotionPrimitiveSet {
 public:
  // Throws std::invalid_argument for a non-positive radius.
  MotionPrimitiveSet(double turning_radius_m, const LatticeConfig& config, bool allow_reverse);

  const std::vector<MotionPrimitive>& primitives() const { return primitives_; }
  int heading_bins() const { return heading_bins_; }
  double bin_width_rad() const { return bin_width_rad_; }
  double step_length_m() const { return step_m_; }
  // The distinct heading rates of the primitives, ascending.
  std::vector<double> heading_rates() const;

 private:
  std::vector<MotionPrimitive> primitives_;
  int heading_bins_;
  double bin_width_rad_;
  double step_m_;
};

}  // namespace tandem::usv
