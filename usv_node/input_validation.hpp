// What usv_node refuses to act on. An ObstacleCloud or a MissionGoal from the
// network is checked whole before any of it reaches the map or the planner:
// one bad point makes the whole cloud suspect (a broken or forged producer),
// and a goal the vessel cannot reach is refused rather than chased. Each
// refusal has a reason, which the node counts, reports in its NodeStatus and
// logs (the first of each reason, then every hundredth).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "usv_node/operating_area.hpp"

namespace tandem::usv {

struct InputLimits {
  std::size_t max_cloud_points = 200000;  // a camera frame's worth many times over
  double max_cloud_age_s = 5.0;           // older than this (the camera frame's stamp): stale
  double max_future_s = 0.5;              // stamped further ahead than this: clocks apart, or forged
  double area_margin_m = 100.0;           // points further outside the operating area: not a real sighting
  std::string frame_id = "world";         // the only frame clouds and goals are accepted in
};

// The parts of an ObstacleCloud the checks read (the message itself, or a
// fuzzer's bytes decoded into one).
struct CloudView {
  const std::string& frame_id;
  std::uint64_t stamp_ns;
  const float* xyz;       // x, y, z per point
  std::size_t xyz_count;  // floats (3 per point)
};

// nullptr when the cloud may be fused, else why not: "wrong_frame",
// "malformed" (not 3 floats per point), "too_many_points", "non_finite",
// "outside_area", "stale" or "future".
const char* check_cloud(const CloudView& cloud, const InputLimits& limits, const OperatingArea& area,
                        std::int64_t now_ns);
// Every reason check_cloud gives.
const std::vector<std::string>& cloud_refusal_reasons();

// nullptr when the goal may be planned for, else "wrong_frame",
// "non_finite" (position, heading, tolerance or speed) or "outside_area"
// (the goal must lie inside the operating area itself). Whether it is free
// water is the planner's question, with the map it has then.
const char* check_goal(const std::string& frame_id, double x_m, double y_m, double psi_rad, double tolerance_m,
                       double cruise_speed_mps, const InputLimits& limits, const OperatingArea& area);
// nullptr when a goal's operating area may be mapped, else "bad_area" (not
// finite, or empty) or "area_too_large" (its map would need more than
// `max_map_bytes`, given the bytes the map costs per square metre).
const char* check_area(const OperatingArea& area, double map_bytes, double max_map_bytes);

// Every reason check_goal and check_area give.
const std::vector<std::string>& goal_refusal_reasons();

}  // namespace tandem::usv
