// usv_node: the vessel's mind. It fuses the UAV's obstacle clouds and its own
// range scans into a map, plans a path to the mission goal off the control
// thread, publishes it, and tracks it (NMPC by default) with thruster commands.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "shared/core/clock.hpp"
#include "shared/core/latest_sample.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/mission_clock.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/node_status.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/control/reference_sampler.hpp"
#include "usv_node/usv_messages.hpp"
#include "usv_node/usv_node_config.hpp"

namespace tandem {
namespace {

using Steady = std::chrono::steady_clock;


int run(const usv::UsvNodeConfig& config, double run_for_s) {
  const bool sim_time = config.basics.time_source == "sim";
  const core::OtterModel model(config.vessel);
  const usv::GoalSeekingController controller(model, config.goal_seeking);
  usv::PathFollower follower(controller, config.path_following);
  usv::NmpcTracker nmpc(model, config.nmpc);
  usv::PidLosTracker pid(model, config.pid);
  double plan_start_s = 0.0;  // mission time at which the followed plan's t = 0 is
  usv::PlanningWorker planning(config.planning, model);
  const std::string& vehicle = config.basics.vehicle_id;

  dds::Participant participant(config.basics.node_name, config.basics.dds);
  const core::SystemClock wall_clock;
  std::unique_ptr<dds::MissionClock> mission_clock;
  if (sim_time) mission_clock = std::make_unique<dds::MissionClock>(participant);
  const core::Clock& clock = sim_time ? static_cast<const core::Clock&>(*mission_clock) : wall_clock;
  dds::Heartbeat heartbeat(participant, config.basics.node_name, vehicle, clock);
  dds::PeerMonitor peers(participant, config.basics.node_name, [](const std::string& n, bool up) {
    spdlog::info("peer {} {}", n, up ? "up" : "lost");
  });
  dds::Writer<msg::ThrusterCommand> thrust_writer(participant, dds::topics::kThrust);
  dds::Writer<msg::Trajectory> plan_writer(participant, dds::topics::kPlan);

  core::LatestSample<core::HullState> vessel;
  dds::Reader<msg::VesselState> state_reader(
      participant, dds::topics::kVesselState,
      [&](const msg::VesselState& s, const eprosima::fastdds::dds::SampleInfo&) {
        if (s.header().vehicle_id() != vehicle) return;
        core::HullState x;
        x << s.x_m(), s.y_m(), s.psi_rad(), s.u_mps(), s.v_mps(), s.r_radps();
        planning.update_vessel({x(0), x(1), x(2)}, x(3));
        vessel.put(x, s.header().stamp_ns());
      });
  std::mutex goal_mutex;
  std::optional<msg::MissionGoal> goal;
  dds::Reader<msg::MissionGoal> goal_reader(
      participant, dds::topics::kGoal,
      [&](const msg::MissionGoal& g, const eprosima::fastdds::dds::SampleInfo&) {
        if (g.header().vehicle_id() != vehicle) return;
        spdlog::info("goal {}: ({:.1f}, {:.1f}) m{}", g.goal_id(), g.x_m(), g.y_m(),
                     g.cancel() ? " cancelled" : "");
        if (g.cancel()) {
          planning.cancel_goal();
        } else {
          planning.set_goal(g.goal_id(), usv::plan_goal_of(g));
        }
        std::lock_guard<std::mutex> lock(goal_mutex);
        goal = g;
      });
  dds::Reader<msg::ObstacleCloud> cloud_reader(
      participant, dds::topics::kObstacles,
      [&](const msg::ObstacleCloud& c, const eprosima::fastdds::dds::SampleInfo&) {
        planning.add_cloud(usv::cloud_input_of(c, config.planning.map.min_point_height_m));
      });
  dds::Reader<msg::RangeScan> scan_reader(
      participant, dds::topics::kRangeScan,
      [&](const msg::RangeScan& s, const eprosima::fastdds::dds::SampleInfo&) {
        if (s.header().vehicle_id() != vehicle) return;
        planning.add_scan(usv::scan_input_of(s));
      });

  heartbeat.set_state("waiting_for_state");
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(config.control_period_s));
  const auto start = Steady::now();
  auto next_tick = start, next_heartbeat = start, next_progress = start;
  std::string last_state;
  msg::ThrusterCommand command;
  msg::Trajectory plan_msg;
  std::optional<usv::PlanUpdate> plan;     // the plan being tracked
  std::optional<usv::PlanUpdate> pending;  // a new plan waiting for its start time
  double distance_to_go = NAN;
  std::uint64_t tracker_calls = 0;
  double last_tracking_error_m = NAN;  // distance to the tracked reference at the last control step
  core::HullControl last_tau = core::HullControl::Zero();  // the command in force
  double last_error_replan_s = -1e9;  // when a tracking-error replan was last asked for (at most one per 2 s)
  std::optional<std::uint32_t> awaited_goal_id;  // sim time: the goal whose first plan was waited for
  double tracker_time_s = 0.0;
  while (!core::Shutdown::requested()) {
    // On simulated time every new vessel state is one control step.
    const auto taken = sim_time ? vessel.take_next(period)
                                : vessel.take_newest(std::chrono::duration<double>(config.state_timeout_s));
    const std::optional<core::HullState>& x = taken.value;
    // The time the state is for (its stamp): the reference is sampled at the
    // plant's time, not at the moment the state is handled here.
    const double state_time_s = taken.stamp_ns > 0 ? 1e-9 * static_cast<double>(taken.stamp_ns) : clock.now_s();
    const bool state_fresh = taken.fresh;
    std::optional<msg::MissionGoal> g;
    {
      std::lock_guard<std::mutex> lock(goal_mutex);
      g = goal;
    }
    if (sim_time && !state_fresh && x) {
      if (run_for_s > 0.0 && Steady::now() - start >= std::chrono::duration<double>(run_for_s)) break;
      continue;
    }

    // A new plan from the worker: publish it (initial and optimised) and
    // track the optimised trajectory, or the initial one when the optimiser
    // found no feasible trajectory.
    // On simulated time the first plan of a goal is waited for, once per
    // goal and up to 2 s of wall time: the simulation does not run on while
    // the planner works.
    const bool await_first_plan = sim_time && g && !g->cancel() && x && g->goal_id() != awaited_goal_id;
    if (await_first_plan) awaited_goal_id = g->goal_id();
    if (auto update = await_first_plan ? planning.wait_for_plan(std::chrono::milliseconds(2000))
                                       : planning.take_plan()) {
      const auto& r = update->result;
      spdlog::info("plan {} ({}): {} - {}; {:.1f} m, {} samples, {:.1f} ms", update->plan_id,
                   update->trigger, usv::to_string(r.status), r.reason, r.path.length_m(),
                   r.trajectory.size(), 1e3 * r.total_time_s);
      // The plan's t = 0: the time of the predicted start it was planned
      // from, or now (from the vessel's pose).
      const double start_s = std::isfinite(update->start_time_s) ? update->start_time_s : state_time_s;
      update->start_time_s = start_s;
      const auto publish = [&](msg::TrajectoryKind kind) {
        usv::fill_trajectory(*update, kind, plan_msg);
        dds::stamp(plan_msg, clock, "world", vehicle);
        plan_msg.header().stamp_ns(static_cast<std::uint64_t>(core::seconds_to_ns(start_s)));
        plan_writer.write(plan_msg);
      };
      // Only plans that are tracked are published: a late joiner (transient
      // local, depth 2) gets the plan in force, initial and optimised.
      if (r.ok()) publish(msg::TRAJECTORY_KIND_INITIAL);
      if (update->optimised) {
        const usv::OptimiserResult& o = *update->optimised;
        const auto log = o.ok() ? spdlog::level::info : spdlog::level::warn;
        spdlog::log(log, "plan {} optimised: {} - {}; cost {:.4g} -> {:.4g}, min clearance {:.2f} m, {:.1f} ms{}",
                    update->plan_id, usv::to_string(o.status), o.reason, o.cost_reference, o.cost_optimised,
                    o.feasibility.min_clearance_m, 1e3 * o.solve_time_s,
                    o.ok() ? "" : "; tracking the initial trajectory");
        if (o.ok() && r.ok()) publish(msg::TRAJECTORY_KIND_OPTIMISED);
      }
      if (r.ok()) {
        // A replan takes over at its start time (the old plan is tracked until then).
        pending = std::move(update);
      } else {
        follower.set_path({});
        plan.reset();
        pending.reset();
      }
    }
    if (pending && (!plan || state_time_s >= pending->start_time_s)) {
      follower.set_path(usv::path_points(pending->tracked()));
      nmpc.reset();
      pid.reset();
      plan_start_s = pending->start_time_s;
      plan = std::move(pending);
      pending.reset();
    }

    std::string state;
    core::HullControl tau = core::HullControl::Zero();
    double control_time_s = 0.0;
    const double cruise = g && g->cruise_speed_mps() > 0 ? g->cruise_speed_mps() : config.default_cruise_speed_mps;
    if (!state_fresh) {
      state = x ? "state_lost" : "waiting_for_state";
    } else if (!g || g->cancel()) {
      state = "idle";
    } else {
      distance_to_go = std::hypot(g->x_m() - (*x)[0], g->y_m() - (*x)[1]);
      if (distance_to_go < g->position_tolerance_m()) {
        state = "arrived";
      } else if (plan && (plan->goal_id == g->goal_id() || pending)) {
        // Tracking; replanning while the worker works on a new plan or one
        // waits for its start (also one for a new goal: the old plan is
        // tracked until the new one takes over).
        state = pending || planning.phase() != usv::WorkerPhase::kIdle ? "replanning" : "tracking";
        // On wall time the state is a little old when it is handled (up to a
        // state period plus the transport): the controller starts from the
        // state predicted for now with the command in force, so the loop has
        // no dead time. (On simulated time the state is for exactly now.)
        core::HullState x_now = *x;
        double t_now = state_time_s;
        if (!sim_time) {
          const double age = clock.now_s() - state_time_s;
          if (age > 0.0 && age < config.state_timeout_s) {
            const int steps = static_cast<int>(std::ceil(age / 0.01));
            for (int i = 0; i < steps; ++i) x_now = model.step(x_now, last_tau, age / steps);
            t_now = clock.now_s();
          }
        }
        const double t_ref = t_now - plan_start_s;
        const auto& ref = plan->tracked();
        // The next plan begins where this reference will be replan_lead_s from now.
        const double t_next = t_ref + config.replan_lead_s;
        if (t_next < ref.back().t_s) {
          const usv::TrajectoryPoint p = usv::sample_trajectory(ref, t_next);
          planning.set_plan_start({{p.x_m, p.y_m, p.psi_rad}, p.u_mps, t_now + config.replan_lead_s});
        } else {
          planning.clear_plan_start();
        }
        const usv::TrajectoryPoint here = usv::sample_trajectory(ref, t_ref);
        last_tracking_error_m = std::hypot(x_now[0] - here.x_m, x_now[1] - here.y_m);
        // Too far off the reference (a gust, a manoeuvre it could not follow):
        // plan again from where the hull is.
        if (last_tracking_error_m > config.replan_tracking_error_m && !pending &&
            planning.phase() == usv::WorkerPhase::kIdle && t_now - last_error_replan_s > 2.0) {
          planning.request_replan("tracking error");
          last_error_replan_s = t_now;
        }
        const auto control_start = Steady::now();
        if (config.tracker == "nmpc") {
          const usv::NmpcOutput out = nmpc.step(x_now, t_ref, ref);
          tau = out.tau;
          ++tracker_calls;
          tracker_time_s += out.solve_time_s;
          if (out.status == usv::NmpcStatus::kFallback || out.status == usv::NmpcStatus::kStopped) {
            state = "tracking_fallback";
          }
        } else if (config.tracker == "pid") {
          tau = pid.step(x_now, t_ref, ref).tau;
        } else {
          tau = follower.command(x_now, cruise, g->position_tolerance_m());
        }
        control_time_s = std::chrono::duration<double>(Steady::now() - control_start).count();
      } else {
        planning.clear_plan_start();
        const auto stats = planning.stats();
        if (stats.failed_plans > 0 && !plan && planning.phase() == usv::WorkerPhase::kIdle) {
          state = "aborted";  // no path now; planning again when the map changes
        } else {
          state = planning.phase() == usv::WorkerPhase::kOptimising ? "optimising" : "planning";
        }
      }
    }
    if (state != last_state) {
      spdlog::info("state: {}", state);
      const bool degraded = state == "state_lost" || state == "aborted" || state == "tracking_fallback";
      heartbeat.set_state(state, degraded ? msg::HEALTH_WARN : msg::HEALTH_OK);
      last_state = state;
    }
    // Commands go out only while the vessel's state is known: silence lets
    // the vessel side's watchdog stop the propellers.
    if (state_fresh) {
      dds::stamp(command, clock, "body", vehicle);
      // On simulated time the command answers exactly the state it was computed from.
      if (sim_time) command.header().stamp_ns(taken.stamp_ns);
      last_tau = tau;
      command.tau_u_n(tau[0]);
      command.tau_r_nm(tau[1]);
      command.valid_for_s(config.command_valid_for_s);
      command.plan_id(plan ? plan->plan_id : 0);
      command.compute_time_s(control_time_s);
      thrust_writer.write(command);
    }

    const auto now = Steady::now();
    if (config.progress_log_period_s > 0 && state_fresh && now >= next_progress) {
      spdlog::info("progress: {}, at ({:.1f}, {:.1f}) m, {:.1f} m to go, speed {:.2f} m/s, "
                   "tracking error {:.2f} m",
                   state, (*x)[0], (*x)[1], distance_to_go, std::hypot((*x)[3], (*x)[4]),
                   std::isfinite(last_tracking_error_m) ? last_tracking_error_m : 0.0);
      next_progress = now + std::chrono::duration_cast<Steady::duration>(
                                std::chrono::duration<double>(config.progress_log_period_s));
    }
    if (now >= next_heartbeat) {
      const auto stats = planning.stats();
      heartbeat.set_value("vessel_states_rx", static_cast<double>(vessel.count()));
      heartbeat.set_value("thrust_commands_tx", thrust_writer.written());
      heartbeat.set_value("clouds_fused", static_cast<double>(stats.clouds));
      heartbeat.set_value("scans_fused", static_cast<double>(stats.scans));
      heartbeat.set_value("plans", static_cast<double>(stats.plans));
      heartbeat.set_value("plans_failed", static_cast<double>(stats.failed_plans));
      heartbeat.set_value("last_plan_time_s", stats.last_plan_time_s);
      heartbeat.set_value("optimisations", static_cast<double>(stats.optimisations));
      heartbeat.set_value("optimisations_failed", static_cast<double>(stats.failed_optimisations));
      heartbeat.set_value("last_optimisation_time_s", stats.last_optimisation_time_s);
      if (tracker_calls > 0) heartbeat.set_value("nmpc_mean_solve_s", tracker_time_s / tracker_calls);
      if (std::isfinite(distance_to_go)) heartbeat.set_value("distance_to_go_m", distance_to_go);
      if (std::isfinite(last_tracking_error_m)) heartbeat.set_value("tracking_error_m", last_tracking_error_m);
      heartbeat.publish();
      next_heartbeat = now + std::chrono::duration_cast<Steady::duration>(
                                 std::chrono::duration<double>(config.basics.heartbeat_period_s));
    }
    if (run_for_s > 0.0 && now - start >= std::chrono::duration<double>(run_for_s)) break;
    if (!sim_time) {
      next_tick += period;
      core::Shutdown::wait_for(next_tick - Steady::now());
    }
  }

