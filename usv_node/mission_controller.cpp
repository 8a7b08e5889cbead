#include "usv_node/mission_controller.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "usv_node/control/reference_sampler.hpp"

namespace tandem::usv {

namespace {

using Steady = std::chrono::steady_clock;

std::vector<Eigen::Vector2d> path_points(const Trajectory& trajectory) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(trajectory.size());
  for (const auto& p : trajectory) points.emplace_back(p.x_m, p.y_m);
  return points;
}

constexpr std::pair<MissionState, const char*> kStateNames[] = {
    {MissionState::kWaitingForState, "waiting_for_state"},
    {MissionState::kStateLost, "state_lost"},
    {MissionState::kIdle, "idle"},
    {MissionState::kWaitingForMap, "waiting_for_map"},
    {MissionState::kPlanning, "planning"},
    {MissionState::kOptimising, "optimising"},
    {MissionState::kTracking, "tracking"},
    {MissionState::kReplanning, "replanning"},
    {MissionState::kTrackingFallback, "tracking_fallback"},
    {MissionState::kArrived, "arrived"},
    {MissionState::kAborted, "aborted"},
};

constexpr std::pair<TrackerKind, const char*> kTrackerNames[] = {
    {TrackerKind::kNmpc, "nmpc"},
    {TrackerKind::kPid, "pid"},
    {TrackerKind::kPathFollower, "path_follower"},
};

}  // namespace

bool same_request(const GoalRequest& a, const GoalRequest& b) {
  const PlanGoal &p = a.goal, &q = b.goal;
  return a.goal_id == b.goal_id && a.cancel == b.cancel && a.cruise_speed_mps == b.cruise_speed_mps &&
         p.pose.x_m == q.pose.x_m && p.pose.y_m == q.pose.y_m && p.pose.psi_rad == q.pose.psi_rad &&
         p.heading_free == q.heading_free && p.tolerance_m == q.tolerance_m &&
         p.heading_tolerance_rad == q.heading_tolerance_rad;
}

const char* to_string(MissionState state) {
  for (const auto& [s, name] : kStateNames) {
    if (s == state) return name;
  }
  return "unknown";
}

std::optional<MissionState> mission_state_from_string(const std::string& name) {
  for (const auto& [s, n] : kStateNames) {
    if (name == n) return s;
  }
  return std::nullopt;
}

bool is_degraded(MissionState state) {
  return state == MissionState::kStateLost || state == MissionState::kAborted ||
         state == MissionState::kTrackingFallback;
}

