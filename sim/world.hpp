// The world the vessels move in: an operating area of water with obstacles.
//
// Every obstacle is a vertical prism: a polygon footprint on the water (world
// x north, y east) extruded up to its height. Blocks, piers, shorelines and
// boats are all prisms; boats also move, rigidly, along a path. Any obstacle
// may be in the world for a while only (from appears_at_s, until
// disappears_at_s), for scenarios in which something turns up on the route. A
// WorldSnapshot freezes the obstacles at one time and answers the geometric
// questions the camera, the range sensor and the evaluation ask: where does a
// ray first hit something, is a point inside an obstacle.
//
// Heights: the world is NED, z down, the water surface at z = 0, so an
// obstacle of height h occupies -h <= z <= 0.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tandem::sim {

enum class ObstacleKind { kBlock, kPier, kShoreline, kBoat };
const char* to_string(ObstacleKind kind);

struct Obstacle {
  std::string name;
  ObstacleKind kind = ObstacleKind::kBlock;
  std::vector<Eigen::Vector2d> footprint_m;  // simple polygon, world xy at t = 0
  double height_m = 2.0;                     // above the water
  std::array<std::uint8_t, 3> colour_rgb{120, 110, 100};
  // Motion (boats): the footprint moves rigidly along `path_m` at `speed_mps`,
  // turned to face along the path; path_m[0] is where the footprint's centroid
  // is at t = 0. Empty path: static.
  std::vector<Eigen::Vector2d> path_m;
  double speed_mps = 0.0;
  bool loop = true;  // after the last waypoint: back to the first (else stop there)
  // Presence: in the world for appears_at_s <= t < disappears_at_s (times on
  // the simulation clock, seconds since the scenario started). Default: from
  // the start, for ever. A moving obstacle that appears later sets off from
  // path_m[0] when it appears.
  double appears_at_s = -std::numeric_limits<double>::infinity();
  double disappears_at_s = std::numeric_limits<double>::infinity();

  bool moving() const { return path_m.size() >= 2 && speed_mps > 0.0; }
  // Times within kTimeSlackS count as equal: the simulation clock adds up
  // steps, so the step meant to land on 12 s may read 11.99999999999.
  static constexpr double kTimeSlackS = 1e-9;
  bool present_at(double t_s) const { return t_s + kTimeSlackS >= appears_at_s && t_s + kTimeSlackS < disappears_at_s; }
  // Whether it is in the world at every time (neither appears nor disappears).
  bool always_present() const {
    return appears_at_s == -std::numeric_limits<double>::infinity() &&
           disappears_at_s == std::numeric_limits<double>::infinity();
  }
};

// Axis-aligned operating area in the world plane.
struct Area {
  double x_min_m = 0.0;
  double x_max_m = 200.0;
  double y_min_m = 0.0;
  double y_max_m = 100.0;
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= x_min_m && p.x() <= x_max_m && p.y() >= y_min_m && p.y() <= y_max_m;
  }
};

// One obstacle frozen at one time.
struct Prism {
  std::vector<Eigen::Vector2d> vertices_m;
  double height_m = 0.0;
  int obstacle = -1;  // index into World::obstacles (not the prism's place in the snapshot)
  Eigen::AlignedBox2d bounds;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
};

struct RayHit {
  double distance_m = 0.0;  // along the (unit) ray direction
  int obstacle = -1;        // index into World::obstacles; -1 for the water surface
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, facing the ray (outward for rays from outside)
  bool top = false;                                  // hit the obstacle's top face (not a wall)
};

class WorldSnapshot {
 public:
  WorldSnapshot() = default;
  explicit WorldSnapshot(std::vector<Prism> prisms);

  // First obstacle the ray from `origin` along unit `direction` (NED) meets
  // within `max_distance_m`; nullopt when none does. Water is not a hit.
  std::optional<RayHit> raycast_obstacles(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                          double max_distance_m) const;
  // Like raycast_obstacles, but a downward ray that meets no obstacle hits
  // the water plane z = 0 (obstacle = -1).
  std::optional<RayHit> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double max_distance_m) const;

  // The obstacle whose footprint contains `p` (index into World::obstacles), or -1.
  int obstacle_at(const Eigen::Vector2d& p) const;
  // Distance in the plane from `p` to the nearest footprint (0 inside one).
  double distance_to_obstacles(const Eigen::Vector2d& p) const;

  const std::vector<Prism>& prisms() const { return prisms_; }

 private:
  std::vector<Prism> prisms_;
};

struct World {
  Area area;
  std::vector<Obstacle> obstacles;

  // The obstacles present at time `t_s`, where they are then (boats moved
  // along their paths). Obstacles not present are left out; each prism keeps
  // its obstacle's index into `obstacles`.
  WorldSnapshot at(double t_s) const;
};

// Helpers to build footprints.
std::vector<Eigen::Vector2d> box_footprint(const Eigen::Vector2d& centre_m, double length_m, double width_m,
                                           double yaw_rad);
bool point_in_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
double distance_to_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

}  // namespace tandem::sim
