#include "usv_node/usv_messages.hpp"

#include <cmath>
#include <string>

namespace tandem::usv {

CloudInput cloud_input_of(const msg::ObstacleCloud& cloud, double min_height_m) {
  CloudInput in;
  in.stamp_ns = cloud.header().stamp_ns();
  const auto& xyz = cloud.points_xyz_m();
  const auto& ids = cloud.cluster_ids();
  const bool with_ids = ids.size() * 3 == xyz.size();
  in.points_m.reserve(xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const float x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    if (-z < min_height_m) continue;  // NED: height above the water is -z
    in.points_m.emplace_back(x, y);
    if (with_ids) in.cluster_ids.push_back(ids[i / 3]);
  }
  const auto& region = cloud.observed_region_xy_m();
  for (std::size_t i = 0; i + 1 < region.size(); i += 2) {
    if (std::isfinite(region[i]) && std::isfinite(region[i + 1]))
      in.observed_region_m.emplace_back(region[i], region[i + 1]);
  }
  return in;
}

ScanInput scan_input_of(const msg::RangeScan& scan) {
  ScanInput in;
  in.origin_m = Eigen::Vector2d(scan.origin_x_m(), scan.origin_y_m());
  in.heading_rad = scan.heading_rad();
  in.angle_min_rad = scan.angle_min_rad();
  in.angle_increment_rad = scan.angle_increment_rad();
  in.range_max_m = scan.range_max_m();
  in.ranges_m = scan.ranges_m();
  in.stamp_ns = scan.header().stamp_ns();
  return in;
}

void fill_tracks(const TrackSnapshot& snapshot, msg::ObstacleTracks& out) {
  out.tracks().clear();
  for (const tracking::Track& t : snapshot.tracks) {
    msg::ObstacleTrack m;
    m.track_id(static_cast<std::uint32_t>(t.id));
    m.confirmed(t.confirmed);
    m.moving(t.moving);
    m.x_m(t.position_m.x());
    m.y_m(t.position_m.y());
    m.vx_mps(t.velocity_mps.x());
    m.vy_mps(t.velocity_mps.y());
    m.heading_rad(t.heading_rad);
    m.length_m(t.length_m);
    m.width_m(t.width_m);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m.covariance()[static_cast<std::size_t>(4 * r + c)] = t.covariance(r, c);
    }
    m.existence(t.existence);
    m.age_s(t.age_s);
    m.since_update_s(t.time_since_update_s);
    m.hits(static_cast<std::uint32_t>(t.hits));
    std::uint32_t sources = 0;
    if (t.seen_by(tracking::Source::kUavCamera)) sources |= msg::TRACK_SOURCE_UAV_CAMERA;
    if (t.seen_by(tracking::Source::kUsvRange)) sources |= msg::TRACK_SOURCE_USV_RANGE;
    m.sources(sources);
    out.tracks().push_back(m);
  }
}

PlanGoal plan_goal_of(const msg::MissionGoal& goal) {
  PlanGoal g;
  g.pose = {goal.x_m(), goal.y_m(), goal.psi_rad()};
  g.heading_free = goal.heading_free();
  if (goal.position_tolerance_m() > 0) g.tolerance_m = goal.position_tolerance_m();
  if (goal.heading_tolerance_rad() > 0) g.heading_tolerance_rad = goal.heading_tolerance_rad();
  return g;
}

void fill_trajectory(const PlanUpdate& plan, msg::TrajectoryKind kind, msg::Trajectory& out) {
  const bool optimised = kind == msg::TRAJECTORY_KIND_OPTIMISED;
  // The optimised sample of a plan the optimiser did not make feasible (or
  // did not run on) carries no points: the vessel tracks the initial one.
  static const Trajectory kNone;
  const Trajectory& trajectory =
      optimised ? (plan.has_optimised() ? plan.optimised->trajectory : kNone) : plan.result.trajectory;
  out.plan_id(plan.plan_id);
  out.goal_id(plan.goal_id);
  out.kind(kind);
  out.trigger(plan.trigger);
  out.map_stamp_ns(plan.map_stamp_ns);
  if (optimised && plan.optimised) {
    out.clearance_min_m(plan.optimised->feasibility.min_clearance_m);
    const std::string status = std::string(to_string(plan.optimised->status)) + ": " + plan.optimised->reason;
    out.solver_status(plan.optimised->ok() ? status : "not_optimised: " + status);
  } else if (optimised) {
    out.clearance_min_m(plan.clearance_min_m);
    out.solver_status("not_optimised: optimisation off");
  } else {
    out.clearance_min_m(plan.clearance_min_m);
    out.solver_status(std::string(to_string(plan.result.status)) + ": " + plan.result.reason);
  }
  out.points().resize(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const TrajectoryPoint& p = trajectory[i];
    msg::TrajectoryPoint& q = out.points()[i];
    q.t_s(p.t_s);
    q.x_m(p.x_m);
    q.y_m(p.y_m);
    q.psi_rad(p.psi_rad);
    q.u_mps(p.u_mps);
    q.v_mps(p.v_mps);
    q.r_radps(p.r_radps);
    q.tau_u_n(p.tau_u_n);
    q.tau_r_nm(p.tau_r_nm);
  }
}

std::vector<msg::Trajectory>& PlanMessages::of(const PlanUpdate& update) {
  out_.clear();
  if (!update.result.ok()) return out_;
  if (update.plan_id != initial_sent_) {
    // A plan replaced before its optimiser finished gets its pair closed.
    if (initial_sent_ != 0 && optimised_sent_ != initial_sent_) {
      msg::Trajectory& closing = out_.emplace_back(last_initial_);
      closing.kind(msg::TRAJECTORY_KIND_OPTIMISED);
      closing.points().clear();
      closing.solver_status("not_optimised: superseded by plan " + std::to_string(update.plan_id));
      optimised_sent_ = initial_sent_;
    }
    msg::Trajectory& initial = out_.emplace_back();
    fill_trajectory(update, msg::TRAJECTORY_KIND_INITIAL, initial);
    initial_sent_ = update.plan_id;
    last_initial_ = initial;
    last_initial_.points().clear();
  }
  if (!update.optimisation_pending && update.plan_id != optimised_sent_) {
    fill_trajectory(update, msg::TRAJECTORY_KIND_OPTIMISED, out_.emplace_back());
    optimised_sent_ = update.plan_id;
  }
  return out_;
}

std::vector<msg::Trajectory>& PlanMessages::cancelled(std::uint32_t goal_id) {
  out_.clear();
  for (const auto kind : {msg::TRAJECTORY_KIND_INITIAL, msg::TRAJECTORY_KIND_OPTIMISED}) {
    msg::Trajectory& m = out_.emplace_back();
    m.plan_id(0);
    m.goal_id(goal_id);
    m.kind(kind);
    m.solver_status("cancelled");
    m.trigger("cancel");
  }
  return out_;
}

}  // namespace tandem::usv