const char* to_string(TrackerKind kind) {
  for (const auto& [k, name] : kTrackerNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

TrackerKind tracker_from_string(const std::string& name) {
  for (const auto& [k, n] : kTrackerNames) {
    if (name == n) return k;
  }
  throw std::invalid_argument("tracker '" + name + "': expected nmpc, pid or path_follower");
}

MissionController::MissionController(const MissionConfig& config, const core::OtterModel& model,
                                     PlanningWorker& planning)
    : config_(config),
      model_(model),
      planning_(planning),
      goal_seeking_(model, config.goal_seeking),
      follower_(goal_seeking_, config.path_following),
      nmpc_(model, config.nmpc),
      current_(model, config.current_estimator),
      pid_(model, config.pid) {}

void MissionController::set_uav_available(bool available) {
  if (available == uav_available_) return;
  uav_available_ = available;
  if (config_.speed_without_uav_mps <= 0.0) return;
  planning_.set_speed_limit(available ? std::numeric_limits<double>::infinity() : config_.speed_without_uav_mps,
                            available ? "UAV back" : "UAV lost");
}

void MissionController::set_goal(const GoalRequest& goal) {
  if (!goal.cancel && asked_speed_of(goal) > planning_.planning_speed_mps()) {
    spdlog::warn("goal {}: {:.2f} m/s asked for; trajectories sail at most the planning speed, {:.2f} m/s",
                 goal.goal_id, asked_speed_of(goal), planning_.planning_speed_mps());
  }
  std::lock_guard<std::mutex> lock(goal_mutex_);
  goal_ = goal;
}

double MissionController::asked_speed_of(const GoalRequest& goal) const {
  return goal.cruise_speed_mps > 0 ? goal.cruise_speed_mps : config_.default_cruise_speed_mps;
}

double MissionController::cruise_speed_of(const GoalRequest& goal) const {
  return std::min(asked_speed_of(goal), planning_.planning_speed_mps());
}

void MissionController::take_plans(bool wait_for_first, double state_time_s) {
  std::optional<PlanUpdate> update =
      wait_for_first ? planning_.wait_for_plan(*first_plan_wait_) : planning_.take_plan();
  // The first plan of a goal is waited for with its optimised trajectory.
  if (wait_for_first && update && update->optimisation_pending) {
    if (auto complete = planning_.wait_for_plan(*first_plan_wait_)) update = std::move(complete);
  }
  if (!update) return;
  // The optimised trajectory of a plan handed out before (in force, or
  // waiting to take over) replaces its initial one, from the same start.
  const auto same_plan = [&](const std::optional<PlanUpdate>& p) { return p && p->plan_id == update->plan_id; };
  if (same_plan(plan_) || same_plan(pending_)) {
    std::optional<PlanUpdate>& target = same_plan(plan_) ? plan_ : pending_;
    update->start_time_s = target->start_time_s;
    if (on_new_plan_) on_new_plan_(*update);
    const bool in_force = same_plan(plan_);
    target = std::move(update);
    if (in_force) follower_.set_path(path_points(plan_->tracked()));
    return;
  }
  // The plan's t = 0: the time of the predicted start it was planned from,
  // or now (planned from the vessel's pose).
  if (!std::isfinite(update->start_time_s)) update->start_time_s = state_time_s;
  if (on_new_plan_) on_new_plan_(*update);
  if (update->result.ok()) {
    // A replan takes over at its start time (the old plan is tracked until then).
    pending_ = std::move(update);
  } else if (plan_ && update->previous_still_clear) {
    // The map grew around the hull (its start inside the safety margin of a
    // newly mapped obstacle, say), but the plan in force still clears the
    // hull: it is followed on, and the worker plans again at the next map
    // change, from a little further along it.
  } else {
    follower_.set_path({});
    plan_.reset();
    pending_.reset();
  }
}

ControlStep MissionController::step(const core::HullState& x, double state_time_s, double now_s) {
  ControlStep out;
  std::optional<GoalRequest> g;
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    g = goal_;
  }

  // Hand a new goal (or a cancel) to the worker; a goal waits for the UAV's
  // first map unless one is there already or the wait is over.
  bool forwarded_now = false;
  const bool goal_is_new = g && (!forwarded_ || !same_request(*forwarded_, *g));
  if (goal_is_new) {
    if (g->cancel) {
      planning_.cancel_goal();
      forwarded_ = g;
    } else {
      if (!std::isfinite(goal_seen_s_)) goal_seen_s_ = now_s;
      const bool have_map = planning_.stats().clouds > 0;
      const bool waited_out = now_s - goal_seen_s_ >= config_.wait_for_map_s;
      if (have_map || waited_out) {
        if (!have_map) {
          spdlog::warn("goal {}: no obstacle cloud from the UAV after {:.1f} s; planning on the range scans alone",
                       g->goal_id, config_.wait_for_map_s);
        }
        planning_.set_goal(g->goal_id, g->goal, cruise_speed_of(*g));
        forwarded_ = g;
        forwarded_now = true;
        goal_seen_s_ = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  const bool waiting_for_map = goal_is_new && !forwarded_now && !g->cancel;

  // The time this step acts for: now, when the state is recent enough to be
  // predicted forward to now (below), else the state's own time.
  const double age = now_s - state_time_s;
  const bool predict = age > 0.0 && age < config_.max_prediction_s;
  const double t_now = predict ? now_s : state_time_s;

  // New plans from the worker: on simulated time the first one of a goal is waited for.
  take_plans(forwarded_now && first_plan_wait_.has_value(), t_now);
  // (A microsecond early counts: simulated time is a sum of steps.)
  if (pending_ && (!plan_ || t_now >= pending_->start_time_s - 1e-6)) {
    follower_.set_path(path_points(pending_->tracked()));
    nmpc_.reset();
    pid_.reset();
    plan_traffic_ = planning_.traffic_of(*pending_);
    plan_traffic_t0_s_ = pending_->start_time_s;
    plan_ = std::move(pending_);
    pending_.reset();
    out.plan_took_over = true;
  }
  out.plan_id = plan_ ? plan_->plan_id : 0;

  if (!g || g->cancel) {
    out.state = MissionState::kIdle;
    planning_.clear_plan_start();
  } else if (waiting_for_map) {
    out.state = MissionState::kWaitingForMap;
    out.distance_to_go_m = std::hypot(g->goal.pose.x_m - x[0], g->goal.pose.y_m - x[1]);
  } else {
    out.distance_to_go_m = std::hypot(g->goal.pose.x_m - x[0], g->goal.pose.y_m - x[1]);
    if (out.distance_to_go_m < g->goal.tolerance_m) {
      out.state = MissionState::kArrived;
      planning_.clear_plan_start();
    } else if (plan_) {
      // Tracking; replanning while the worker works on a new plan or one
      // waits for its start (also one for a new goal: the old plan is
      // tracked until the new one takes over).
      const bool replanning = pending_ || plan_->goal_id != g->goal_id || planning_.phase() != WorkerPhase::kIdle;
      out.state = replanning ? MissionState::kReplanning : MissionState::kTracking;
      // A state a little old (a state period plus the transport) is predicted
      // forward to now with the command in force, so the loop has no dead time.
      core::HullState x_now = x;
      if (predict) {
        const int steps = static_cast<int>(std::ceil(age / 0.01));
        for (int i = 0; i < steps; ++i) x_now = model_.step(x_now, last_tau_, age / steps);
      }
      out.tau = track(x_now, t_now, cruise_speed_of(*g), g->goal.tolerance_m, out);
    } else {
      planning_.clear_plan_start();
      const auto stats = planning_.stats();
      if (stats.failed_plans > 0 && !plan_ && planning_.phase() == WorkerPhase::kIdle) {
        out.state = MissionState::kAborted;  // no path now; planning again when the map changes
      } else {
        out.state = planning_.phase() == WorkerPhase::kOptimising ? MissionState::kOptimising : MissionState::kPlanning;
      }
    }
  }
  last_tau_ = out.tau;
  return out;
}

core::HullControl MissionController::track(const core::HullState& x_now, double t_now, double cruise_mps,
                                           double tolerance_m, ControlStep& out) {
  const auto& ref = plan_->tracked();
  double t_ref = t_now - plan_->start_time_s;
  // Fallen far behind the timed reference (thrust lost for a while, a gust):
  // the reference waits at the nearest point of the path behind it, so the
  // tracker does not cut across to where the reference ran on to (through
  // whatever lies between), and a replan is asked for below.
  TrajectoryPoint here = sample_trajectory(ref, t_ref);
  bool waited = false;
  if (std::hypot(x_now[0] - here.x_m, x_now[1] - here.y_m) > config_.replan_tracking_error_m) {
    double best_t = t_ref, best_d = std::numeric_limits<double>::infinity();
    for (const TrajectoryPoint& p : ref) {
      if (p.t_s > t_ref) break;
      const double d = std::hypot(x_now[0] - p.x_m, x_now[1] - p.y_m);
      if (d < best_d) {
        best_d = d;
        best_t = p.t_s;
      }
    }
    if (best_t < t_ref) {
      plan_->start_time_s += t_ref - best_t;
      t_ref = best_t;
      here = sample_trajectory(ref, t_ref);
      waited = true;
      ++reference_waits_;
    }
  }
  // The next plan begins where this reference will be replan_lead_s from now.
  const double t_next = t_ref + config_.replan_lead_s;
  if (t_next < ref.back().t_s) {
    const TrajectoryPoint p = sample_trajectory(ref, t_next);
    planning_.set_plan_start({{p.x_m, p.y_m, p.psi_rad}, p.u_mps, t_now + config_.replan_lead_s});
  } else {
    planning_.clear_plan_start();
  }
  out.tracking_error_m = std::hypot(x_now[0] - here.x_m, x_now[1] - here.y_m);
  // Too far off the reference (a gust, a manoeuvre it could not follow), or
  // so far behind it that it waited: plan again from where the hull is.
  if ((out.tracking_error_m > config_.replan_tracking_error_m || waited) && !pending_ &&
      planning_.phase() == WorkerPhase::kIdle &&
      t_now - last_error_replan_s_ > config_.tracking_error_replan_interval_s) {
    planning_.request_replan("tracking error");
    last_error_replan_s_ = t_now;
  }
  core::HullControl tau = core::HullControl::Zero();
  const auto start = Steady::now();
  if (config_.tracker == TrackerKind::kNmpc) {
    // The current on the mission clock: it outlives plans (the NMPC is reset on each).
    current_.observe(x_now, t_now);
    nmpc_.set_current_estimate(current_.estimate());
    nmpc_.set_traffic(plan_traffic_.empty() ? nullptr : &plan_traffic_, t_now - plan_traffic_t0_s_);
    const NmpcOutput o = nmpc_.step(x_now, t_ref, ref);
    current_.apply(o.tau);
    tau = o.tau;
    ++tracker_calls_;
    tracker_time_s_ += o.solve_time_s;
    if (o.status == NmpcStatus::kFallback || o.status == NmpcStatus::kStopped)
      out.state = MissionState::kTrackingFallback;
  } else if (config_.tracker == TrackerKind::kPid) {
    tau = pid_.step(x_now, t_ref, ref).tau;
  } else {
    tau = follower_.command(x_now, cruise_mps, tolerance_m);
  }
  out.control_time_s = std::chrono::duration<double>(Steady::now() - start).count();
  return tau;
}

}  // namespace tandem::usv
