#include "usv_node/usv_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "shared/core/shutdown.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/topics.hpp"
#include "usv_node/input_validation.hpp"

namespace tandem::usv {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// On simulated time the first plan of a goal is waited for this long (wall
// time): the simulation does not run on while the planner works.
constexpr std::chrono::milliseconds kFirstPlanWait{2000};

// On simulated time each plan goes out optimised (see PlanningWorkerConfig::initial_first).
UsvNodeConfig adjusted_for_time_source(UsvNodeConfig config) {
  if (config.basics.time_source == dds::TimeSource::kSim) config.planning.initial_first = false;
  return config;
}

// Every reason a goal is refused: its content (input_validation) or the rules (goal_arbiter).
std::vector<std::string> goal_refusals() {
  std::vector<std::string> reasons = goal_refusal_reasons();
  for (const auto& r : GoalArbiter::refusal_reasons()) reasons.push_back(r);
  return reasons;
}

StampedGoal stamped_goal_of(const msg::MissionGoal& g) {
  StampedGoal s{g.header().stamp_ns(),
                g.source(),
                {g.goal_id(), plan_goal_of(g), g.cruise_speed_mps(), g.cancel()},
                std::nullopt};
  const auto& a = g.area_m();
  if (a[0] != 0.0 || a[1] != 0.0 || a[2] != 0.0 || a[3] != 0.0) s.area = OperatingArea{a[0], a[1], a[2], a[3]};
  return s;
}

template <class Msg>
auto callback(UsvNode* node, void (UsvNode::*handler)(const Msg&)) {
  return [node, handler](const Msg& m, const eprosima::fastdds::dds::SampleInfo&) { (node->*handler)(m); };
}

}  // namespace

UsvNode::UsvNode(const UsvNodeConfig& config)
    : config_(adjusted_for_time_source(config)),
      sim_time_(config_.basics.time_source == dds::TimeSource::kSim),
      model_(config_.vessel),
      planning_(config_.planning, model_),
      mission_(config_.mission, model_, planning_),
      participant_(config_.basics.node_name, config_.basics.dds),
      mission_clock_(sim_time_ ? std::make_unique<dds::MissionClock>(participant_) : nullptr),
      clock_(sim_time_ ? static_cast<const core::Clock&>(*mission_clock_) : wall_clock_),
      heartbeat_(participant_, config_.basics.node_name, config_.basics.vehicle_id, clock_),
      thrust_writer_(participant_, dds::topics::kThrust),
      plan_writer_(participant_, dds::topics::kPlan),
      tracks_writer_(participant_, dds::topics::kTracks),
      goals_(config_.goals),
      distance_to_go_m_(kNaN),
      tracking_error_m_(kNaN),
      frame_to_command_s_(kNaN),
      progress_due_(config_.progress_log_period_s),
      heartbeat_due_(config_.basics.heartbeat_period_s),
      goals_refused_(goal_refusals()),
      cloud_area_(config_.planning.area),
      peers_(participant_, config_.basics.node_name, [this](const std::string& n, bool up) { on_peer(n, up); }),
      state_reader_(participant_, dds::topics::kVesselState, callback(this, &UsvNode::on_vessel_state)),
      goal_reader_(participant_, dds::topics::kGoal, callback(this, &UsvNode::on_goal)),
      cloud_reader_(participant_, dds::topics::kObstacles, callback(this, &UsvNode::on_cloud)),
      scan_reader_(participant_, dds::topics::kRangeScan, callback(this, &UsvNode::on_scan)) {
  if (sim_time_) mission_.wait_for_first_plan(kFirstPlanWait);
  restore_state();
  mission_.on_new_plan([this](const PlanUpdate& update) { publish_plan(update); });
  heartbeat_.set_state(to_string(MissionState::kWaitingForState));
}

// --- the topics -------------------------------------------------------------

void UsvNode::on_vessel_state(const msg::VesselState& s) {
  if (s.header().vehicle_id() != config_.basics.vehicle_id) return;
  core::HullState x;
  x << s.x_m(), s.y_m(), s.psi_rad(), s.u_mps(), s.v_mps(), s.r_radps();
  planning_.update_vessel({x(0), x(1), x(2)}, x(3));
  vessel_.put(x, s.header().stamp_ns());
}

