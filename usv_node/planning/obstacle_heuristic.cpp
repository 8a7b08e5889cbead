#include "usv_node/planning/obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::usv {

namespace {
// Move weights in units of a fifth of a cell, rounded down: straight 5,
// diagonal 7 (< 5 sqrt 2), knight's move 11 (< 5 sqrt 5).
constexpr std::uint32_t kStraightUnits = 5;
constexpr std::uint32_t kDiagonalUnits = 7;
constexpr std::uint32_t kKnightUnits = 11;
constexpr int kMoves = 16;
// The 8 neighbours and the 8 knight's moves.
constexpr int kDx[kMoves] = {1, -1, 0, 0, 1, 1, -1, -1, 2, 2, -2, -2, 1, 1, -1, -1};
constexpr int kDy[kMoves] = {0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 2, -2, 2, -2};
constexpr std::uint32_t kWeight[kMoves] = {kStraightUnits, kStraightUnits, kStraightUnits, kStraightUnits,
                                           kDiagonalUnits, kDiagonalUnits, kDiagonalUnits, kDiagonalUnits,
                                           kKnightUnits,   kKnightUnits,   kKnightUnits,   kKnightUnits,
                                           kKnightUnits,   kKnightUnits,   kKnightUnits,   kKnightUnits};
static_assert(kMoves == 16, "the header sizes its move tables for 16 moves");
// Cost rates in fixed point: kRateOne is a rate of 1 (no penalty).
constexpr std::uint32_t kRateOne = 256;
constexpr int kRateShift = 8;
// Worst ratio of that metric to 5 x the straight-line distance: on the edge
// of its unit ball between (1, 0) / 5 and (2, 1) / 11, whose distance from
// the origin is 1 / (5 ratio): ratio = sqrt(0.0182^2 + 0.0909^2) / 0.01818.
const double kMetricRatio = std::hypot(2.0 / 11.0 - 1.0 / 5.0, 1.0 / 11.0) / (5.0 * (1.0 / 5.0) * (1.0 / 11.0));
constexpr double kSqrt2 = 1.41421356237309505;
}  // namespace

ObstacleHeuristic::ObstacleHeuristic(const HeuristicConfig& config, const PenaltyConfig& penalties)
    : config_(config), penalties_(penalties) {
  if (!config_.clearance_aware) penalties_.clearance = 0.0;
  // Weights are at most 11 * (1 + clearance penalty) * quantum: one bucket more.
  const auto max_weight =
      static_cast<std::size_t>(std::ceil(kKnightUnits * (1.0 + penalties_.clearance) * config_.weight_quantum));
  buckets_.resize(max_weight + 1);
  // Start and goal may lie anywhere in their cells: half a diagonal each, at
  // the highest cost rate.
  slack_m_ = kSqrt2 * config_.resolution_m * (1.0 + penalties_.clearance);
}

bool ObstacleHeuristic::prepare(const GridCollisionChecker& checker, const PlanGoal& goal) {
  const bool same = valid_ && field_ == &checker.field() && radius_m_ == checker.inflation_radius_m() &&
                    goal_x_m_ == goal.pose.x_m && goal_y_m_ == goal.pose.y_m && goal_tolerance_m_ == goal.tolerance_m;
  if (same) return false;
  const core::GridGeometry& map = checker.geometry();
  const double width_m = map.size_x * map.resolution_m;
  const double height_m = map.size_y * map.resolution_m;
  const core::GridGeometry wanted = core::GridGeometry::covering(
      map.origin_x_m, map.origin_x_m + width_m, map.origin_y_m, map.origin_y_m + height_m, config_.resolution_m);
  if (wanted.size_x != grid_.size_x || wanted.size_y != grid_.size_y || open_.size() != wanted.cells()) {
    grid_ = wanted;
    open_.assign(grid_.cells(), 0);
    rate_.assign(grid_.cells(), kRateOne);
    units_.assign(grid_.cells(), kUnreached);
  }
  grid_ = wanted;
  compute_open_cells(checker);
  run_dijkstra(goal);
  valid_ = true;
  ++computations_;
  field_ = &checker.field();
  radius_m_ = checker.inflation_radius_m();
  goal_x_m_ = goal.pose.x_m;
  goal_y_m_ = goal.pose.y_m;
  goal_tolerance_m_ = goal.tolerance_m;
  return true;
}

