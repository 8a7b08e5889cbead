#include "sim/scenario.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "shared/core/config_reader.hpp"

namespace tandem::sim {

namespace {

using core::ConfigReader;

Eigen::Vector2d read_point(ConfigReader& r, const std::string& key, bool required) {
  std::vector<double> v;
  if (required) {
    r.require(key, v);
  } else {
    r.read(key, v);
    if (v.empty()) return Eigen::Vector2d::Zero();
  }
  if (v.size() != 2) r.fail(key, "a point [x_m, y_m]");
  return Eigen::Vector2d(v[0], v[1]);
}

std::vector<Eigen::Vector2d> read_polyline(ConfigReader& r, const std::string& key, std::size_t min_points) {
  std::vector<std::vector<double>> rows;
  r.read(key, rows);
  std::vector<Eigen::Vector2d> points;
  for (const auto& row : rows) {
    if (row.size() != 2) r.fail(key, "a list of points [x_m, y_m]");
    points.emplace_back(row[0], row[1]);
  }
  if (points.size() < min_points) {
    r.fail(key, "a list of at least " + std::to_string(min_points) + " points [x_m, y_m]");
  }
  return points;
}

void read_pose(ConfigReader& r, Pose2& pose) {
  r.require("x_m", pose.x_m);
  r.require("y_m", pose.y_m);
  r.read("psi_rad", pose.psi_rad);
}

// The goal's pose and options; what is absent keeps `goal`'s value.
void read_goal(ConfigReader& r, ScenarioGoal& goal) {
  read_pose(r, goal.pose);
  r.read("heading_free", goal.heading_free);
  r.read("tolerance_m", goal.tolerance_m, core::in_range(0.1, 50.0));
  r.read("cruise_speed_mps", goal.cruise_speed_mps, core::in_range(0.1, 3.0));
}

std::string format_s(double t_s) {
  std::ostringstream o;
  o << t_s;
  return o.str();
}

ObstacleKind parse_kind(ConfigReader& r) {
  std::string kind = "block";
  r.read("kind", kind, core::one_of({"block", "pier", "shoreline", "boat"}));
  if (kind == "pier") return ObstacleKind::kPier;
  if (kind == "shoreline") return ObstacleKind::kShoreline;
  if (kind == "boat") return ObstacleKind::kBoat;
  return ObstacleKind::kBlock;
}

Obstacle read_obstacle(ConfigReader& r, std::size_t index) {
  Obstacle o;
  o.kind = parse_kind(r);
  o.name = std::string(to_string(o.kind)) + "_" + std::to_string(index);
  r.read("name", o.name, core::not_empty());
  r.read("height_m", o.height_m, core::in_range(0.1, 100.0));
  if (r.has("path_m")) {
    // A moving obstacle: its footprint's centroid starts at path_m[0].
    o.path_m = read_polyline(r, "path_m", 2);
    r.require("speed_mps", o.speed_mps, core::in_range(0.0, 20.0));
    r.read("loop", o.loop);
  }
  // Either a polygon, or a box given by centre (default: the path's start), size and yaw.
  if (r.has("polygon_m")) {
    o.footprint_m = read_polyline(r, "polygon_m", 3);
  } else {
    const Eigen::Vector2d centre =
        o.path_m.empty() || r.has("centre_m") ? read_point(r, "centre_m", true) : o.path_m.front();
    std::vector<double> size;
    r.require("size_m", size);
    if (size.size() != 2 || size[0] <= 0 || size[1] <= 0) {
      r.fail("size_m", "[length_m, width_m], both positive");
    }
    // A moving box faces along its path unless told otherwise.
    double yaw = 0.0;
    if (o.path_m.size() >= 2) {
      const Eigen::Vector2d d = o.path_m[1] - o.path_m[0];
      yaw = std::atan2(d.y(), d.x());
    }
    r.read("yaw_rad", yaw);
    o.footprint_m = box_footprint(centre, size[0], size[1], yaw);
  }
  // Presence on the simulation clock (absent: from the start, for ever).
  r.read("appears_at_s", o.appears_at_s, core::non_negative<double>());
  r.read("disappears_at_s", o.disappears_at_s, core::positive<double>());
  if (o.disappears_at_s <= o.appears_at_s) {
    r.fail("disappears_at_s", "a time after appears_at_s (" + format_s(o.appears_at_s) + " s)");
  }
  std::vector<double> colour;
  r.read("colour_rgb", colour);
  if (!colour.empty()) {
    if (colour.size() != 3) r.fail("colour_rgb", "[r, g, b], each 0..255");
    for (int i = 0; i < 3; ++i) {
      if (colour[i] < 0 || colour[i] > 255) r.fail("colour_rgb", "[r, g, b], each 0..255");
      o.colour_rgb[i] = static_cast<std::uint8_t>(colour[i]);
    }
  }
  return o;
}

}  // namespace

void read_disturbances(ConfigReader& r, DisturbanceConfig& d) {
  auto current = r.section("current");
  Eigen::Vector2d mean = read_point(current, "mean_world_mps", false);
  d.current.mean_world_mps = mean;
  current.read("variation_mps", d.current.variation_mps, core::in_range(0.0, 3.0));
  current.read("variation_period_s", d.current.variation_period_s, core::positive<double>());
  auto wind = r.section("wind");
  wind.read("mean_speed_mps", d.wind.mean_speed_mps, core::in_range(0.0, 40.0));
  wind.read("towards_rad", d.wind.towards_rad);
  wind.read("gust_stddev_mps", d.wind.gust_stddev_mps, core::in_range(0.0, 20.0));
  wind.read("gust_time_constant_s", d.wind.gust_time_constant_s, core::positive<double>());
  auto waves = r.section("waves");
  waves.read("significant_height_m", d.waves.significant_height_m, core::in_range(0.0, 3.0));
  waves.read("peak_period_s", d.waves.peak_period_s, core::in_range(0.5, 30.0));
  waves.read("towards_rad", d.waves.towards_rad);
  waves.read("components", d.waves.components, core::in_range(1, 200));
}

Scenario read_scenario(ConfigReader& reader) {
  Scenario s;
  reader.require("name", s.name, core::not_empty());
  reader.read("description", s.description);
  reader.read("seed", s.seed);

  auto area = reader.section("area");
  area.require("x_min_m", s.world.area.x_min_m);
  area.require("x_max_m", s.world.area.x_max_m);
  area.require("y_min_m", s.world.area.y_min_m);
  area.require("y_max_m", s.world.area.y_max_m);
  if (s.world.area.x_max_m <= s.world.area.x_min_m) area.fail("x_max_m", "a value above x_min_m");
  if (s.world.area.y_max_m <= s.world.area.y_min_m) area.fail("y_max_m", "a value above y_min_m");

  auto start = reader.section("start");
  read_pose(start, s.start);
  auto goal = reader.section("goal");
  read_goal(goal, s.goal);
  const Eigen::Vector2d start_xy(s.start.x_m, s.start.y_m);
  const Eigen::Vector2d goal_xy(s.goal.pose.x_m, s.goal.pose.y_m);
  if (!s.world.area.contains(start_xy)) start.fail("x_m", "a start inside the area");
  if (!s.world.area.contains(goal_xy)) goal.fail("x_m", "a goal inside the area");

  // Later goals: each defaults to the scenario's goal, in increasing time.
  auto changes = reader.list("goal_changes");
  for (std::size_t i = 0; i < changes.size(); ++i) {
    ScenarioGoalChange change;
    change.goal = s.goal;
    changes[i].require("at_s", change.at_s, core::non_negative<double>());
    if (i > 0 && change.at_s <= s.goal_changes.back().at_s) {
      changes[i].fail("at_s",
                      "a time after the previous goal change's (" + format_s(s.goal_changes.back().at_s) + " s)");
    }
    read_goal(changes[i], change.goal);
    if (!s.world.area.contains(Eigen::Vector2d(change.goal.pose.x_m, change.goal.pose.y_m))) {
      changes[i].fail("x_m", "a goal inside the area");
    }
    s.goal_changes.push_back(change);
  }

  auto disturbances = reader.section("disturbances");
  read_disturbances(disturbances, s.disturbances);

  auto obstacles = reader.list("obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    s.world.obstacles.push_back(read_obstacle(obstacles[i], i));
  }

  auto random = reader.section("random_blocks");
  RandomBlocks& rb = s.random_blocks;
  random.read("count", rb.count, core::in_range(0, 2000));
  random.read("size_min_m", rb.size_min_m, core::in_range(0.2, 100.0));
  random.read("size_max_m", rb.size_max_m, core::in_range(0.2, 100.0));
  random.read("height_min_m", rb.height_min_m, core::in_range(0.1, 100.0));
  random.read("height_max_m", rb.height_max_m, core::in_range(0.1, 100.0));
  random.read("keep_clear_m", rb.keep_clear_m, core::in_range(0.0, 100.0));
  random.read("margin_m", rb.margin_m, core::in_range(0.0, 100.0));
  if (rb.size_max_m < rb.size_min_m) random.fail("size_max_m", "a value >= size_min_m");
  if (rb.height_max_m < rb.height_min_m) random.fail("height_max_m", "a value >= height_min_m");
  generate_random_blocks(s, rb, s.seed);

  // The vessel must not start or be sent inside an obstacle.
  const WorldSnapshot t0 = s.world.at(0.0);
  if (t0.obstacle_at(start_xy) >= 0) start.fail("x_m", "a start on open water (it is inside an obstacle)");
  if (t0.obstacle_at(goal_xy) >= 0) goal.fail("x_m", "a goal on open water (it is inside an obstacle)");
  for (std::size_t i = 0; i < s.goal_changes.size(); ++i) {
    const ScenarioGoalChange& c = s.goal_changes[i];
    if (s.world.at(c.at_s).obstacle_at(Eigen::Vector2d(c.goal.pose.x_m, c.goal.pose.y_m)) >= 0) {
      changes[i].fail("x_m", "a goal on open water at its at_s (it is inside an obstacle)");
    }
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  auto reader = ConfigReader::from_file(path);
  Scenario s = read_scenario(reader);
  reader.finish();
  return s;
}

std::optional<GoalChangeSchedule::Due> GoalChangeSchedule::next_due(double t_s) {
  // The same slack as the simulator's other schedules: a change at 12 s is due
  // at a step that lands on 12 s within rounding.
  if (next_ >= changes_.size() || t_s + 1e-9 < changes_[next_].at_s) return std::nullopt;
  Due due;
  due.goal_id = static_cast<std::uint32_t>(next_ + 2);
  due.change = changes_[next_++];
  return due;
}

void generate_random_blocks(Scenario& scenario, const RandomBlocks& blocks, std::uint64_t seed) {
  if (blocks.count <= 0) return;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
  const Area& a = scenario.world.area;
  std::uniform_real_distribution<double> size(blocks.size_min_m, blocks.size_max_m);
  std::uniform_real_distribution<double> height(blocks.height_min_m, blocks.height_max_m);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  std::uniform_int_distribution<int> shade(60, 200);
  const Eigen::Vector2d start(scenario.start.x_m, scenario.start.y_m);
  const Eigen::Vector2d goal(scenario.goal.pose.x_m, scenario.goal.pose.y_m);
  constexpr int kAttemptsPerBlock = 50;
  int placed = 0;
  for (int attempt = 0; placed < blocks.count && attempt < blocks.count * kAttemptsPerBlock; ++attempt) {
    const double length = size(rng), width = size(rng);
    const double reach = 0.5 * std::hypot(length, width);
    std::uniform_real_distribution<double> px(a.x_min_m + blocks.margin_m + reach, a.x_max_m - blocks.margin_m - reach);
    std::uniform_real_distribution<double> py(a.y_min_m + blocks.margin_m + reach, a.y_max_m - blocks.margin_m - reach);
    if (px.a() >= px.b() || py.a() >= py.b()) break;
    const Eigen::Vector2d c(px(rng), py(rng));
    const double h = height(rng), y = yaw(rng);
    const int grey = shade(rng);
    if ((c - start).norm() < blocks.keep_clear_m + reach || (c - goal).norm() < blocks.keep_clear_m + reach) {
      continue;
    }
    Obstacle o;
    o.kind = ObstacleKind::kBlock;
    o.name = "random_block_" + std::to_string(placed);
    o.footprint_m = box_footprint(c, length, width, y);
    o.height_m = h;
    o.colour_rgb = {static_cast<std::uint8_t>(grey), static_cast<std::uint8_t>(grey * 0.9),
                    static_cast<std::uint8_t>(grey * 0.8)};
    scenario.world.obstacles.push_back(o);
    ++placed;
  }
}

}  // namespace tandem::sim
