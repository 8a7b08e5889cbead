// sim_node: the world. Integrates the Otter hull under the USV's thruster
// commands and publishes the vessel's state and the mission clock over DDS.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "shared/core/clock.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/node_status.hpp"
#include "sim/sim_node_config.hpp"

namespace tandem {
namespace {


struct PendingCommand {
  std::mutex mutex;
  core::HullControl tau = core::HullControl::Zero();
  double valid_for_s = 0.0;
  bool fresh = false;
};

int run(const sim::SimNodeConfig& config, double run_for_s) {
  const core::SystemClock clock;
  const core::OtterModel model(config.vessel);
  sim::HullPlant plant(model, config.hull);
  const std::string& vehicle = config.basics.vehicle_id;

  dds::Participant participant(config.basics.node_name, config.basics.dds);
  dds::Heartbeat heartbeat(participant, config.basics.node_name, vehicle, clock);
  dds::PeerMonitor peers(participant, config.basics.node_name, [](const std::string& n, bool up) {
    spdlog::info("peer {} {}", n, up ? "up" : "lost");
  });
  dds::Writer<msg::VesselState> state_writer(participant, dds::topics::kVesselState);
  dds::Writer<msg::Clock> clock_writer(participant, dds::topics::kClock);
  dds::Writer<msg::MissionGoal> goal_writer(participant, dds::topics::kGoal);

  PendingCommand pending;
  std::atomic<std::uint64_t> commands_rx{0};
  dds::Reader<msg::ThrusterCommand> thrust_reader(
      participant, dds::topics::kThrust,
      [&](const msg::ThrusterCommand& c, const eprosima::fastdds::dds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(pending.mutex);
        pending.tau = core::HullControl(c.tau_u_n(), c.tau_r_nm());
        pending.valid_for_s = c.valid_for_s();
        pending.fresh = true;
        ++commands_rx;
      });

  if (config.publish_goal) {
    msg::MissionGoal goal;
    dds::stamp(goal, clock, "world", vehicle);
    goal.goal_id(1);
    goal.x_m(config.goal.x_m);
    goal.y_m(config.goal.y_m);
    goal.psi_rad(config.goal.psi_rad);
    goal.heading_free(config.goal.heading_free);
    goal.position_tolerance_m(config.goal.tolerance_m);
    goal.cruise_speed_mps(config.goal.cruise_speed_mps);
    goal_writer.write(goal);
    spdlog::info("goal ({:.1f}, {:.1f}) m published", config.goal.x_m, config.goal.y_m);
  }

  heartbeat.set_state("running");
  spdlog::info("simulating the Otter on domain {} ({} profile), real-time factor {}",
               participant.domain_id(), config.basics.dds.profile, config.real_time_factor);

  const auto wall_period = std::chrono::duration<double>(config.publish_period_s /
                                                         config.real_time_factor);
  const auto start = std::chrono::steady_clock::now();
  auto next_tick = start;
  auto next_heartbeat = start;
  msg::VesselState state_msg;
  msg::Clock clock_msg;
  while (!core::Shutdown::requested()) {
    {
      std::lock_guard<std::mutex> lock(pending.mutex);
      if (pending.fresh) {
        plant.command(pending.tau, plant.time_s() + pending.valid_for_s);
        pending.fresh = false;
      }
    }
    plant.advance(config.publish_period_s);

    const core::HullState& x = plant.state();
    dds::stamp(state_msg, clock, "world", vehicle);
    state_msg.x_m(x[0]);
    state_msg.y_m(x[1]);
    state_msg.psi_rad(std::remainder(x[2], 2.0 * M_PI));
    state_msg.u_mps(x[3]);
    state_msg.v_mps(x[4]);
    state_msg.r_radps(x[5]);
    const auto thrusts = model.thrusts_from_tau(plant.applied());
    state_msg.n_port_radps(model.propeller_speed_from_thrust(thrusts.port_n));
    state_msg.n_starboard_radps(model.propeller_speed_from_thrust(thrusts.starboard_n));
    state_writer.write(state_msg);

    dds::stamp(clock_msg, clock, "", vehicle);
    clock_msg.sim_time_ns(static_cast<std::uint64_t>(core::seconds_to_ns(plant.time_s())));
    clock_msg.real_time_factor(config.real_time_factor);
    clock_writer.write(clock_msg);

    const auto now = std::chrono::steady_clock::now();
    if (now >= next_heartbeat) {
      heartbeat.set_value("sim_time_s", plant.time_s());
      heartbeat.set_value("thrust_commands_rx", static_cast<double>(commands_rx.load()));
      heartbeat.set_value("watchdog_trips", static_cast<double>(plant.watchdog_trips()));
      heartbeat.publish();
      next_heartbeat = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(config.basics.heartbeat_period_s));
    }
    if (run_for_s > 0.0 && now - start >= std::chrono::duration<double>(run_for_s)) break;
    next_tick += std::chrono::duration_cast<std::chrono::steady_clock::duration>(wall_period);
    core::Shutdown::wait_for(next_tick - std::chrono::steady_clock::now());
  }

  const core::HullState& x = plant.state();
  std::string seen;
  for (const auto& p : peers.alive_peers()) seen += (seen.empty() ? "" : ", ") + p;
  spdlog::info(
      "summary: simulated {:.1f} s; vessel at ({:.1f}, {:.1f}) m, heading {:.0f} deg, "
      "u {:.2f} m/s; published {} VesselState, received {} ThrusterCommand; peers: {}",
      plant.time_s(), x[0], x[1], std::remainder(x[2], 2 * M_PI) * 180.0 / M_PI, x[3],
      state_writer.written(), commands_rx.load(), seen.empty() ? "none" : seen);
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"sim_node: simulates the Otter USV and publishes its state over DDS"};
  tandem::dds::CommandLine cli;
  tandem::dds::add_common_options(app, cli, "config/sim_node.yaml");
  CLI11_PARSE(app, argc, argv);
  return tandem::dds::run_guarded("sim_node", [&] {
    auto config = tandem::sim::load_sim_node_config(cli.config_path);
    tandem::dds::apply_command_line(cli, config.basics);
    tandem::dds::setup_logging(config.basics.node_name, cli.log_level);
    tandem::core::Shutdown::install();
    return tandem::run(config, cli.run_for_s);
  });
}
