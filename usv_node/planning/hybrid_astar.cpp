#include "usv_node/planning/hybrid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::usv {

namespace {
// Nodes reserved up front; the pool grows (once) if a search needs more.
constexpr std::size_t kInitialNodeCapacity = 1u << 16;
}  // namespace

double SearchHeuristic::cost_to_go(const Pose2& pose) const {
  const double obstacles = obstacles_.cost_to_go(pose.x_m, pose.y_m);
  if (!std::isfinite(obstacles)) return obstacles;
  return std::max(obstacles, nonholonomic_.cost_to_go(pose));
}

HybridAStar::HybridAStar(const core::GridGeometry& map, const MotionPrimitiveSet& primitives,
                         const LatticeConfig& lattice, const SearchConfig& search, const SearchCost& cost)
    : primitives_(primitives), lattice_(lattice), config_(search), cost_(cost) {
  origin_x_m_ = map.origin_x_m;
  origin_y_m_ = map.origin_y_m;
  cells_x_ = std::max(1, static_cast<int>(std::ceil(map.size_x * map.resolution_m / lattice.resolution_m)));
  cells_y_ = std::max(1, static_cast<int>(std::ceil(map.size_y * map.resolution_m / lattice.resolution_m)));
  cell_node_.assign(static_cast<std::size_t>(cells_x_) * cells_y_ * primitives.heading_bins(), -1);
  nodes_.reserve(kInitialNodeCapacity);
  open_.reserve(kInitialNodeCapacity);
}

bool HybridAStar::worse(const OpenEntry& a, const OpenEntry& b) {
  // std heaps keep the "largest" on top: a is worse than b when its f is
  // higher; ties go to the deeper node (higher g), then to the older node.
  if (a.f != b.f) return a.f > b.f;
  if (a.g != b.g) return a.g < b.g;
  return a.node > b.node;
}

std::int32_t HybridAStar::cell_of(const Pose2& pose, int heading_bin) const {
  const int cx = static_cast<int>(std::floor((pose.x_m - origin_x_m_) / lattice_.resolution_m));
  const int cy = static_cast<int>(std::floor((pose.y_m - origin_y_m_) / lattice_.resolution_m));
  if (cx < 0 || cy < 0 || cx >= cells_x_ || cy >= cells_y_) return -1;
  return static_cast<std::int32_t>((static_cast<std::size_t>(cy) * cells_x_ + cx) * primitives_.heading_bins() +
                                   heading_bin);
}

bool HybridAStar::in_goal(const Pose2& pose, const PlanGoal& goal) const {
  if (distance_m(pose, goal.pose) > goal.tolerance_m) return false;
  return goal.heading_free || std::abs(wrap_angle(pose.psi_rad - goal.pose.psi_rad)) <= goal.heading_tolerance_rad;
}

MotionHistory HybridAStar::history_of(const Node& node) const {
  if (node.primitive < 0) return MotionHistory{};
  const MotionPrimitive& p = primitives_.primitives()[static_cast<std::size_t>(node.primitive)];
  return {p.heading_rate_1pm, p.direction, p.speed_mps};
}

Path HybridAStar::path_to(std::int32_t node) const {
  std::vector<PathSegment> reversed;
  for (std::int32_t i = node; i >= 0 && nodes_[static_cast<std::size_t>(i)].parent >= 0;
       i = nodes_[static_cast<std::size_t>(i)].parent) {
    const Node& n = nodes_[static_cast<std::size_t>(i)];
    const MotionPrimitive& p = primitives_.primitives()[static_cast<std::size_t>(n.primitive)];
    PathSegment seg;
    seg.start = nodes_[static_cast<std::size_t>(n.parent)].pose;
    seg.length_m = p.length_m;
    seg.heading_rate_1pm = p.heading_rate_1pm;
    seg.direction = p.direction;
    seg.speed_mps = p.speed_mps;
    seg.manoeuvre = p.manoeuvre;
    reversed.push_back(seg);
  }
  Path path;
  for (auto it = reversed.rbegin(); it != reversed.rend(); ++it) path.append(*it);
  return path;
}

void HybridAStar::reset_cells() {
  for (const Node& n : nodes_) {
    if (n.cell >= 0 && n.layer == 0) cell_node_[static_cast<std::size_t>(n.cell)] = -1;
  }
  layered_node_.clear();
  nodes_.clear();
  open_.clear();
}

std::int32_t HybridAStar::occupant(std::int32_t cell, int layer) const {
  if (layer == 0) return cell_node_[static_cast<std::size_t>(cell)];
  const auto it = layered_node_.find(static_cast<std::int64_t>(cell) * config_.delay_layers + layer);
  return it == layered_node_.end() ? -1 : it->second;
}

void HybridAStar::set_occupant(std::int32_t cell, int layer, std::int32_t node) {
  if (layer == 0) {
    cell_node_[static_cast<std::size_t>(cell)] = node;
  } else {
    layered_node_[static_cast<std::int64_t>(cell) * config_.delay_layers + layer] = node;
  }
}

