// usv_node: the vessel's mind. It fuses the UAV's obstacle clouds and its own
// range scans into a map, plans a path to the mission goal off the control
// thread, publishes it, and tracks it (NMPC by default) with thruster commands.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "shared/core/clock.hpp"
#include "shared/core/latest_sample.hpp"
#include "shared/core/rejection_counter.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/mission_clock.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/node_status.hpp"
#include "usv_node/mission_controller.hpp"
#include "usv_node/usv_messages.hpp"
#include "usv_node/usv_node_config.hpp"

namespace tandem {
namespace {

using Steady = std::chrono::steady_clock;


int run(const usv::UsvNodeConfig& node_config, double run_for_s) {
  const bool sim_time = node_config.basics.time_source == "sim";
  usv::UsvNodeConfig config = node_config;
  // On simulated time each plan goes out optimised (see PlanningWorkerConfig::initial_first).
  if (sim_time) config.planning.initial_first = false;
  const core::OtterModel model(config.vessel);
  usv::PlanningWorker planning(config.planning, model);
  usv::MissionController mission(config.mission, model, planning);
  // On simulated time the simulation does not run on while the planner
  // works: the first plan of a goal is waited for.
  if (sim_time) mission.wait_for_first_plan(std::chrono::milliseconds(2000));
  const std::string& vehicle = config.basics.vehicle_id;

  dds::Participant participant(config.basics.node_name, config.basics.dds);
  const core::SystemClock wall_clock;
  std::unique_ptr<dds::MissionClock> mission_clock;
  if (sim_time) mission_clock = std::make_unique<dds::MissionClock>(participant);
  const core::Clock& clock = sim_time ? static_cast<const core::Clock&>(*mission_clock) : wall_clock;
  dds::Heartbeat heartbeat(participant, config.basics.node_name, vehicle, clock);
  // The UAV's node: lost (liveliness) or back, acted on by the control loop.
  std::atomic<int> uav_news{0};  // 0 nothing new, 1 back, 2 lost
  dds::PeerMonitor peers(participant, config.basics.node_name, [&](const std::string& n, bool up) {
    spdlog::info("peer {} {}", n, up ? "up" : "lost");
    if (n == config.uav_node_name) uav_news = up ? 1 : 2;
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
  // Input from the network is checked whole before it is used (input_validation.hpp).
  core::RejectionCounter clouds_refused, goals_refused;
  const auto refuse = [](core::RejectionCounter& counter, const char* what, const char* reason) {
    if (counter.count(reason)) {
      spdlog::warn("refused {}: {} ({} refused so far: {})", what, reason, what, counter.summary());
    }
  };
  dds::Reader<msg::MissionGoal> goal_reader(
      participant, dds::topics::kGoal,
      [&](const msg::MissionGoal& g, const eprosima::fastdds::dds::SampleInfo&) {
        if (g.header().vehicle_id() != vehicle) return;
        if (const char* why = usv::check_goal(g.header().frame_id(), g.x_m(), g.y_m(), g.psi_rad(),
                                              g.position_tolerance_m(), g.cruise_speed_mps(), config.inputs,
                                              config.planning.area)) {
          refuse(goals_refused, "goal", why);
          return;
        }
        spdlog::info("goal {}: ({:.1f}, {:.1f}) m{}", g.goal_id(), g.x_m(), g.y_m(),
                     g.cancel() ? " cancelled" : "");
        mission.set_goal({g.goal_id(), usv::plan_goal_of(g), g.cruise_speed_mps(), g.cancel()});
      });
  // How old the clouds are when they arrive (the camera frame's stamp to
  // here: rendering or exposure, transport, the UAV's perception).
  std::mutex cloud_age_mutex;
  double cloud_age_sum_s = 0.0, cloud_age_max_s = 0.0;
  std::uint64_t cloud_ages = 0;
  // Clouds accepted, counted on arrival (the planner fuses them later, on
  // its own thread). A cloud that arrives while the UAV's node is marked
  // lost is reported once a loss: its data is back before its status.
  std::atomic<std::uint64_t> clouds_accepted{0};
  std::atomic<bool> uav_marked_lost{false}, cloud_while_lost_logged{false};
  dds::Reader<msg::ObstacleCloud> cloud_reader(
      participant, dds::topics::kObstacles,
      [&](const msg::ObstacleCloud& c, const eprosima::fastdds::dds::SampleInfo&) {
        const usv::CloudView view{c.header().frame_id(), c.header().stamp_ns(), c.points_xyz_m().data(),
                                  c.points_xyz_m().size()};
        if (const char* why = usv::check_cloud(view, config.inputs, config.planning.area, clock.now_ns())) {
          refuse(clouds_refused, "ObstacleCloud", why);
          return;
        }
        const double age_s = clock.now_s() - 1e-9 * static_cast<double>(c.header().stamp_ns());
        planning.add_cloud(usv::cloud_input_of(c, config.planning.map.min_point_height_m));
        const std::uint64_t accepted = ++clouds_accepted;
        if (uav_marked_lost && !cloud_while_lost_logged.exchange(true)) {
          spdlog::info("an ObstacleCloud arrived while the UAV is marked lost ({} ObstacleCloud accepted so far)",
                       accepted);
        }
        std::lock_guard<std::mutex> lock(cloud_age_mutex);
        cloud_age_sum_s += age_s;
        cloud_age_max_s = std::max(cloud_age_max_s, age_s);
        ++cloud_ages;
      });
  dds::Reader<msg::RangeScan> scan_reader(
      participant, dds::topics::kRangeScan,
      [&](const msg::RangeScan& s, const eprosima::fastdds::dds::SampleInfo&) {
        if (s.header().vehicle_id() != vehicle) return;
        planning.add_scan(usv::scan_input_of(s));
      });

  // Each new plan is published before it is tracked: its initial and (when
  // feasible) optimised trajectories, stamped at the plan's start. Only
  // plans that are tracked are published, so a late joiner (transient local,
  // depth 2) gets the plan in force.
  // Each plan is published before it is tracked, stamped at its start: its
  // initial trajectory first, then (when the optimiser is done) its
  // optimised one, each once. Failed plans are not published, so a late
  // joiner (transient local, depth 2) gets the plan in force.
  msg::Trajectory plan_msg;
  std::uint32_t initial_published = 0;  // plan id of the last initial trajectory published
  mission.on_new_plan([&](const usv::PlanUpdate& update) {
    const auto& r = update.result;
    const auto publish = [&](msg::TrajectoryKind kind) {
      usv::fill_trajectory(update, kind, plan_msg);
      dds::stamp(plan_msg, clock, "world", vehicle);
      plan_msg.header().stamp_ns(static_cast<std::uint64_t>(core::seconds_to_ns(update.start_time_s)));
      plan_writer.write(plan_msg);
    };
    if (update.plan_id != initial_published) {
      spdlog::info("plan {} ({}): {} - {}; {:.1f} m, {} samples, {:.1f} ms", update.plan_id, update.trigger,
                   usv::to_string(r.status), r.reason, r.path.length_m(), r.trajectory.size(),
                   1e3 * r.total_time_s);
      if (r.ok()) publish(msg::TRAJECTORY_KIND_INITIAL);
      initial_published = update.plan_id;
    }
    if (update.optimised) {
      const usv::OptimiserResult& o = *update.optimised;
      const auto log = o.ok() ? spdlog::level::info : spdlog::level::warn;
      spdlog::log(log, "plan {} optimised: {} - {}; cost {:.4g} -> {:.4g}, min clearance {:.2f} m, {:.1f} ms{}",
                  update.plan_id, usv::to_string(o.status), o.reason, o.cost_reference, o.cost_optimised,
                  o.feasibility.min_clearance_m, 1e3 * o.solve_time_s,
                  o.ok() ? "" : "; tracking the initial trajectory");
      if (o.ok() && r.ok()) publish(msg::TRAJECTORY_KIND_OPTIMISED);
    }
  });

  heartbeat.set_state("waiting_for_state");
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(config.control_period_s));
  const auto start = Steady::now();
  auto next_tick = start, next_heartbeat = start, next_progress = start;
  std::string last_state;
  msg::ThrusterCommand command;
  usv::ControlStep out;
  double distance_to_go = NAN, tracking_error = NAN;
  double frame_to_command_s = NAN;  // the newest camera frame in the map to the first command of a plan
  while (!core::Shutdown::requested()) {
    if (const int news = uav_news.exchange(0)) {
      const bool back = news == 1;
      if (back != mission.uav_available()) {
        const std::uint64_t accepted = clouds_accepted;
        if (back) {
          spdlog::info("UAV back: its clouds are fused again, plans at full speed ({} ObstacleCloud accepted so far)",
                       accepted);
        } else {
          cloud_while_lost_logged = false;
          spdlog::warn("UAV lost: sailing on the last map and the own range scans{} ({} ObstacleCloud accepted so far)",
                       config.mission.speed_without_uav_mps > 0
                           ? fmt::format(", at most {:.2f} m/s", config.mission.speed_without_uav_mps)
                           : "",
                       accepted);
        }
        uav_marked_lost = !back;
        mission.set_uav_available(back);
      }
    }
    // On simulated time every new vessel state is one control step.
    const auto taken = sim_time ? vessel.take_next(period)
                                : vessel.take_newest(std::chrono::duration<double>(config.state_timeout_s));
    const std::optional<core::HullState>& x = taken.value;
    // The time the state is for (its stamp): the reference is sampled at the
    // plant's time, not at the moment the state is handled here.
    const double state_time_s = taken.stamp_ns > 0 ? 1e-9 * static_cast<double>(taken.stamp_ns) : clock.now_s();
    const bool state_fresh = taken.fresh;
    if (sim_time && !state_fresh && x) {
      if (run_for_s > 0.0 && Steady::now() - start >= std::chrono::duration<double>(run_for_s)) break;
      continue;
    }

    std::string state;
    if (state_fresh) {
      // On simulated time the state is for exactly now.
      out = mission.step(*x, state_time_s, sim_time ? state_time_s : clock.now_s());
      state = out.state;
      if (std::isfinite(out.distance_to_go_m)) distance_to_go = out.distance_to_go_m;
      if (std::isfinite(out.tracking_error_m)) tracking_error = out.tracking_error_m;
    } else {
      state = x ? "state_lost" : "waiting_for_state";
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
      command.tau_u_n(out.tau[0]);
      command.tau_r_nm(out.tau[1]);
      command.valid_for_s(config.command_valid_for_s);
      command.plan_id(out.plan_id);
      command.compute_time_s(out.control_time_s);
      thrust_writer.write(command);
      const auto& plan = mission.plan();
      if (out.plan_took_over && plan && plan->map_stamp_ns > 0) {
        frame_to_command_s = 1e-9 * (static_cast<double>(command.header().stamp_ns()) -
                                     static_cast<double>(plan->map_stamp_ns));
        spdlog::info("plan {} in force: first command {:.0f} ms after the newest camera frame in its map",
                     plan->plan_id, 1e3 * frame_to_command_s);
      }
    }

    const auto now = Steady::now();
    if (config.progress_log_period_s > 0 && state_fresh && now >= next_progress) {
      spdlog::info("progress: {}, at ({:.1f}, {:.1f}) m, {:.1f} m to go, speed {:.2f} m/s, "
                   "tracking error {:.2f} m",
                   state, (*x)[0], (*x)[1], distance_to_go, std::hypot((*x)[3], (*x)[4]),
                   std::isfinite(tracking_error) ? tracking_error : 0.0);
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
      if (mission.tracker_calls() > 0) {
        heartbeat.set_value("nmpc_mean_solve_s", mission.tracker_time_s() / mission.tracker_calls());
      }
      if (std::isfinite(distance_to_go)) heartbeat.set_value("distance_to_go_m", distance_to_go);
      if (std::isfinite(tracking_error)) heartbeat.set_value("tracking_error_m", tracking_error);
      if (std::isfinite(frame_to_command_s)) heartbeat.set_value("frame_to_command_s", frame_to_command_s);
      heartbeat.set_value("reference_waits", static_cast<double>(mission.reference_waits()));
      heartbeat.set_value("clouds_refused", static_cast<double>(clouds_refused.total()));
      heartbeat.set_value("goals_refused", static_cast<double>(goals_refused.total()));
      for (const auto& [why, n] : clouds_refused.counts()) heartbeat.set_value("clouds_refused_" + why, static_cast<double>(n));
      for (const auto& [why, n] : goals_refused.counts()) heartbeat.set_value("goals_refused_" + why, static_cast<double>(n));
      heartbeat.publish();
      next_heartbeat = now + std::chrono::duration_cast<Steady::duration>(
                                 std::chrono::duration<double>(config.basics.heartbeat_period_s));
    }
    if (run_for_s > 0.0 && now - start >= std::chrono::duration<double>(run_for_s)) break;
    if (!sim_time) {
      // A steady period: the NMPC's warm start and its thrust-rate cost
      // assume it (a command off the beat for a new plan made tracking worse).
      next_tick += period;
      core::Shutdown::wait_for(next_tick - Steady::now());
    }
  }

  if (cloud_ages > 0) {
    spdlog::info("ObstacleCloud age on arrival (camera frame stamp to here): mean {:.0f} ms, max {:.0f} ms",
                 1e3 * cloud_age_sum_s / cloud_ages, 1e3 * cloud_age_max_s);
  }
  const auto stats = planning.stats();
  std::string seen;
  for (const auto& p : peers.alive_peers()) seen += (seen.empty() ? "" : ", ") + p;
  spdlog::info("summary: final state {}; received {} VesselState, fused {} ObstacleCloud and {} "
               "RangeScan, made {} plans ({} failed), {} optimisations ({} infeasible), tracked with {}{} (the reference "
               "waited for the hull {} times), sent {} ThrusterCommand; "
               "distance to go {:.1f} m; refused ObstacleCloud: {}; refused MissionGoal: {}; peers: {}",
               last_state, vessel.count(), stats.clouds, stats.scans, stats.plans, stats.failed_plans,
               stats.optimisations, stats.failed_optimisations, config.mission.tracker,
               mission.tracker_calls() > 0
                   ? fmt::format(" (mean solve {:.2f} ms)", 1e3 * mission.tracker_time_s() / mission.tracker_calls())
                   : "",
               mission.reference_waits(), thrust_writer.written(), distance_to_go, clouds_refused.summary(), goals_refused.summary(),
               seen.empty() ? "none" : seen);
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