void UsvNode::refuse(core::RejectionCounter& counter, const char* what, const char* reason) {
  if (counter.count(reason)) {
    spdlog::warn("refused {}: {} ({} refused so far: {})", what, reason, what, counter.summary());
  }
}

void UsvNode::on_goal(const msg::MissionGoal& g) {
  if (g.header().vehicle_id() != config_.basics.vehicle_id) {
    ++goals_for_other_vehicles_;
    return;
  }
  StampedGoal goal = stamped_goal_of(g);
  const OperatingArea area = goal.area.value_or(config_.planning.area);
  const double map_bytes = PlanningWorker::map_bytes_for(area, config_.planning.map);
  if (const char* why = check_area(area, map_bytes, config_.max_map_mib * 1024.0 * 1024.0)) {
    if (std::string(why) == "area_too_large") {
      spdlog::warn(
          "goal {}: its area of {:.0f} x {:.0f} m needs a map of {:.0f} MiB, more than map.max_memory_mib ({:.0f})",
          g.goal_id(), area.x_max_m - area.x_min_m, area.y_max_m - area.y_min_m, map_bytes / 1048576.0,
          config_.max_map_mib);
    }
    refuse(goals_refused_, "goal", why);
    return;
  }
  if (const char* why = check_goal(g.header().frame_id(), g.x_m(), g.y_m(), g.psi_rad(), g.position_tolerance_m(),
                                   g.cruise_speed_mps(), config_.inputs, area)) {
    refuse(goals_refused_, "goal", why);
    return;
  }
  // The rules (goal_arbiter.hpp) are applied on the control thread.
  std::lock_guard<std::mutex> lock(incoming_goals_mutex_);
  incoming_goals_.push_back(std::move(goal));
}

void UsvNode::on_cloud(const msg::ObstacleCloud& c) {
  const CloudView view{c.header().frame_id(), c.header().stamp_ns(), c.points_xyz_m().data(), c.points_xyz_m().size()};
  if (const char* why = check_cloud(view, config_.inputs, cloud_area(), clock_.now_ns())) {
    refuse(clouds_refused_, "ObstacleCloud", why);
    return;
  }
  const double age_s = clock_.now_s() - 1e-9 * static_cast<double>(c.header().stamp_ns());
  planning_.add_cloud(cloud_input_of(c, config_.planning.map.min_point_height_m));
  const std::uint64_t accepted = ++clouds_accepted_;
  // The UAV's data can be back before its status: reported once a loss.
  if (uav_marked_lost_ && !cloud_while_lost_logged_.exchange(true)) {
    spdlog::info("an ObstacleCloud arrived while the UAV is marked lost ({} ObstacleCloud accepted so far)", accepted);
  }
  std::lock_guard<std::mutex> lock(cloud_age_mutex_);
  cloud_age_sum_s_ += age_s;
  cloud_age_max_s_ = std::max(cloud_age_max_s_, age_s);
  ++cloud_ages_;
}

void UsvNode::on_scan(const msg::RangeScan& s) {
  if (s.header().vehicle_id() != config_.basics.vehicle_id) return;
  planning_.add_scan(scan_input_of(s));
}

void UsvNode::on_peer(const std::string& node_name, bool up) {
  spdlog::info("peer {} {}", node_name, up ? "up" : "lost");
  if (node_name == config_.uav_node_name) uav_news_ = up ? 1 : 2;
}

// --- goals and what is kept across restarts ---------------------------------

void UsvNode::restore_state() {
  if (config_.state_file.empty()) return;
  state_file_.emplace(config_.state_file);
  const std::optional<PersistedState> state = state_file_->load();
  if (!state) {
    spdlog::info("state file {}: none yet (a first start)", state_file_->path());
    return;
  }
  planning_.set_next_plan_id(state->next_plan_id);
  std::string held = "no goal";
  // A simulation's goals are stamped on its own clock: not restored on simulated time.
  if (state->goal && !sim_time_) {
    const StampedGoal& g = *state->goal;
    goals_ = GoalArbiter(config_.goals, g);
    if (!g.request.cancel) {
      use_area(g.area.value_or(config_.planning.area));
      mission_.set_goal(g.request);
    }
    held = fmt::format("goal {} from {}{}", g.request.goal_id, g.source.empty() ? "an unnamed source" : g.source,
                       g.request.cancel ? " (cancelled)" : ", resumed");
  }
  spdlog::info("state file {}: next plan id {}, {}", state_file_->path(), state->next_plan_id, held);
}

