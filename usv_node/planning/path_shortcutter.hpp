// Post-processing of a lattice path: shortcuts with Dubins (or Reeds-Shepp)
// curves. A lattice path wiggles (it can only turn by whole heading bins at a
// few fixed radii, and a weighted search settles for "good enough"); the
// shortcutter walks its waypoints (the segment ends) and replaces every
// stretch it can by the shortest curve between its ends, when that curve is
// collision-free and cheaper by the search's own cost (SearchCost). The path
// stays feasible (every curve respects the turning radius) and never gets
// dearer. From each waypoint it tries the last waypoint, then halfway back,
// and so on: O(n log n) curve checks.
#pragma once

#include <ompl/base/StateSpace.h>

#include "usv_node/planning/collision_checker.hpp"
#include "usv_node/planning/path.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/search_cost.hpp"

namespace tandem::usv {

class PathShortcutter {
 public:
  PathShortcutter(ompl::base::StateSpacePtr space, MotionModelKind kind, double radius_m, const SearchCost& cost);
  ~PathShortcutter();
  PathShortcutter(const PathShortcutter&) = delete;
  PathShortcutter& operator=(const PathShortcutter&) = delete;

  // The shortcut path (same start and end pose). An invalid input comes back unchanged.
  Path shortcut(const Path& path, const GridCollisionChecker& checker) const;
  // The SearchCost of a path, starting ahead and straight; +infinity when it collides.
  double cost(const Path& path, const GridCollisionChecker& checker) const;

 private:
  ompl::base::StateSpacePtr space_;
  MotionModelKind kind_;
  double radius_m_;
  SearchCost cost_;
  ompl::base::State* from_;  // scratch states for Reeds-Shepp curves
  ompl::base::State* to_;
};

}  // namespace tandem::usv
