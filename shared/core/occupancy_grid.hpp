// A 2-D log-odds occupancy grid over the operating area (x north, y east).
//
// Cell (ix, iy) covers [origin_x + ix*res, origin_x + (ix+1)*res) x
// [origin_y + iy*res, ...). Each cell holds the log-odds of being occupied:
// a hit adds log_odds_hit, a miss adds log_odds_miss (negative), clamped to
// [log_odds_min, log_odds_max], so an obstacle that moves away is cleared by
// the misses that follow it. A cell is occupied above occupied_threshold.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace tandem::core {

struct GridGeometry {
  double origin_x_m = 0.0;  // lower corner
  double origin_y_m = 0.0;
  double resolution_m = 0.25;
  int size_x = 800;  // cells along x (north)
  int size_y = 400;  // cells along y (east)

  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size_x && iy < size_y; }
  int cell_x(double x_m) const;  // may be outside [0, size_x)
  int cell_y(double y_m) const;
  Eigen::Vector2d centre(int ix, int iy) const;
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * size_x + ix; }
  std::size_t cells() const { return static_cast<std::size_t>(size_x) * size_y; }
  // The grid covering an area of these bounds at `resolution_m`.
  static GridGeometry covering(double x_min_m, double x_max_m, double y_min_m, double y_max_m, double resolution_m);
};

struct LogOddsParams {
  float hit = 0.85f;   // log(p/(1-p)) added per hit (p ~ 0.7)
  float miss = -0.4f;  // added per miss (p ~ 0.4)
  float min = -2.0f;   // clamps: bounded memory of the past, so changes show quickly
  float max = 3.5f;
  float occupied_threshold = 0.5f;
};

class OccupancyGrid {
 public:
  OccupancyGrid(const GridGeometry& geometry, const LogOddsParams& params = LogOddsParams{});

  const GridGeometry& geometry() const { return geometry_; }
  const LogOddsParams& params() const { return params_; }

  float log_odds(int ix, int iy) const { return log_odds_[geometry_.index(ix, iy)]; }
  bool occupied(int ix, int iy) const { return log_odds(ix, iy) > params_.occupied_threshold; }
  // Occupied cells as a byte mask (1 occupied), row-major by iy then ix.
  std::vector<std::uint8_t> occupancy_mask() const;

  // One observation of a cell (out-of-grid cells are ignored).
  void hit(int ix, int iy);
  void miss(int ix, int iy);
  // Marks occupied / free directly (ground truth, tests).
  void set_occupied(int ix, int iy, bool occupied);

  // Changes since the last call of take_changed(): cells whose occupancy
  // flipped. Lets the distance field and the planner know when to redo work.
  bool take_changed();

 private:
  void add(int ix, int iy, float delta);
  GridGeometry geometry_;
  LogOddsParams params_;
  std::vector<float> log_odds_;
  bool changed_ = false;
};

}  // namespace tandem::core
