// The USV's map: the UAV's obstacle point sets and the USV's own range scans
// fused into one log-odds occupancy grid, and the distance field over it.
//
//  - An obstacle cloud marks a hit in every cell holding one of its points
//    (points are first binned per cell, so a cell counts once per cloud), and
//    a miss in every other cell of the region the sensor saw: obstacles that
//    move away are cleared within a few clouds.
//  - A range scan marks misses along each beam (Bresenham) and a hit at its
//    end; a beam without a return clears up to the sensor's range.
//  - The operating area is a geofence: cells outside it count as occupied
//    in the distance field, so the planner, the optimiser's clearance and the
//    checks of the tracked path keep the whole hull inside the area (the
//    grid's margin beyond the area still maps what is seen there).
//  - The distance field is recomputed when the occupancy changed; a planner
//    treats a position as free when its distance exceeds the hull
//    footprint's inflation radius (core::HullFootprint: inflation by
//    distance, exact).
// No DDS types here: usv_node converts messages into these inputs.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "shared/core/distance_field.hpp"
#include "shared/core/occupancy_grid.hpp"

namespace tandem::usv {

struct MapConfig {
  double resolution_m = 0.25;
  double margin_m = 5.0;            // the grid extends this far beyond the operating area
  bool geofence = true;             // outside the operating area counts as occupied
  double max_distance_m = 30.0;     // distance field cap
  double min_point_height_m = 0.0;  // cloud points lower than this above the water are ignored
  core::LogOddsParams log_odds;
};

struct CloudInput {
  std::vector<Eigen::Vector2d> points_m;           // world x, y of obstacle points
  std::vector<std::uint32_t> cluster_ids;          // one per point (its connected component); may be empty
  std::vector<Eigen::Vector2d> observed_region_m;  // polygon; empty: unknown (no misses)
  std::uint64_t stamp_ns = 0;                      // when it was observed (the camera frame's stamp)
};

struct ScanInput {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;  // +inf: no return; NaN: no information (not traced)
  std::uint64_t stamp_ns = 0;   // when it was measured
};

class ObstacleMap {
 public:
  // The map over [x_min, x_max] x [y_min, y_max] (the operating area) plus margin.
  ObstacleMap(double x_min_m, double x_max_m, double y_min_m, double y_max_m, const MapConfig& config);

  void add_cloud(const CloudInput& cloud);
  void add_scan(const ScanInput& scan);
  // The footprints of the obstacles that move (the tracker's moving tracks),
  // occupied in the distance field until the next call, never in the grid:
  // a vessel is kept out where it is, and leaves no trail behind.
  void set_moving_obstacles(const std::vector<std::vector<Eigen::Vector2d>>& footprints);
  // Recomputes the distance field if the occupancy or the moving obstacles
  // changed; true when it did.
  bool update_distance_field();

  const core::OccupancyGrid& grid() const { return grid_; }
  core::OccupancyGrid& mutable_grid() { return grid_; }
  const core::DistanceField& distance_field() const { return field_; }
  // Increases whenever the distance field changes (planners cache against it).
  std::uint64_t version() const { return version_; }

 private:
  void trace_ray(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool hit_at_end);
  void compute_field();
  core::OccupancyGrid grid_;
  std::vector<std::uint8_t> outside_area_;  // per cell: 1 outside the operating area (empty: no geofence)
  std::vector<std::size_t> moving_cells_;   // cells under a moving obstacle's footprint
  bool moving_changed_ = false;
  core::DistanceField field_;
  std::uint64_t version_ = 0;
  std::vector<std::uint32_t> cloud_stamp_;  // per cell: the cloud that last hit it
  std::uint32_t cloud_counter_ = 0;
};

}  // namespace tandem::usv
