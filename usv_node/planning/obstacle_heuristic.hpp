// The obstacle-aware half of the search heuristic: the 2-D distance to the
// goal around the obstacles, by Dijkstra on a grid, from the goal outwards,
// kept until the goal or the map changes.
//
// It must not overestimate, so every approximation leans the other way:
//  - a Dijkstra cell is open when any point in it could be valid: the
//    largest distance-field value among the map cells whose values enter the
//    bilinear interpolation anywhere in the cell reaches the hull radius
//    (a superset of the valid positions, so every real path stays in open
//    cells);
//  - moves go to the 8 neighbours (diagonals across corners allowed) and the
//    8 knight's moves (when either cell beside one is open), with integer
//    weights 5, 7 and 11 (below 5, 5 sqrt 2, 5 sqrt 5), run as a bucket
//    queue (Dial's algorithm: O(cells), no heap);
//  - that metric exceeds 5 x the straight-line distance by at most 1.98 %
//    (at the worst angle, between the straight and the knight's move), so
//    distances are divided by that, and one cell diagonal is taken off for
//    the positions of start and goal within their cells.
// The seeds are the open cells that touch the goal disc.
//
// With HeuristicConfig::clearance_aware the Dijkstra also charges the
// search's clearance penalty (SearchCost), at the smallest rate any point of
// a cell could have (from the same largest distance value), so in cluttered
// water h follows the real cost instead of falling 20 to 40 % short of it.
// Weights are rounded down to integers of 1 / (5 * weight_quantum) cell.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "usv_node/planning/collision_checker.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

class ObstacleHeuristic {
 public:
  ObstacleHeuristic(const HeuristicConfig& config, const PenaltyConfig& penalties);

  // Makes the distances ready for this goal on the checker's map: recomputes
  // unless they were computed for the same goal position, tolerance, map and
  // radius and invalidate() was not called since. Returns true when it
  // recomputed.
  bool prepare(const GridCollisionChecker& checker, const PlanGoal& goal);
  // The map changed: the next prepare() recomputes.
  void invalidate() { valid_ = false; }

  // Lower bound on the cost of a path from (x, y) to the goal disc;
  // +infinity when no path exists on the Dijkstra grid (then none exists at
  // all). Not thread-safe (it may carry the lazy Dijkstra on).
  double cost_to_go(double x_m, double y_m) const;
  int computations() const { return computations_; }

 private:
  void compute_open_cells(const GridCollisionChecker& checker);
  void run_dijkstra(const PlanGoal& goal);  // seeds the queue
  void expand_bucket() const;               // settles the cells of one cost

  static constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();

  HeuristicConfig config_;
  PenaltyConfig penalties_;
  core::GridGeometry grid_;
  std::vector<std::uint8_t> open_;
  std::vector<std::uint16_t> rate_;  // cost per metre in the cell, fixed point (>= 1)
  // The Dijkstra runs lazily: cost_to_go() carries it on until the cell it
  // asks for is final, so a search near the goal never pays for the whole map.
  mutable std::vector<std::uint32_t> units_;  // cost in units of resolution / (5 * quantum)
  mutable std::vector<std::vector<std::int32_t>> buckets_;
  mutable std::uint32_t current_ = 0;  // the bucket being worked on
  mutable std::size_t pending_ = 0;    // queue entries left
  static constexpr int kMoveCount = 16;
  std::ptrdiff_t move_offset_[kMoveCount] = {};
  std::ptrdiff_t side_offset_[kMoveCount][2] = {};
  std::uint32_t scaled_weight_[kMoveCount] = {};
  double slack_m_ = 0.0;
  std::vector<float> row_max_;  // work buffer of the max-pooling
  bool valid_ = false;
  int computations_ = 0;
  // What the distances were computed for.
  const core::DistanceField* field_ = nullptr;
  double radius_m_ = 0.0;
  double goal_x_m_ = 0.0, goal_y_m_ = 0.0, goal_tolerance_m_ = 0.0;
};

}  // namespace tandem::usv
