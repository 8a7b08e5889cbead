// sim_node: the world as a DDS participant. It simulates the scenario's
// obstacles, the Otter, the UAV, the UAV's camera and the USV's range sensor,
// publishes what real sensors would, and takes the USV's thruster commands
// and the UAV's setpoints, in real time or in lockstep with the USV.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "shared/core/clock.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/core/schedule.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/node_status.hpp"
#include "sim/sim_messages.hpp"
#include "sim/sim_node_config.hpp"
#include "sim/sim_node_runtime.hpp"

namespace tandem {
namespace {

using Steady = std::chrono::steady_clock;

// What the DDS callbacks hand to the simulation thread.
struct Inputs {
  std::mutex mutex;
  std::condition_variable command_arrived;
  std::optional<msg::ThrusterCommand> thrust;
  std::uint64_t thrust_stamp_ns = 0;
  std::optional<sim::UavSetpointCommand> setpoint;
  std::uint64_t thrust_rx = 0;
  std::uint64_t setpoint_rx = 0;
};

int run(const sim::SimNodeConfig& config, double run_for_s) {
  const core::SystemClock wall;
  sim::SimulationClock clock(wall.now_ns());
  const core::OtterModel model(config.vessel);
  sim::Simulation simulation(config.scenario, model, config.simulation);
  const std::string& usv = config.basics.vehicle_id;
  const std::string& uav = config.uav_id;

  dds::Participant participant(config.basics.node_name, config.basics.dds);
  dds::Heartbeat heartbeat(participant, config.basics.node_name, usv, clock);
  dds::PeerMonitor peers(participant, config.basics.node_name, [](const std::string& n, bool up) {
    spdlog::info("peer {} {}", n, up ? "up" : "lost");
  });
  dds::Writer<msg::VesselState> state_writer(participant, dds::topics::kVesselState);
  dds::Writer<msg::VesselState> true_state_writer(participant, dds::topics::kVesselStateTrue);
  dds::Writer<msg::UavState> uav_writer(participant, dds::topics::kUavState);
  dds::Writer<msg::CameraFrame> camera_writer(participant, dds::topics::kCamera);
  dds::Writer<msg::RangeScan> scan_writer(participant, dds::topics::kRangeScan);
  dds::Writer<msg::Clock> clock_writer(participant, dds::topics::kClock);
  dds::Writer<msg::MissionGoal> goal_writer(participant, dds::topics::kGoal);
  // Only when asked for: with DDS Security, obstacle clouds are the UAV's to publish.
  std::optional<dds::Writer<msg::ObstacleCloud>> truth_writer;
  if (config.ground_truth_obstacles) truth_writer.emplace(participant, dds::topics::kObstacles);

  Inputs in;
  dds::Reader<msg::ThrusterCommand> thrust_reader(
      participant, dds::topics::kThrust,
      [&](const msg::ThrusterCommand& c, const eprosima::fastdds::dds::SampleInfo&) {
        if (c.header().vehicle_id() != usv) return;
        {
          std::lock_guard<std::mutex> lock(in.mutex);
          in.thrust = c;
          in.thrust_stamp_ns = c.header().stamp_ns();
          ++in.thrust_rx;
        }
        in.command_arrived.notify_all();
      });
  dds::Reader<msg::UavSetpoint> setpoint_reader(
      participant, dds::topics::kUavSetpoint,
      [&](const msg::UavSetpoint& s, const eprosima::fastdds::dds::SampleInfo&) {
        // With PX4 emulated the UAV's setpoints come over PX4's topics only.
        if (s.header().vehicle_id() != uav || config.px4_emulator_enabled) return;
        sim::UavSetpointCommand sp;
        for (int i = 0; i < 3; ++i) {
          sp.position_ned_m(i) = s.position_m()[i];
          sp.velocity_ff_ned_mps(i) = s.velocity_ff_mps()[i];
        }
        sp.yaw_rad = s.yaw_rad();
        std::lock_guard<std::mutex> lock(in.mutex);
        in.setpoint = sp;
        ++in.setpoint_rx;
      });

  // With PX4's topics emulated the UAV's state and setpoints go through them
  // (px4_bridge carries them to and from Tandem's), as on the real drone.
  std::unique_ptr<sim::Px4Emulator> px4;
  if (config.px4_emulator_enabled) {
    px4 = std::make_unique<sim::Px4Emulator>(participant, config.px4_emulator);
    spdlog::info("PX4's DDS topics emulated (the UAV's setpoints come from them, not from tandem/uav/setpoint)");
  }

  std::unique_ptr<sim::OtterEmulator> emulator;
  if (config.otter_emulator_enabled) {
    emulator = std::make_unique<sim::OtterEmulator>(config.otter_emulator, clock);
    spdlog::info("Otter interface emulated on {}:{} (commands come from it, not from DDS)",
                 emulator->bound_address(), emulator->port());
  }

  const auto publish_goal = [&](std::uint32_t goal_id, const sim::ScenarioGoal& g) {
    msg::MissionGoal goal;
    dds::stamp(goal, clock, "world", usv);
    sim::fill_mission_goal(g, goal_id, goal);
    goal_writer.write(goal);
  };
  const auto& goal_cfg = config.scenario.goal;
  if (config.publish_goal) publish_goal(1, goal_cfg);
  // The scenario's goal changes, published as the simulation time passes them
  // (only when sim_node stands in for the operator).
  sim::GoalChangeSchedule goal_changes(config.publish_goal ? config.scenario.goal_changes
                                                           : std::vector<sim::ScenarioGoalChange>{});
  const bool lockstep = config.mode == sim::SimMode::kLockstep;
  // The obstacles that come or go, and whether each was there at the last step (for the log).
  std::vector<std::pair<std::size_t, bool>> timed_obstacles;
  for (std::size_t i = 0; i < config.scenario.world.obstacles.size(); ++i) {
    const sim::Obstacle& o = config.scenario.world.obstacles[i];
    if (!o.always_present()) timed_obstacles.emplace_back(i, o.present_at(0.0));
  }
  spdlog::info("scenario '{}' ({} obstacles, {} of them there for a time only), goal ({:.1f}, {:.1f}) m, {} "
               "goal changes; {} on domain {} ({} profile)",
               config.scenario.name, config.scenario.world.obstacles.size(), timed_obstacles.size(), goal_cfg.pose.x_m,
               goal_cfg.pose.y_m, goal_changes.remaining(), lockstep ? "lockstep" : "real time",
               participant.domain_id(), config.basics.dds.profile);
  heartbeat.set_state("running");

  std::optional<sim::CameraWorker> camera;
  if (!lockstep && config.camera_period_s > 0) camera.emplace(simulation, camera_writer, uav);
  core::Schedule camera_due(config.camera_period_s), scan_due(config.scan_period_s);
  core::Schedule truth_due(config.ground_truth_obstacles ? config.ground_truth_period_s : 0.0);
  msg::ObstacleCloud truth_msg;
  std::uint64_t frame_index = 0, lockstep_timeouts = 0;
  msg::VesselState state_msg, true_msg;
  msg::UavState uav_msg;
  msg::RangeScan scan_msg;
  msg::CameraFrame frame_msg;
  msg::Clock clock_msg;

  if (lockstep) {
    // Start only once the USV's controller is there to answer (or give up
    // waiting and run free): otherwise the first steps would run unanswered.
    const auto give_up = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                             std::chrono::duration<double>(config.lockstep_wait_for_usv_s));
    while (!core::Shutdown::requested() && Steady::now() < give_up &&
           (thrust_reader.matched() == 0 || state_writer.matched() == 0)) {
      core::Shutdown::wait_for(std::chrono::milliseconds(10));
    }
    // ... and knows its goal (the goal writer is reliable: wait for the acknowledgement).
    if (config.publish_goal && thrust_reader.matched() > 0) {
      goal_writer.native()->wait_for_acknowledgments(
          eprosima::fastrtps::Duration_t(config.lockstep_timeout_s));
    }
    spdlog::info(thrust_reader.matched() > 0 ? "lockstep: the USV's controller is here, starting"
                                             : "lockstep: no USV controller, running free");
  }
  const double step_s = lockstep ? config.lockstep_period_s : config.state_period_s;
  const auto wall_step = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(step_s / config.real_time_factor));
  // Simulated time 0 is now (the set-up above took a while).
  if (!lockstep) clock.set_epoch(wall.now_ns() - core::seconds_to_ns(simulation.time_s()));
  const auto start = Steady::now();
  auto next_tick = start, next_heartbeat = start;
  std::uint64_t last_thrust_stamp = 0;
  while (!core::Shutdown::requested()) {
    const double t = simulation.time_s();
    clock.set_sim_time(t);
    const std::uint64_t stamp = static_cast<std::uint64_t>(clock.now_ns());

    for (auto& [index, present] : timed_obstacles) {
      const sim::Obstacle& o = config.scenario.world.obstacles[index];
      if (o.present_at(t) == present) continue;
      present = !present;
      spdlog::info("obstacle '{}' {} at {:.2f} s", o.name, present ? "appears" : "disappears", t);
    }
    // A goal change whose time has come, before the state of this time.
    while (const auto due = goal_changes.next_due(t)) {
      const sim::ScenarioGoal& g = due->change.goal;
      publish_goal(due->goal_id, g);
      spdlog::info("goal {} at {:.2f} s (scenario: {:.2f} s): ({:.1f}, {:.1f}) m{}, tolerance {:.1f} m, cruise "
                   "{:.2f} m/s",
                   due->goal_id, t, due->change.at_s, g.pose.x_m, g.pose.y_m,
                   g.heading_free ? "" : fmt::format(", heading {:.2f} rad", g.pose.psi_rad), g.tolerance_m,
                   g.cruise_speed_mps);
      // Lockstep: the USV knows the new goal before it answers this state.
      if (lockstep && thrust_reader.matched() > 0) {
        goal_writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config.lockstep_timeout_s));
      }
    }

    // Publish what the sensors see now.
    // With the Otter's interface emulated the vessel's navigation state goes
    // out over it (otter_bridge publishes it), as on the real vessel.
    if (!emulator) {
      dds::stamp(state_msg, clock, "world", usv);
      sim::fill_vessel_state(simulation.estimated_state(), simulation.hull(), state_msg);
      state_writer.write(state_msg);
    }
    dds::stamp(true_msg, clock, "world", usv);
    sim::fill_vessel_state(simulation.true_state(), simulation.hull(), true_msg);
    true_state_writer.write(true_msg);
    if (px4) {
      simulation.command_uav(px4->step(t, simulation.uav()));
    } else {
      dds::stamp(uav_msg, clock, "world", uav);
      sim::fill_uav_state(simulation.uav(), uav_msg);
      uav_writer.write(uav_msg);
    }
    dds::stamp(clock_msg, clock, "", usv);
    clock_msg.sim_time_ns(static_cast<std::uint64_t>(core::seconds_to_ns(t)));
    clock_msg.real_time_factor(lockstep ? 0.0 : config.real_time_factor);
    clock_writer.write(clock_msg);
    if (scan_due.due(t)) {
      dds::stamp(scan_msg, clock, "world", usv);
      sim::fill_range_scan(simulation.scan(), scan_msg);
      scan_writer.write(scan_msg);
    }
    if (truth_due.due(t)) {
      const Eigen::Isometry3d pose = simulation.T_world_camera();
      const auto region = sim::camera_footprint(simulation.camera_config().intrinsics, pose,
                                                simulation.camera_config().max_range_m);
      const auto cloud = sim::oracle_cloud(simulation.snapshot(), region, config.ground_truth_spacing_m);
      dds::stamp(truth_msg, clock, "world", uav);
      sim::fill_oracle_cloud(cloud, pose.translation(), config.ground_truth_spacing_m, truth_msg);
      truth_writer->write(truth_msg);
    }
    if (camera_due.due(t)) {
      if (camera) {
        camera->submit(simulation.snapshot(), simulation.T_world_camera(), t, stamp, frame_index++);
      } else {
        const auto image = simulation.render_camera(frame_index++);
        sim::fill_camera_frame(image, simulation.camera_config(), simulation.T_world_camera(), true,
                               frame_msg);
        dds::stamp(frame_msg, clock, "camera", uav);
        camera_writer.write(frame_msg);
      }
    }
    if (emulator) {
      const auto& x = simulation.true_state();
      sim::OtterEmulatorState e;
      e.x_m = x(0); e.y_m = x(1); e.psi_rad = x(2); e.u_mps = x(3); e.v_mps = x(4); e.r_radps = x(5);
      constexpr double kRpmPerRadps = 60.0 / (2.0 * M_PI);
      e.rpm_port = simulation.hull().n_port_radps() * kRpmPerRadps;
      e.rpm_stb = simulation.hull().n_starboard_radps() * kRpmPerRadps;
      e.power_port_w = sim::propulsion_power_w(config.simulation.hull.propulsion,
                                               simulation.hull().thrusts().port_n, x(3));
      e.power_stb_w = sim::propulsion_power_w(config.simulation.hull.propulsion,
                                              simulation.hull().thrusts().starboard_n, x(3));
      emulator->publish_state(e);
    }

    // Lockstep: wait for the USV's answer to this state (unless no one commands).
    if (lockstep && thrust_reader.matched() > 0) {
      std::unique_lock<std::mutex> lock(in.mutex);
      const bool answered = in.command_arrived.wait_for(
          lock, std::chrono::duration<double>(config.lockstep_timeout_s),
          [&] { return in.thrust_stamp_ns >= stamp || core::Shutdown::requested(); });
      if (!answered) ++lockstep_timeouts;
    }

    // Take the inputs, then advance the world.
    {
      std::lock_guard<std::mutex> lock(in.mutex);
      if (!emulator && in.thrust && in.thrust_stamp_ns != last_thrust_stamp) {
        last_thrust_stamp = in.thrust_stamp_ns;
        simulation.command_thrust(core::HullControl(in.thrust->tau_u_n(), in.thrust->tau_r_nm()),
                                  std::min(in.thrust->valid_for_s(), config.command_watchdog_s));
      }
      if (in.setpoint && !px4) {
        simulation.command_uav(*in.setpoint);
        in.setpoint.reset();
      }
    }
    if (emulator) {
      const sim::OtterCommand c = emulator->latest_command();
      if (c.mode == sim::OtterCommandMode::kManual && !c.timed_out) {
        simulation.command_thrust(core::HullControl(c.tau_u_n, c.tau_r_nm), config.command_watchdog_s);
      } else {
        simulation.command_thrust(core::HullControl::Zero(), 0.0);
      }
    }
    const std::uint64_t trips_before = simulation.hull().watchdog_trips();
    simulation.advance(step_s);
    if (simulation.hull().watchdog_trips() != trips_before) {
      spdlog::warn("watchdog: no fresh ThrusterCommand, thrust zeroed at {:.2f} s (trip {})", simulation.time_s(),
                   simulation.hull().watchdog_trips());
    }

    const auto now = Steady::now();
    if (now >= next_heartbeat) {
      heartbeat.set_value("sim_time_s", simulation.time_s());
      heartbeat.set_value("thrust_commands_rx", static_cast<double>(in.thrust_rx));
      heartbeat.set_value("watchdog_trips", static_cast<double>(simulation.hull().watchdog_trips()));
      heartbeat.set_value("energy_j", simulation.hull().energy_j());
      heartbeat.set_value("camera_frames_tx", camera ? camera->published() : camera_writer.written());
      if (lockstep) heartbeat.set_value("lockstep_timeouts", static_cast<double>(lockstep_timeouts));
      if (emulator) {
        const auto stats = emulator->stats();
        heartbeat.set_value("otter_commands_accepted", static_cast<double>(stats.commands_accepted));
        heartbeat.set_value("otter_sentences_rejected", static_cast<double>(stats.rejected_total()));
      }
      if (px4) {
        const auto stats = px4->stats();
        heartbeat.set_value("px4_nav_state", stats.nav_state);
        heartbeat.set_value("px4_offboard_losses", static_cast<double>(stats.offboard_losses));
        heartbeat.set_value("px4_commands_accepted", static_cast<double>(stats.commands_accepted));
      }
      heartbeat.publish();
      next_heartbeat = now + std::chrono::duration_cast<Steady::duration>(
                                 std::chrono::duration<double>(config.basics.heartbeat_period_s));
    }
    if (run_for_s > 0.0 && now - start >= std::chrono::duration<double>(run_for_s)) break;
    if (config.duration_s > 0.0 && simulation.time_s() >= config.duration_s - 1e-9) break;
    if (!lockstep) {
      next_tick += wall_step;
      core::Shutdown::wait_for(next_tick - Steady::now());
    }
  }

  if (emulator) {
    const auto stats = emulator->stats();
    spdlog::info("Otter interface: {} clients, {} commands accepted, {} sentences rejected, {} "
                 "telemetry sets sent",
                 stats.clients_accepted, stats.commands_accepted, stats.rejected_total(),
                 stats.telemetry_sets_sent);
  }
  if (px4) {
    const auto s = px4->stats();
    spdlog::info("PX4 topics: sent {} VehicleOdometry; received {} offboard heartbeats, {} TrajectorySetpoint, {} "
                 "VehicleCommand ({} accepted); {} offboard losses; mode at the end {} ({})",
                 s.odometry_tx, s.heartbeats_rx, s.setpoints_rx, s.commands_rx, s.commands_accepted,
                 s.offboard_losses, s.nav_state, s.nav_state == 14 ? "offboard" : s.nav_state == 4 ? "hold" : "other");
  }
  const core::HullState& x = simulation.true_state();
  const double wall_s = std::chrono::duration<double>(Steady::now() - start).count();
  std::string seen;
  for (const auto& p : peers.alive_peers()) seen += (seen.empty() ? "" : ", ") + p;
  spdlog::info(
      "summary: simulated {:.1f} s in {:.1f} s wall ({:.1f}x); vessel at ({:.1f}, {:.1f}) m, "
      "heading {:.0f} deg, u {:.2f} m/s, energy {:.0f} J; published {} VesselState, {} "
      "CameraFrame, {} RangeScan; received {} ThrusterCommand, {} UavSetpoint; peers: {}",
      simulation.time_s(), wall_s, simulation.time_s() / std::max(wall_s, 1e-9), x(0), x(1),
      std::remainder(x(2), 2 * M_PI) * 180.0 / M_PI, x(3), simulation.hull().energy_j(),
      state_writer.written(), camera ? camera->published() : camera_writer.written(),
      scan_writer.written(), in.thrust_rx, in.setpoint_rx, seen.empty() ? "none" : seen);
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"sim_node: simulates the world (Otter, UAV, camera, range sensor) over DDS"};
  tandem::dds::CommandLine cli;
  tandem::dds::add_common_options(app, cli, "config/sim_node.yaml");
  std::string scenario;
  app.add_option("-s,--scenario", scenario, "scenario YAML (default: the config's)");
  CLI11_PARSE(app, argc, argv);
  return tandem::dds::run_guarded("sim_node", [&] {
    auto config = tandem::sim::load_sim_node_config(cli.config_path, scenario);
    tandem::dds::apply_command_line(cli, config.basics);
    tandem::dds::setup_logging(config.basics.node_name, cli.log_level);
    tandem::core::Shutdown::install();
    return tandem::run(config, cli.run_for_s);
  });
}
