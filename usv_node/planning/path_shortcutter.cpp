#include "usv_node/planning/path_shortcutter.hpp"

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "usv_node/planning/analytic_expansion.hpp"

namespace tandem::usv {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A shortcut must save at least this much cost (metres) to be taken.
constexpr double kMinSavingM = 1e-6;
}  // namespace

PathShortcutter::PathShortcutter(ompl::base::StateSpacePtr space, MotionModelKind kind, double radius_m,
                                 const SearchCost& cost)
    : space_(std::move(space)), kind_(kind), radius_m_(radius_m), cost_(cost) {
  from_ = space_->allocState();
  to_ = space_->allocState();
}

PathShortcutter::~PathShortcutter() {
  space_->freeState(from_);
  space_->freeState(to_);
}

double PathShortcutter::cost(const Path& path, const GridCollisionChecker& checker) const {
  double total = 0.0;
  MotionHistory history;
  for (const PathSegment& seg : path.segments()) {
    double clearance = 0.0;
    if (!checker.segment_valid(seg, &clearance)) return kInfinity;
    total += cost_.segment_cost(seg, clearance, history);
    history = SearchCost::after(seg);
  }
  return total;
}

Path PathShortcutter::shortcut(const Path& path, const GridCollisionChecker& checker) const {
  const auto& segments = path.segments();
  const std::size_t n = segments.size();
  if (n < 2) return path;
  // Waypoint k is the start of segment k; waypoint n the end of the path.
  // cumulative[k]: cost from the start to waypoint k along the path.
  std::vector<Pose2> waypoints(n + 1);
  std::vector<double> cumulative(n + 1, 0.0);
  MotionHistory history;
  for (std::size_t k = 0; k < n; ++k) {
    waypoints[k] = segments[k].start;
    double clearance = 0.0;
    if (!checker.segment_valid(segments[k], &clearance)) return path;
    cumulative[k + 1] = cumulative[k] + cost_.segment_cost(segments[k], clearance, history);
    history = SearchCost::after(segments[k]);
  }
  waypoints[n] = path.end();

  Path out;
  std::size_t i = 0;
  while (i < n) {
    std::size_t reached = i + 1;  // the path's own segment always works
    Path best;
    for (std::size_t j = n; j > i + 1; j = i + (j - i) / 2) {
      Path curve = shortest_curve(*space_, kind_, radius_m_, waypoints[i], waypoints[j], from_, to_);
      if (curve.empty()) continue;
      const double c = cost(curve, checker);
      if (c < cumulative[j] - cumulative[i] - kMinSavingM) {
        reached = j;
        best = std::move(curve);
        break;
      }
    }
    if (best.empty()) {
      out.append(segments[i]);
    } else {
      out.append(best);
    }
    i = reached;
  }
  return out;
}

}  // namespace tandem::usv