void ObstacleHeuristic::compute_open_cells(const GridCollisionChecker& checker) {
  const core::DistanceField& field = checker.field();
  const core::GridGeometry& map = field.geometry();
  const double res = map.resolution_m;
  const float radius = static_cast<float>(checker.inflation_radius_m());
  // Map cells whose values enter the interpolation inside [a, b) along one
  // axis: those around the continuous coordinates (a - origin) / res - 0.5 ...
  auto first_cell = [&](double a_m, double origin_m) {
    return static_cast<int>(std::floor((a_m - origin_m) / res - 0.5));
  };
  auto range = [&](int cell, double origin_m, int size, int* lo, int* hi) {
    const double a = origin_m + cell * grid_.resolution_m;
    *lo = std::max(0, first_cell(a, origin_m));
    *hi = std::min(size - 1, first_cell(a + grid_.resolution_m, origin_m) + 1);
  };
  // Max-pooling, separably: along x within every map row, then along y.
  std::vector<int> x_lo(grid_.size_x), x_hi(grid_.size_x);
  for (int cx = 0; cx < grid_.size_x; ++cx) range(cx, map.origin_x_m, map.size_x, &x_lo[cx], &x_hi[cx]);
  row_max_.assign(static_cast<std::size_t>(grid_.size_x) * map.size_y, 0.0f);
  const std::vector<float>& d = field.data();
  for (int iy = 0; iy < map.size_y; ++iy) {
    const float* row = d.data() + map.index(0, iy);
    float* out = row_max_.data() + static_cast<std::size_t>(iy) * grid_.size_x;
    for (int cx = 0; cx < grid_.size_x; ++cx) {
      float m = 0.0f;
      for (int ix = x_lo[cx]; ix <= x_hi[cx]; ++ix) m = std::max(m, row[ix]);
      out[cx] = m;
    }
  }
  std::vector<float> column_max(grid_.size_x);
  for (int cy = 0; cy < grid_.size_y; ++cy) {
    int lo, hi;
    range(cy, map.origin_y_m, map.size_y, &lo, &hi);
    std::fill(column_max.begin(), column_max.end(), 0.0f);
    for (int iy = lo; iy <= hi; ++iy) {
      const float* row = row_max_.data() + static_cast<std::size_t>(iy) * grid_.size_x;
      for (int cx = 0; cx < grid_.size_x; ++cx) column_max[cx] = std::max(column_max[cx], row[cx]);
    }
    for (int cx = 0; cx < grid_.size_x; ++cx) {
      const std::size_t i = grid_.index(cx, cy);
      open_[i] = column_max[cx] >= radius ? 1 : 0;
      const double best_clearance = column_max[cx] - radius;
      const double factor =
          1.0 + penalties_.clearance * std::max(0.0, 1.0 - best_clearance / penalties_.clearance_distance_m);
      rate_[i] = static_cast<std::uint16_t>(factor * kRateOne);  // rounded down: still a lower bound
    }
  }
}

void ObstacleHeuristic::run_dijkstra(const PlanGoal& goal) {
  std::fill(units_.begin(), units_.end(), kUnreached);
  for (auto& b : buckets_) b.clear();
  pending_ = 0;
  current_ = 0;
  // Seeds: open cells that touch the goal disc.
  const double tol = goal.tolerance_m;
  const double gx = goal.pose.x_m, gy = goal.pose.y_m;
  const int x0 = std::max(0, grid_.cell_x(gx - tol)), x1 = std::min(grid_.size_x - 1, grid_.cell_x(gx + tol));
  const int y0 = std::max(0, grid_.cell_y(gy - tol)), y1 = std::min(grid_.size_y - 1, grid_.cell_y(gy + tol));
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      const double ax = grid_.origin_x_m + cx * grid_.resolution_m;
      const double ay = grid_.origin_y_m + cy * grid_.resolution_m;
      const double nx = std::clamp(gx, ax, ax + grid_.resolution_m) - gx;
      const double ny = std::clamp(gy, ay, ay + grid_.resolution_m) - gy;
      const std::size_t i = grid_.index(cx, cy);
      if (nx * nx + ny * ny <= tol * tol && open_[i]) {
        units_[i] = 0;
        buckets_[0].push_back(static_cast<std::int32_t>(i));
        ++pending_;
      }
    }
  }
  // The moves, as index offsets too, so that cells away from the edge need
  // no bounds checks. A knight's move passes one of the two cells
  // (kDx, kDy) - (kSideX, kSideY) and that one mirrored.
  const int sx = grid_.size_x;
  for (int n = 0; n < kMoves; ++n) {
    move_offset_[n] = kDy[n] * sx + kDx[n];
    const bool knight = std::abs(kDx[n]) + std::abs(kDy[n]) == 3;
    const bool wide = std::abs(kDx[n]) == 2;
    side_offset_[n][0] = knight ? (wide ? kDx[n] / 2 : 0) + (wide ? 0 : kDy[n] / 2) * sx : 0;
    side_offset_[n][1] = knight ? (wide ? kDx[n] / 2 : kDx[n]) + (wide ? kDy[n] : kDy[n] / 2) * sx : 0;
    scaled_weight_[n] = kWeight[n] * static_cast<std::uint32_t>(config_.weight_quantum);
  }
}