void UsvNode::save_state() {
  if (!state_file_) return;
  PersistedState state;
  state.next_plan_id = planning_.next_plan_id();
  if (!sim_time_) state.goal = goals_.held();
  state_file_->save(state);
}

// The goals that came in, newest first, through the rules: the newest is
// taken, the others are refused as older (or repetitions). Nothing is decided
// before the node has a time, nor, on wall time, during the first
// goal_settle_s, so that the order latched goals arrive in does not matter.
void UsvNode::handle_goals(std::uint64_t state_stamp_ns) {
  std::int64_t now_ns = clock_.now_ns();
  // On simulated time the first vessel state may come before the first Clock.
  if (now_ns <= 0 && sim_time_) now_ns = static_cast<std::int64_t>(state_stamp_ns);
  if (now_ns <= 0) return;
  if (!sim_time_ && !settled()) return;
  std::vector<StampedGoal> incoming;
  {
    std::lock_guard<std::mutex> lock(incoming_goals_mutex_);
    incoming.swap(incoming_goals_);
  }
  std::stable_sort(incoming.begin(), incoming.end(),
                   [](const StampedGoal& a, const StampedGoal& b) { return a.stamp_ns > b.stamp_ns; });
  for (const StampedGoal& g : incoming) {
    const GoalDecision d = goals_.offer(g, now_ns);
    if (d.verdict == GoalVerdict::kTake) {
      take_goal(g);
    } else if (d.verdict == GoalVerdict::kRepeat) {
      ++goals_repeated_;
    } else {
      refuse(goals_refused_, "goal", d.reason);
    }
  }
}

// On wall time the first decision waits goal_settle_s after the start, and
// again after each goal writer discovered meanwhile (up to four times that),
// so the latched goals of writers discovered one after the other all count.
bool UsvNode::settled() {
  if (settled_) return true;
  const double now_s = since_start_.elapsed_s();
  const int writers = goal_reader_.matched();
  if (writers != goal_writers_seen_) {
    goal_writers_seen_ = writers;
    settle_until_s_ = std::max(settle_until_s_, now_s + config_.goal_settle_s);
  }
  settled_ = now_s >= std::min(std::max(settle_until_s_, config_.goal_settle_s), 4.0 * config_.goal_settle_s);
  return settled_;
}

void UsvNode::take_goal(const StampedGoal& g) {
  const GoalRequest& r = g.request;
  ++goals_taken_;
  spdlog::info("goal {}: ({:.1f}, {:.1f}) m{}, from {}", r.goal_id, r.goal.pose.x_m, r.goal.pose.y_m,
               r.cancel ? " cancelled" : "", g.source.empty() ? "an unnamed source" : g.source);
  if (!r.cancel) use_area(g.area.value_or(config_.planning.area));
  mission_.set_goal(r);
  if (r.cancel) cancel_to_publish_ = r.goal_id;
  save_state();
}

// The map covers the area a goal brings (or the configured one).
void UsvNode::use_area(const OperatingArea& area) {
  const OperatingArea now = planning_.area();
  if (same_area(area, now)) return;
  spdlog::info("operating area ({:.0f}, {:.0f}) - ({:.0f}, {:.0f}) m: the map is made anew over it ({:.0f} MiB)",
               area.x_min_m, area.y_min_m, area.x_max_m, area.y_max_m,
               PlanningWorker::map_bytes_for(area, config_.planning.map) / 1048576.0);
  planning_.set_area(area);
  std::lock_guard<std::mutex> lock(area_mutex_);
  cloud_area_ = area;
}

OperatingArea UsvNode::cloud_area() const {
  std::lock_guard<std::mutex> lock(area_mutex_);
  return cloud_area_;
}

// --- the control loop -------------------------------------------------------

int UsvNode::run(double run_for_s) {
  const core::Deadline deadline(run_for_s);
  core::Ticker ticker(config_.control_period_s);
  while (!core::Shutdown::requested() && !deadline.passed()) {
    handle_uav_news();
    const TakenState taken = take_state();
    // After the state: on simulated time a goal arrives before the state of its step.
    handle_goals(taken.stamp_ns);
    if (cancel_to_publish_) publish_cancel();
    // On simulated time nothing happens between two vessel states.
    if (sim_time_ && !taken.fresh && taken.value) continue;
    control_step(taken);
    publish_tracks();
    if (heartbeat_due_.due(since_start_.elapsed_s())) publish_heartbeat();
    if (!sim_time_) wait_for_next_step(ticker, taken.fresh);
  }
  log_summary();
  return dds::kExitOk;
}

