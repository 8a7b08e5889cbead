// The search: Hybrid A* on a state lattice (x, y, heading bin), the paper's
// algorithm 1.
//
// Nodes hold a continuous pose; the lattice only decides which nodes are
// "the same": one per cell of (x, y) at LatticeConfig::resolution_m and
// heading bin. The open list is ordered by f = g + w h (w =
// SearchConfig::heuristic_weight, 1 for plain A*), h the larger of the
// non-holonomic and the obstacle-aware heuristic; ties go to the deeper
// node. Expanding a node:
//   1. arrived when it lies in the goal region (PlanGoal);
//   2. every so often (more often near the goal) the analytic expansion tries
//      a collision-free curve to the goal: success ends the search;
//   3. otherwise each motion primitive gives a successor: collision-checked
//      along its whole length, costed (SearchCost), dropped when its cell is
//      closed or holds an open node that is at least as cheap.
// Stopping early (time budget, node limit) or running out of nodes gives the
// path to the expanded node closest to the goal by the heuristic, flagged as
// partial.
//
// All buffers are sized at construction and reused: a search allocates only
// when it needs more nodes than any search before it.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "usv_node/planning/analytic_expansion.hpp"
#include "usv_node/planning/collision_checker.hpp"
#include "usv_node/planning/motion_primitives.hpp"
#include "usv_node/planning/nonholonomic_heuristic.hpp"
#include "usv_node/planning/obstacle_heuristic.hpp"
#include "usv_node/planning/path.hpp"
#include "usv_node/planning/search_cost.hpp"
#include "usv_node/planning/traffic.hpp"

namespace tandem::usv {

// h = max(non-holonomic, obstacle-aware): both are lower bounds, so is the max.
class SearchHeuristic {
 public:
  SearchHeuristic(const NonholonomicHeuristic& nonholonomic, const ObstacleHeuristic& obstacles)
      : nonholonomic_(nonholonomic), obstacles_(obstacles) {}
  double cost_to_go(const Pose2& pose) const;

 private:
  const NonholonomicHeuristic& nonholonomic_;
  const ObstacleHeuristic& obstacles_;
};

enum class SearchOutcome {
  kReachedGoal,  // path ends in the goal region
  kExhausted,    // every reachable lattice state was expanded: no path exists on the lattice
  kStopped,      // the termination condition (time budget) fired
  kNodeLimit,    // SearchConfig::max_expansions reached
};

struct SearchResult {
  SearchOutcome outcome = SearchOutcome::kExhausted;
  Path path;                        // to the goal, or (partial) to the most promising node
  double cost = 0.0;                // SearchCost of `path`
  bool analytic_expansion = false;  // the last part of the path is the analytic curve
  int expansions = 0;
  int nodes = 0;
  int analytic_attempts = 0;
};

class HybridAStar {
 public:
  HybridAStar(const core::GridGeometry& map, const MotionPrimitiveSet& primitives, const LatticeConfig& lattice,
              const SearchConfig& search, const SearchCost& cost);

  // `stop` is asked every SearchConfig::termination_check_interval
  // expansions; true ends the search (kStopped).
  SearchResult search(const Pose2& start, const PlanGoal& goal, const GridCollisionChecker& checker,
                      const SearchHeuristic& heuristic, AnalyticExpansion& analytic, const std::function<bool()>& stop);
  // The vessels every motion is also checked against, at the time the hull
  // reaches it (nullptr: none); motions that name no speed are timed at
  // `speed_mps`. Must outlive the searches.
  void set_traffic(const Traffic* traffic, double speed_mps) {
    traffic_ = traffic;
    traffic_speed_mps_ = speed_mps;
  }

 private:
  struct Node {
    Pose2 pose;
    double t_s = 0.0;  // when the hull gets there (from the start, at the motions' speeds)
    double g = 0.0;
    double h = 0.0;
    std::int32_t parent = -1;
    double delay_s = 0.0;  // behind the cruise schedule (SearchConfig::delay_layer_s); 0 without vessels
    std::int32_t cell = -1;
    std::int16_t primitive = -1;  // from the parent; -1 for the start
    std::int16_t heading_bin = 0;
    std::int16_t layer = 0;  // delay layer: 0 in cell_node_, above in layered_node_
    bool closed = false;
  };
  struct OpenEntry {
    double f;
    double g;
    std::int32_t node;
  };
  static bool worse(const OpenEntry& a, const OpenEntry& b);

  std::int32_t cell_of(const Pose2& pose, int heading_bin) const;
  bool in_goal(const Pose2& pose, const PlanGoal& goal) const;
  MotionHistory history_of(const Node& node) const;
  Path path_to(std::int32_t node) const;
  void reset_cells();

  const MotionPrimitiveSet& primitives_;
  LatticeConfig lattice_;
  SearchConfig config_;
  SearchCost cost_;
  double origin_x_m_, origin_y_m_;
  int cells_x_, cells_y_;
  std::vector<std::int32_t> cell_node_;  // lattice cell -> node index, -1 when unvisited (delay layer 0)
  // (cell, delay layer above 0) -> node index: only a search against vessels has them.
  std::unordered_map<std::int64_t, std::int32_t> layered_node_;
  std::int32_t occupant(std::int32_t cell, int layer) const;  // node index, -1 when unvisited
  void set_occupant(std::int32_t cell, int layer, std::int32_t node);
  std::vector<Node> nodes_;
  std::vector<OpenEntry> open_;
  const Traffic* traffic_ = nullptr;
  double traffic_speed_mps_ = 1.0;
};

}  // namespace tandem::usv
