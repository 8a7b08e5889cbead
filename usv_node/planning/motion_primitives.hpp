// The motion model of the lattice: the primitives the search expands a node
// with, built from the hull model (hull_turning.hpp).
//
// Headings are binned (72 bins of 5 degrees by default) and every primitive
// turns a whole number of bins, so a search that starts at heading psi0
// only ever meets headings psi0 + k * bin: the heading of a node is exact
// and its bin is an integer sum.
//
// The cruise set, at the planning speed:
//  - straight: length L
//  - tight turns, port and starboard: k bins at exactly the hull's radius R,
//    k = round(step / (R * bin)), L = k * bin * R
//  - gentle turns (optional, when k >= 2): one bin over the same length L,
//    radius k * R
// With reversing allowed (Reeds-Shepp) each has an astern twin.
//
// The rest of the hull's repertoire (derive_repertoire(), LatticeConfig),
// each motion at its own speed and costed by its time and energy
// (search_cost.hpp), so the search itself chooses when to use it:
//  - slow turns: the tightest steady turn at the slow speed, both sides;
//  - pivots: arcs of about the hull's length in radius, turning on the spot
//    in all but name, at the speed that keeps the yaw rate in its limit;
//  - astern: straight, and the tightest steady turns astern.
// A turn's speed never asks for a yaw rate the trajectory builder would not
// sail: it is at most the course-rate limit over the curvature.
#pragma once

#include <vector>

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/hull_turning.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

struct MotionPrimitive {
  double length_m = 0.0;
  double heading_rate_1pm = 0.0;  // > 0 to starboard, see path.hpp
  Direction direction = Direction::kForward;
  int heading_bins = 0;    // signed heading change in bins
  double speed_mps = 0.0;  // 0: the planning speed (the cruise set)
  Manoeuvre manoeuvre = Manoeuvre::kCruise;
};

// One motion of the repertoire beyond the cruise set, as the hull sails it.
struct RepertoireMotion {
  Manoeuvre manoeuvre = Manoeuvre::kSlowTurn;
  Direction direction = Direction::kForward;
  double heading_rate_1pm = 0.0;  // >= 0: 0 a straight line, > 0 a turn to each side
  double length_m = 0.0;          // target arc length (turns: whole heading bins)
  double speed_mps = 0.0;
  double energy_per_m_j = 0.0;  // steady thrust power over speed
};

struct HullRepertoire {
  double cruise_energy_per_m_j = 0.0;  // the straight line at the planning speed
  std::vector<RepertoireMotion> motions;
  // Energy per metre of each manoeuvre over the cruise line's (the largest
  // of its motions; the cruise set itself is 1).
  double energy_ratio(Manoeuvre m) const;
};

// The repertoire LatticeConfig asks for, on this hull. design_turn: the
// tightest steady turn at the planning speed (its yaw rate bounds every
// turn's). Throws std::invalid_argument naming the setting the hull cannot
// sail (a pivot radius tighter than it turns at any speed).
HullRepertoire derive_repertoire(const core::OtterModel& model, const PlannerConfig& config,
                                 const SteadyMotion& design_turn);

class MotionPrimitiveSet {
 public:
  // Throws std::invalid_argument for a non-positive radius.
  MotionPrimitiveSet(double turning_radius_m, const LatticeConfig& config, bool allow_reverse,
                     const HullRepertoire& repertoire = {});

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