void UsvNode::wait_for_next_step(core::Ticker& ticker, bool state_fresh) {
  // On wall time a steady beat: the NMPC's warm start and its thrust-rate
  // cost assume it. A plan is not kept waiting for it: one that arrives
  // between two beats is taken at once by an extra step, and a replan that
  // waits for its start time (replan_lead_s after the step that set it)
  // gets an extra step then, so its first command goes out without waiting
  // up to a period. The beat keeps its phase. (Without a fresh state no
  // step takes a plan: then the beat alone.)
  if (!state_fresh) {
    ticker.wait();
    return;
  }
  const auto beat = ticker.due();
  auto until = beat;
  const double start_s = mission_.pending_start_s();
  const double now_s = clock_.now_s();
  if (start_s > now_s) {
    until = std::min(until, core::SteadyClock::now() + core::steady_seconds(start_s - now_s));
  }
  if (planning_.plan_waiting_by(until) || until < beat) return;
  ticker.wait();
}

UsvNode::TakenState UsvNode::take_state() {
  const std::chrono::duration<double> period(config_.control_period_s);
  // On simulated time every new vessel state is one control step.
  return sim_time_ ? vessel_.take_next(period)
                   : vessel_.take_newest(std::chrono::duration<double>(config_.state_timeout_s));
}

void UsvNode::handle_uav_news() {
  const int news = uav_news_.exchange(0);
  if (news == 0) return;
  const bool back = news == 1;
  if (back == mission_.uav_available()) return;
  const std::uint64_t accepted = clouds_accepted_;
  if (back) {
    spdlog::info("UAV back: its clouds are fused again, plans at full speed ({} ObstacleCloud accepted so far)",
                 accepted);
  } else {
    cloud_while_lost_logged_ = false;
    spdlog::warn("UAV lost: sailing on the last map and the own range scans{} ({} ObstacleCloud accepted so far)",
                 config_.mission.speed_without_uav_mps > 0
                     ? fmt::format(", at most {:.2f} m/s", config_.mission.speed_without_uav_mps)
                     : "",
                 accepted);
  }
  uav_marked_lost_ = !back;
  mission_.set_uav_available(back);
}

void UsvNode::control_step(const TakenState& taken) {
  if (!taken.fresh) {
    set_state(taken.value ? MissionState::kStateLost : MissionState::kWaitingForState);
    return;
  }
  const core::HullState& x = *taken.value;
  // The reference is sampled at the time the state is for (its stamp), not
  // at the moment it is handled here; on simulated time that is now.
  const double state_time_s = taken.stamp_ns > 0 ? 1e-9 * static_cast<double>(taken.stamp_ns) : clock_.now_s();
  out_ = mission_.step(x, state_time_s, sim_time_ ? state_time_s : clock_.now_s());
  if (std::isfinite(out_.distance_to_go_m)) distance_to_go_m_ = out_.distance_to_go_m;
  if (std::isfinite(out_.tracking_error_m)) tracking_error_m_ = out_.tracking_error_m;
  set_state(out_.state);
  // Commands go out only while the vessel's state is known: silence lets
  // the vessel side's watchdog stop the propellers.
  publish_command(taken);
  if (config_.progress_log_period_s > 0 && progress_due_.due(since_start_.elapsed_s())) log_progress(x);
}

void UsvNode::set_state(MissionState state) {
  if (state_ == state) return;
  // Aborted: the reason the planner gave is the status's detail.
  const std::string detail = state == MissionState::kAborted ? failure_logged_ : "";
  spdlog::info("state: {}{}", to_string(state), detail.empty() ? "" : " (" + detail + ")");
  heartbeat_.set_state(to_string(state), is_degraded(state) ? msg::HEALTH_WARN : msg::HEALTH_OK, detail);
  state_ = state;
}

