// usv_node: the vessel's mind. Reads the vessel state and the mission goal,
// and commands the thrusters (for now by direct goal seeking; the planner,
// optimiser and NMPC build on this loop).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "shared/core/clock.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/mission_clock.hpp"
#include "shared/dds/node_status.hpp"
#include "usv_node/usv_node_config.hpp"

namespace tandem {
namespace {

using Steady = std::chrono::steady_clock;

struct Inputs {
  std::mutex mutex;
  std::condition_variable state_arrived;
  std::optional<core::HullState> state;
  std::uint64_t state_stamp_ns = 0;
  Steady::time_point state_received;
  std::optional<msg::MissionGoal> goal;
  std::uint64_t states_rx = 0;
};

int run(const usv::UsvNodeConfig& config, double run_for_s) {
  const bool sim_time = config.basics.time_source == "sim";
  const core::OtterModel model(config.vessel);
  const usv::GoalSeekingController controller(model, config.goal_seeking);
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

  Inputs in;
  dds::Reader<msg::VesselState> state_reader(
      participant, dds::topics::kVesselState,
      [&](const msg::VesselState& s, const eprosima::fastdds::dds::SampleInfo&) {
        if (s.header().vehicle_id() != vehicle) return;
        core::HullState x;
        x << s.x_m(), s.y_m(), s.psi_rad(), s.u_mps(), s.v_mps(), s.r_radps();
        {
          std::lock_guard<std::mutex> lock(in.mutex);
          in.state = x;
          in.state_stamp_ns = s.header().stamp_ns();
          in.state_received = Steady::now();
          ++in.states_rx;
        }
        in.state_arrived.notify_all();
      });
  dds::Reader<msg::MissionGoal> goal_reader(
      participant, dds::topics::kGoal,
      [&](const msg::MissionGoal& g, const eprosima::fastdds::dds::SampleInfo&) {
        if (g.header().vehicle_id() != vehicle) return;
        spdlog::info("goal {}: ({:.1f}, {:.1f}) m{}", g.goal_id(), g.x_m(), g.y_m(),
                     g.cancel() ? " cancelled" : "");
        std::lock_guard<std::mutex> lock(in.mutex);
        in.goal = g;
      });

  heartbeat.set_state("waiting_for_state");
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(config.control_period_s));
  const auto start = Steady::now();
  auto next_tick = start;
  auto next_heartbeat = start;
  auto next_progress = start;
  std::string last_state;
  msg::ThrusterCommand command;
  double distance_to_go = NAN;
  std::uint64_t handled_stamp_ns = 0;
  while (!core::Shutdown::requested()) {
    std::optional<core::HullState> x;
    std::optional<msg::MissionGoal> goal;
    bool state_fresh = false;
    {
      std::unique_lock<std::mutex> lock(in.mutex);
      if (sim_time) {
        // On simulated time every new vessel state is one control step.
        in.state_arrived.wait_for(lock, period, [&] {
          return in.state_stamp_ns > handled_stamp_ns || core::Shutdown::requested();
        });
        state_fresh = in.state_stamp_ns > handled_stamp_ns;
        handled_stamp_ns = in.state_stamp_ns;
      } else {
        state_fresh = in.state && Steady::now() - in.state_received <
                                      std::chrono::duration<double>(config.state_timeout_s);
      }
      x = in.state;
      goal = in.goal;
    }
    if (sim_time && !state_fresh && x) {
      // No new state this period: the simulator is paused or gone; nothing to answer.
      if (run_for_s > 0.0 && Steady::now() - start >= std::chrono::duration<double>(run_for_s)) break;
      continue;
    }

    std::string state;
    core::HullControl tau = core::HullControl::Zero();
    if (!state_fresh) {
      state = x ? "state_lost" : "waiting_for_state";
    } else if (!goal || goal->cancel()) {
      state = "waiting_for_goal";
    } else {
      usv::GoalSeekingTarget target;
      target.x_m = goal->x_m();
      target.y_m = goal->y_m();
      target.tolerance_m = goal->position_tolerance_m();
      target.cruise_speed_mps =
          goal->cruise_speed_mps() > 0 ? goal->cruise_speed_mps() : config.default_cruise_speed_mps;
      distance_to_go = std::hypot(target.x_m - (*x)[0], target.y_m - (*x)[1]);
      const bool arrived = usv::GoalSeekingController::arrived(*x, target);
      state = arrived ? "arrived" : "seeking_goal";
      tau = controller.command(*x, target);
    }
    if (state != last_state) {
      spdlog::info("state: {}", state);
      heartbeat.set_state(state, state == "state_lost" ? msg::HEALTH_WARN : msg::HEALTH_OK);
      last_state = state;
    }
    // Commands go out only while the vessel's state is known: silence lets
    // the vessel side's watchdog stop the propellers.
    if (state_fresh) {
      dds::stamp(command, clock, "body", vehicle);
      // On simulated time the command answers exactly the state it was computed from.
      if (sim_time) command.header().stamp_ns(handled_stamp_ns);
      command.tau_u_n(tau[0]);
      command.tau_r_nm(tau[1]);
      command.valid_for_s(config.command_valid_for_s);
      thrust_writer.write(command);
    }

    const auto now = Steady::now();
    if (config.progress_log_period_s > 0 && state_fresh && now >= next_progress) {
      spdlog::info("progress: {}, at ({:.1f}, {:.1f}) m, {:.1f} m to go, speed {:.2f} m/s, "
                   "tau ({:.0f} N, {:.1f} N m)",
                   state, (*x)[0], (*x)[1], distance_to_go, std::hypot((*x)[3], (*x)[4]), tau[0],
                   tau[1]);
      next_progress = now + std::chrono::duration_cast<Steady::duration>(
                                std::chrono::duration<double>(config.progress_log_period_s));
    }
    if (now >= next_heartbeat) {
      heartbeat.set_value("vessel_states_rx", static_cast<double>(in.states_rx));
      heartbeat.set_value("thrust_commands_tx", thrust_writer.written());
      if (std::isfinite(distance_to_go)) heartbeat.set_value("distance_to_go_m", distance_to_go);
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

  std::string seen;
  for (const auto& p : peers.alive_peers()) seen += (seen.empty() ? "" : ", ") + p;
  spdlog::info("summary: final state {}; received {} VesselState, sent {} ThrusterCommand; "
               "distance to go {:.1f} m; peers: {}",
               last_state, in.states_rx, thrust_writer.written(), distance_to_go,
               seen.empty() ? "none" : seen);
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"usv_node: plans and controls the USV over DDS"};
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