void ObstacleHeuristic::expand_bucket() const {
  std::vector<std::int32_t>& bucket = buckets_[current_ % buckets_.size()];
  const int sx = grid_.size_x, sy = grid_.size_y;
  // Relaxations push into other buckets only (weights >= 1, < bucket count).
  for (std::size_t k = 0; k < bucket.size(); ++k) {
    const auto i = static_cast<std::size_t>(bucket[k]);
    --pending_;
    if (units_[i] != current_) continue;  // reached more cheaply since it was queued
    const int cx = static_cast<int>(i % sx);
    const int cy = static_cast<int>(i / sx);
    const bool interior = cx >= 2 && cy >= 2 && cx < sx - 2 && cy < sy - 2;
    for (int n = 0; n < kMoves; ++n) {
      if (!interior && !grid_.contains(cx + kDx[n], cy + kDy[n])) continue;
      const std::size_t j = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + move_offset_[n]);
      // No rate is below 1: when even the unpenalised move does not improve
      // on j, nothing will (the common case once the front has passed).
      if (current_ + scaled_weight_[n] >= units_[j] || !open_[j]) continue;
      // The cheapest rate of the cells the move may pass: a lower bound.
      std::uint32_t rate = std::min(rate_[i], rate_[j]);
      if (side_offset_[n][0] != side_offset_[n][1]) {
        // A knight's move: passing either cell beside it will do (the
        // permissive choice keeps the bound a bound).
        const std::size_t a = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + side_offset_[n][0]);
        const std::size_t b = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + side_offset_[n][1]);
        if (!open_[a] && !open_[b]) continue;
        if (open_[a]) rate = std::min<std::uint32_t>(rate, rate_[a]);
        if (open_[b]) rate = std::min<std::uint32_t>(rate, rate_[b]);
      }
      const std::uint32_t weight = std::max<std::uint32_t>(1, (scaled_weight_[n] * rate) >> kRateShift);
      const std::uint32_t candidate = current_ + weight;
      if (candidate >= units_[j]) continue;
      units_[j] = candidate;
      buckets_[candidate % buckets_.size()].push_back(static_cast<std::int32_t>(j));
      ++pending_;
    }
  }
  bucket.clear();
  ++current_;
}

double ObstacleHeuristic::cost_to_go(double x_m, double y_m) const {
  const int cx = grid_.cell_x(x_m), cy = grid_.cell_y(y_m);
  if (!grid_.contains(cx, cy)) return std::numeric_limits<double>::infinity();
  const std::size_t i = grid_.index(cx, cy);
  // Lazily: run the Dijkstra on until this cell is final (its cost below the
  // bucket being worked on) or nothing is left to do.
  while (pending_ > 0 && !(units_[i] < current_)) expand_bucket();
  const std::uint32_t u = units_[i];
  if (u == kUnreached) return std::numeric_limits<double>::infinity();
  const double metric_m = u * (grid_.resolution_m / (kStraightUnits * config_.weight_quantum));
  return std::max(0.0, metric_m / kMetricRatio - slack_m_);
}

}  // namespace tandem::usv