void UsvNode::publish_command(const TakenState& taken) {
  dds::stamp(command_, clock_, "body", config_.basics.vehicle_id);
  // On simulated time the command answers exactly the state it was computed from.
  if (sim_time_) command_.header().stamp_ns(taken.stamp_ns);
  command_.tau_u_n(out_.tau[0]);
  command_.tau_r_nm(out_.tau[1]);
  command_.valid_for_s(config_.command_valid_for_s);
  command_.plan_id(out_.plan_id);
  command_.compute_time_s(out_.control_time_s);
  thrust_writer_.write(command_);
  const auto& plan = mission_.plan();
  if (out_.plan_took_over && plan && plan->map_stamp_ns > 0) {
    frame_to_command_s_ =
        1e-9 * (static_cast<double>(command_.header().stamp_ns()) - static_cast<double>(plan->map_stamp_ns));
    spdlog::info("plan {} in force: first command {:.0f} ms after the newest camera frame in its map", plan->plan_id,
                 1e3 * frame_to_command_s_);
  }
}

// Each plan is published before it is tracked, stamped at its start: its
// initial trajectory first, then (when the optimiser is done) its optimised
// one, each once (PlanMessages).
void UsvNode::publish_plan(const PlanUpdate& update) {
  const PlanResult& r = update.result;
  if (r.ok() && update.plan_id != plan_logged_) {
    spdlog::info("plan {} ({}): {} - {}; goal {}, {:.1f} m, {} samples, {:.1f} ms", update.plan_id, update.trigger,
                 to_string(r.status), r.reason, update.goal_id, r.path.length_m(), r.trajectory.size(),
                 1e3 * r.total_time_s);
    plan_logged_ = update.plan_id;
    failure_logged_.clear();
    save_state();  // the next plan id
  } else if (!r.ok()) {
    // A failed attempt has no plan id; each new reason is logged once.
    std::string failure = fmt::format("{} - {}", to_string(r.status), r.reason);
    if (failure != failure_logged_) {
      spdlog::info("planning failed ({}): {}; goal {}, {:.1f} ms", update.trigger, failure, update.goal_id,
                   1e3 * r.total_time_s);
      failure_logged_ = std::move(failure);
    }
  }
  if (update.optimised) {
    const OptimiserResult& o = *update.optimised;
    spdlog::log(o.ok() ? spdlog::level::info : spdlog::level::warn,
                "plan {} optimised: {} - {}; cost {:.4g} -> {:.4g}, min clearance {:.2f} m, {:.1f} ms{}",
                update.plan_id, to_string(o.status), o.reason, o.cost_reference, o.cost_optimised,
                o.feasibility.min_clearance_m, 1e3 * o.solve_time_s, o.ok() ? "" : "; tracking the initial trajectory");
  }
  for (msg::Trajectory& m : plan_messages_.of(update)) {
    dds::stamp(m, clock_, "world", config_.basics.vehicle_id);
    m.header().stamp_ns(static_cast<std::uint64_t>(core::seconds_to_ns(update.start_time_s)));
    plan_writer_.write(m);
  }
}

// No plan in force: the pair a late joiner of the plan topic then reads.
void UsvNode::publish_cancel() {
  for (msg::Trajectory& m : plan_messages_.cancelled(*cancel_to_publish_)) {
    dds::stamp(m, clock_, "world", config_.basics.vehicle_id);
    plan_writer_.write(m);
  }
  cancel_to_publish_.reset();
}

void UsvNode::log_progress(const core::HullState& x) {
  spdlog::info("progress: {}, at ({:.1f}, {:.1f}) m, {:.1f} m to go, speed {:.2f} m/s, tracking error {:.2f} m",
               to_string(out_.state), x[0], x[1], distance_to_go_m_, std::hypot(x[3], x[4]),
               std::isfinite(tracking_error_m_) ? tracking_error_m_ : 0.0);
}

// The tracker's tracks, once per frame it took (at the cloud and scan rate).
void UsvNode::publish_tracks() {
  TrackSnapshot snapshot = planning_.tracks();
  if (snapshot.version == tracks_version_) return;
  tracks_version_ = snapshot.version;
  fill_tracks(snapshot, tracks_msg_);
  dds::stamp(tracks_msg_, clock_, "world", config_.basics.vehicle_id);
  tracks_msg_.header().stamp_ns(static_cast<std::uint64_t>(std::llround(snapshot.t_s * 1e9)));
  tracks_writer_.write(tracks_msg_);
  if (snapshot.rejections != tracks_rejections_) {
    if (snapshot.rejections != "none") spdlog::warn("tracker refused: {}", snapshot.rejections);
    tracks_rejections_ = snapshot.rejections;
  }
}