  const auto stats = planning.stats();
  std::string seen;
  for (const auto& p : peers.alive_peers()) seen += (seen.empty() ? "" : ", ") + p;
  spdlog::info("summary: final state {}; received {} VesselState, fused {} ObstacleCloud and {} "
               "RangeScan, made {} plans ({} failed), {} optimisations ({} infeasible), tracked with {}{}, sent {} "
               "ThrusterCommand; "
               "distance to go {:.1f} m; peers: {}",
               last_state, vessel.count(), stats.clouds, stats.scans, stats.plans, stats.failed_plans,
               stats.optimisations, stats.failed_optimisations, config.tracker,
               tracker_calls > 0 ? fmt::format(" (mean solve {:.2f} ms)", 1e3 * tracker_time_s / tracker_calls) : "",
               thrust_writer.written(), distance_to_go, seen.empty() ? "none" : seen);
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"usv_node: maps, plans and controls the USV over DDS"};
  tandem::dds::CommandLine cli;
  tandem::dds::add_common_options(app, cli, "config/usv_node.yaml");
  CLI11_PARSE(app, argc, argv);
  return tandem::dds::run_guarded("usv_node", [&] {
    auto config = tandem::usv::load_usv_node_config(cli.config_path);
    tandem::dds::apply_command_line(cli, config.basics);
    tandem::dds::setup_logging(config.basics.node_name, cli.log_level);
    tandem::core::Shutdown::install();
    return tandem::run(config, cli.run_for_s);
  });
}