SearchResult HybridAStar::search(const Pose2& start, const PlanGoal& goal, const GridCollisionChecker& checker,
                                 const SearchHeuristic& heuristic, AnalyticExpansion& analytic,
                                 const std::function<bool()>& stop) {
  reset_cells();
  SearchResult result;
  const int bins = primitives_.heading_bins();

  Node first;
  first.pose = start;
  first.pose.psi_rad = wrap_angle(start.psi_rad);
  first.h = heuristic.cost_to_go(first.pose);
  first.cell = cell_of(first.pose, 0);
  nodes_.push_back(first);
  if (first.cell >= 0) cell_node_[static_cast<std::size_t>(first.cell)] = 0;
  open_.push_back({config_.heuristic_weight * first.h, 0.0, 0});

  std::int32_t best = 0;  // most promising expanded node, for a partial path
  int since_analytic = std::numeric_limits<int>::max() / 2;
  auto finish_partial = [&](SearchOutcome outcome) {
    result.outcome = outcome;
    result.path = path_to(best);
    result.cost = nodes_[static_cast<std::size_t>(best)].g;
    result.nodes = static_cast<int>(nodes_.size());
    return result;
  };

  while (!open_.empty()) {
    if (result.expansions % config_.termination_check_interval == 0 && result.expansions > 0 && stop && stop()) {
      return finish_partial(SearchOutcome::kStopped);
    }
    if (result.expansions >= config_.max_expansions) return finish_partial(SearchOutcome::kNodeLimit);
    std::pop_heap(open_.begin(), open_.end(), worse);
    const OpenEntry entry = open_.back();
    open_.pop_back();
    // Copy: nodes_ may grow (and move) below.
    const Node current = nodes_[static_cast<std::size_t>(entry.node)];
    if (current.closed || entry.g != current.g) continue;  // stale entry
    nodes_[static_cast<std::size_t>(entry.node)].closed = true;
    ++result.expansions;
    const Node& best_node = nodes_[static_cast<std::size_t>(best)];
    if (current.h < best_node.h || (current.h == best_node.h && current.g < best_node.g)) best = entry.node;

    if (in_goal(current.pose, goal)) {
      result.outcome = SearchOutcome::kReachedGoal;
      result.path = path_to(entry.node);
      result.cost = current.g;
      result.nodes = static_cast<int>(nodes_.size());
      return result;
    }
    const MotionHistory history = history_of(current);
    ++since_analytic;
    if (since_analytic >= static_cast<int>(current.h / config_.analytic_expansion_spacing_m)) {
      since_analytic = 0;
      ++result.analytic_attempts;
      Path curve;
      double curve_cost = 0.0;
      if (analytic.connect(current.pose, history, goal, checker, cost_, curve, curve_cost) &&
          (!traffic_ || (traffic_->path_clear(curve, current.t_s, traffic_speed_mps_) &&
                         traffic_->rules_cost(curve, current.t_s, traffic_speed_mps_) <= 0.0))) {
        result.outcome = SearchOutcome::kReachedGoal;
        result.path = path_to(entry.node);
        result.path.append(curve);
        result.cost = current.g + curve_cost;
        result.analytic_expansion = true;
        result.nodes = static_cast<int>(nodes_.size());
        return result;
      }
    }

    const auto& prims = primitives_.primitives();
    for (std::size_t k = 0; k < prims.size(); ++k) {
      const MotionPrimitive& p = prims[k];
      // Slowing down on a straight line only pays against a vessel's time.
      if (p.manoeuvre == Manoeuvre::kSlowAhead && !traffic_) continue;
      PathSegment seg;
      seg.start = current.pose;
      seg.length_m = p.length_m;
      seg.heading_rate_1pm = p.heading_rate_1pm;
      seg.direction = p.direction;
      seg.speed_mps = p.speed_mps;
      seg.manoeuvre = p.manoeuvre;
      const Pose2 end = seg.end();
      const int bin = ((current.heading_bin + p.heading_bins) % bins + bins) % bins;
      const std::int32_t cell = cell_of(end, bin);
      if (cell < 0) continue;  // off the lattice (off the map)
      // Against vessels the time is part of the state: the segment's time
      // beyond the planning speed's puts its end in a later delay layer.
      double t_end = current.t_s;
      double delay = 0.0;
      int layer = 0;
      if (traffic_) {
        t_end = current.t_s + traffic_->segment_duration_s(seg, traffic_speed_mps_);
        delay = current.delay_s + std::max(0.0, t_end - current.t_s - seg.length_m / traffic_speed_mps_);
        layer = std::min(config_.delay_layers - 1, static_cast<int>(delay / config_.delay_layer_s));
      }
      const std::int32_t occupant = this->occupant(cell, layer);
      if (occupant >= 0 && nodes_[static_cast<std::size_t>(occupant)].closed) continue;
      double clearance = 0.0;
      if (!checker.segment_valid(seg, &clearance)) continue;
      if (traffic_ && !traffic_->segment_clear(seg, current.t_s, traffic_speed_mps_, &t_end)) continue;
      double g = current.g + cost_.segment_cost(seg, clearance, history);
      if (traffic_) g += traffic_->rules_cost(seg, current.t_s, traffic_speed_mps_);
      if (occupant >= 0 && nodes_[static_cast<std::size_t>(occupant)].g <= g) continue;
      const double h = heuristic.cost_to_go(end);
      if (!std::isfinite(h)) continue;  // the goal cannot be reached from there
      Node next;
      next.pose = end;
      next.t_s = t_end;
      next.delay_s = delay;
      next.layer = static_cast<std::int16_t>(layer);
      next.g = g;
      next.h = h;
      next.parent = entry.node;
      next.cell = cell;
      next.primitive = static_cast<std::int16_t>(k);
      next.heading_bin = static_cast<std::int16_t>(bin);
      std::int32_t index = occupant;
      if (occupant >= 0) {
        nodes_[static_cast<std::size_t>(occupant)] = next;  // open and dearer: replace in place
      } else {
        index = static_cast<std::int32_t>(nodes_.size());
        nodes_.push_back(next);
        set_occupant(cell, layer, index);
      }
      open_.push_back({g + config_.heuristic_weight * h, g, index});
      std::push_heap(open_.begin(), open_.end(), worse);
    }
  }
  return finish_partial(SearchOutcome::kExhausted);
}

}  // namespace tandem::usv