void UsvNode::publish_heartbeat() {
  const auto stats = planning_.stats();
  const auto set = [this](const std::string& key, double value) { heartbeat_.set_value(key, value); };
  set("vessel_states_rx", static_cast<double>(vessel_.count()));
  set("thrust_commands_tx", thrust_writer_.written());
  set("clouds_fused", static_cast<double>(stats.clouds));
  set("scans_fused", static_cast<double>(stats.scans));
  set("inputs_dropped", static_cast<double>(stats.dropped_inputs));  // clouds and scans beyond the worker's queue
  set("plans", static_cast<double>(stats.plans));
  set("plans_failed", static_cast<double>(stats.failed_plans));
  set("last_plan_time_s", stats.last_plan_time_s);
  set("optimisations", static_cast<double>(stats.optimisations));
  set("optimisations_failed", static_cast<double>(stats.failed_optimisations));
  set("last_optimisation_time_s", stats.last_optimisation_time_s);
  set("tracks", static_cast<double>(stats.tracks));
  set("tracks_confirmed", static_cast<double>(stats.confirmed_tracks));
  set("tracks_moving", static_cast<double>(stats.moving_tracks));
  set("moving_points_kept_out", static_cast<double>(stats.moving_points));
  set("moving_cells_freed", static_cast<double>(stats.moving_cells_freed));
  if (mission_.tracker_calls() > 0) set("nmpc_mean_solve_s", mission_.tracker_time_s() / mission_.tracker_calls());
  if (std::isfinite(distance_to_go_m_)) set("distance_to_go_m", distance_to_go_m_);
  if (std::isfinite(tracking_error_m_)) set("tracking_error_m", tracking_error_m_);
  if (std::isfinite(frame_to_command_s_)) set("frame_to_command_s", frame_to_command_s_);
  set("reference_waits", static_cast<double>(mission_.reference_waits()));
  set("clouds_refused", static_cast<double>(clouds_refused_.total()));
  set("goals_refused", static_cast<double>(goals_refused_.total()));
  set("goals_for_other_vehicles", static_cast<double>(goals_for_other_vehicles_));
  set("goals_taken", static_cast<double>(goals_taken_));
  set("goals_repeated", static_cast<double>(goals_repeated_));
  if (goals_.held()) set("goal_id", static_cast<double>(goals_.held()->request.goal_id));
  for (const auto& [why, n] : clouds_refused_.counts()) set("clouds_refused_" + why, static_cast<double>(n));
  for (const auto& [why, n] : goals_refused_.counts()) set("goals_refused_" + why, static_cast<double>(n));
  for (const auto& [why, n] : stats.measurements_refused) set("track_inputs_refused_" + why, static_cast<double>(n));
  for (const auto& [why, n] : stats.tracker_refused) set("tracker_refused_" + why, static_cast<double>(n));
  heartbeat_.publish();
}

void UsvNode::log_summary() const {
  {
    std::lock_guard<std::mutex> lock(cloud_age_mutex_);
    if (cloud_ages_ > 0) {
      spdlog::info("ObstacleCloud age on arrival (camera frame stamp to here): mean {:.0f} ms, max {:.0f} ms",
                   1e3 * cloud_age_sum_s_ / static_cast<double>(cloud_ages_), 1e3 * cloud_age_max_s_);
    }
  }
  const auto stats = planning_.stats();
  const std::string solve =
      mission_.tracker_calls() > 0
          ? fmt::format(" (mean solve {:.2f} ms)", 1e3 * mission_.tracker_time_s() / mission_.tracker_calls())
          : "";
  spdlog::info(
      "summary: final state {}; received {} VesselState, fused {} ObstacleCloud and {} RangeScan, made {} plans ({} "
      "failed), {} optimisations ({} infeasible), tracked with {}{} (the reference waited for the hull {} times), "
      "sent {} ThrusterCommand; distance to go {:.1f} m; refused ObstacleCloud: {}; refused MissionGoal: {}; peers: {}",
      state_ ? to_string(*state_) : "none", vessel_.count(), stats.clouds, stats.scans, stats.plans, stats.failed_plans,
      stats.optimisations, stats.failed_optimisations, to_string(config_.mission.tracker), solve,
      mission_.reference_waits(), thrust_writer_.written(), distance_to_go_m_, clouds_refused_.summary(),
      goals_refused_.summary(), peers_.alive_summary());
}

}  // namespace tandem::usv
