#include "sim/sim_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "shared/core/shutdown.hpp"

namespace tandem::sim {

namespace {

// The obstacles that come or go, each with whether it is there at t = 0.
std::vector<std::pair<std::size_t, bool>> timed_obstacles_of(const Scenario& scenario) {
  std::vector<std::pair<std::size_t, bool>> timed;
  for (std::size_t i = 0; i < scenario.world.obstacles.size(); ++i) {
    const Obstacle& o = scenario.world.obstacles[i];
    if (!o.always_present()) timed.emplace_back(i, o.present_at(0.0));
  }
  return timed;
}

// The ground-truth obstacle writer, only when asked for.
std::optional<dds::Writer<msg::ObstacleCloud>> truth_writer_if(bool wanted, dds::Participant& participant) {
  if (!wanted) return std::nullopt;
  return std::optional<dds::Writer<msg::ObstacleCloud>>(std::in_place, participant, dds::topics::kObstacles);
}

void log_peer(const std::string& node_name, bool up) { spdlog::info("peer {} {}", node_name, up ? "up" : "lost"); }

}  // namespace

SimNode::SimNode(const SimNodeConfig& config)
    : config_(config),
      lockstep_(config_.mode == SimMode::kLockstep),
      step_s_(lockstep_ ? config_.lockstep_period_s : config_.state_period_s),
      clock_(wall_clock_.now_ns()),
      model_(config_.vessel),
      simulation_(config_.scenario, model_, config_.simulation),
      participant_(config_.basics.node_name, config_.basics.dds),
      heartbeat_(participant_, config_.basics.node_name, "fleet", clock_),
      peers_(participant_, config_.basics.node_name, log_peer),
      state_writer_(participant_, dds::topics::kVesselState),
      true_state_writer_(participant_, dds::topics::kVesselStateTrue),
      uav_writer_(participant_, dds::topics::kUavState),
      camera_writer_(participant_, dds::topics::kCamera),
      scan_writer_(participant_, dds::topics::kRangeScan),
      clock_writer_(participant_, dds::topics::kClock),
      tracks_true_writer_(participant_, dds::topics::kTracksTrue),
      truth_writer_(truth_writer_if(config_.ground_truth_obstacles, participant_)),
      thrust_reader_(
          participant_, dds::topics::kThrust,
          [this](const msg::ThrusterCommand& c, const eprosima::fastdds::dds::SampleInfo&) { on_thrust_command(c); }),
      setpoint_reader_(
          participant_, dds::topics::kUavSetpoint,
          [this](const msg::UavSetpoint& s, const eprosima::fastdds::dds::SampleInfo&) { on_uav_setpoint(s); }),
      goal_reader_(participant_, dds::topics::kGoal,
                   [this](const msg::MissionGoal& g, const eprosima::fastdds::dds::SampleInfo& i) { on_goal(g, i); }),
      goal_changes_(config_.publish_goal ? config_.scenario.goal_changes : std::vector<ScenarioGoalChange>{}),
      timed_obstacles_(timed_obstacles_of(config_.scenario)),
      camera_due_(config_.camera_period_s),
      scan_due_(config_.scan_period_s),
      truth_due_(config_.ground_truth_obstacles ? config_.ground_truth_period_s : 0.0),
      tracks_true_due_(config_.camera_period_s > 0.0 ? config_.camera_period_s : config_.ground_truth_period_s) {
  start_emulators();
  if (config_.publish_goal) publish_goal(1, config_.scenario.goal);
  log_scenario();
  heartbeat_.set_state("running");
  if (!lockstep_ && config_.camera_period_s > 0) {
    camera_.emplace(simulation_, camera_writer_, config_.uav_id);
  }
}

// --- DDS callbacks ---------------------------------------------------------

void SimNode::on_thrust_command(const msg::ThrusterCommand& command) {
  if (command.header().vehicle_id() != config_.basics.vehicle_id) return;
  {
    std::lock_guard<std::mutex> lock(inputs_.mutex);
    inputs_.thrust = command;
    inputs_.thrust_stamp_ns = command.header().stamp_ns();
    ++inputs_.thrust_rx;
  }
  inputs_.command_arrived.notify_all();
}

void SimNode::on_uav_setpoint(const msg::UavSetpoint& setpoint) {
  // With PX4 emulated the UAV's setpoints come over PX4's topics only.
  if (setpoint.header().vehicle_id() != config_.uav_id || config_.px4_emulator_enabled) return;
  UavSetpointCommand command;
  for (int i = 0; i < 3; ++i) {
    command.position_ned_m(i) = setpoint.position_m()[i];
    command.velocity_ff_ned_mps(i) = setpoint.velocity_ff_mps()[i];
  }
  command.yaw_rad = setpoint.yaw_rad();
  std::lock_guard<std::mutex> lock(inputs_.mutex);
  inputs_.setpoint = command;
  ++inputs_.setpoint_rx;
}

// --- Set-up ----------------------------------------------------------------

void SimNode::start_emulators() {
  if (config_.px4_emulator_enabled) {
    px4_ = std::make_unique<Px4Emulator>(participant_, config_.px4_emulator);
    spdlog::info("PX4's DDS topics emulated (the UAV's setpoints come from them, not from tandem/uav/setpoint)");
  }
  if (config_.otter_emulator_enabled) {
    otter_ = std::make_unique<OtterEmulator>(config_.otter_emulator, clock_);
    spdlog::info("Otter interface emulated on {}:{} (commands come from it, not from DDS)", otter_->bound_address(),
                 otter_->port());
  }
}

void SimNode::log_scenario() const {
  const ScenarioGoal& goal = config_.scenario.goal;
  spdlog::info(
      "scenario '{}' ({} obstacles, {} of them there for a time only), goal ({:.1f}, {:.1f}) m, {} "
      "goal changes; {} on domain {} ({} profile)",
      config_.scenario.name, config_.scenario.world.obstacles.size(), timed_obstacles_.size(), goal.pose.x_m,
      goal.pose.y_m, goal_changes_.remaining(), lockstep_ ? "lockstep" : "real time", participant_.domain_id(),
      config_.basics.dds.profile);
  if (!config_.scenario.description.empty()) spdlog::info("scenario: {}", config_.scenario.description);
}

// Lockstep: start only once the USV's controller is there to answer (or give
// up waiting and run free): otherwise the first steps would run unanswered.
void SimNode::wait_for_usv() {
  const auto give_up = core::SteadyClock::now() + core::steady_seconds(config_.lockstep_wait_for_usv_s);
  while (!core::Shutdown::requested() && core::SteadyClock::now() < give_up &&
         (thrust_reader_.matched() == 0 || state_writer_.matched() == 0)) {
    core::Shutdown::wait_for(std::chrono::milliseconds(10));
  }
  // ... and knows its goal (the goal writer is reliable: wait for the acknowledgement).
  if (goal_writer_ && thrust_reader_.matched() > 0) {
    goal_writer_->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.lockstep_timeout_s));
  }
  spdlog::info(thrust_reader_.matched() > 0 ? "lockstep: the USV's controller is here, starting"
                                            : "lockstep: no USV controller, running free");
}

// --- The loop --------------------------------------------------------------

int SimNode::run(double run_for_s) {
  if (lockstep_) wait_for_usv();
  // Simulated time 0 is now (the set-up took a while).
  if (!lockstep_) clock_.set_epoch(wall_clock_.now_ns() - core::seconds_to_ns(simulation_.time_s()));
  const core::Stopwatch wall_time;
  const core::Deadline run_for(run_for_s);
  core::Ticker ticker(step_s_ / config_.real_time_factor);
  next_heartbeat_ = core::SteadyClock::now();
  while (!core::Shutdown::requested()) {
    step();
    publish_heartbeat();
    if (run_for.passed()) break;
    if (config_.duration_s > 0.0 && simulation_.time_s() >= config_.duration_s - 1e-9) break;
    if (!lockstep_) ticker.wait();
  }
  log_emulator_summaries();
  log_summary(wall_time.elapsed_s());
  return dds::kExitOk;
}

void SimNode::step() {
  const double t_s = simulation_.time_s();
  clock_.set_sim_time(t_s);
  const std::uint64_t stamp_ns = static_cast<std::uint64_t>(clock_.now_ns());
  log_obstacle_changes(t_s);
  withdraw_superseded_goal();
  // A goal change whose time has come, before the state of this time.
  publish_goal_changes(t_s);
  publish_sensors(t_s, stamp_ns);
  // Lockstep: wait for the USV's answer to this state (unless no one commands).
  if (lockstep_ && thrust_reader_.matched() > 0) wait_for_answer(stamp_ns);
  // Take the inputs, then advance the world.
  take_commands();
  advance();
}

void SimNode::log_obstacle_changes(double t_s) {
  for (auto& [index, present] : timed_obstacles_) {
    const Obstacle& o = config_.scenario.world.obstacles[index];
    if (o.present_at(t_s) == present) continue;
    present = !present;
    spdlog::info("obstacle '{}' {} at {:.2f} s", o.name, present ? "appears" : "disappears", t_s);
  }
}

void SimNode::publish_goal_changes(double t_s) {
  while (const auto due = goal_changes_.next_due(t_s)) {
    const ScenarioGoal& g = due->change.goal;
    publish_goal(due->goal_id, g);
    spdlog::info(
        "goal {} at {:.2f} s (scenario: {:.2f} s): ({:.1f}, {:.1f}) m{}, tolerance {:.1f} m, cruise "
        "{:.2f} m/s",
        due->goal_id, t_s, due->change.at_s, g.pose.x_m, g.pose.y_m,
        g.heading_free ? "" : fmt::format(", heading {:.2f} rad", g.pose.psi_rad), g.tolerance_m, g.cruise_speed_mps);
    // Lockstep: the USV knows the new goal before it answers this state.
    if (lockstep_ && thrust_reader_.matched() > 0) {
      goal_writer_->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.lockstep_timeout_s));
    }
  }
}

void SimNode::publish_goal(std::uint32_t goal_id, const ScenarioGoal& goal) {
  if (!goal_writer_) goal_writer_.emplace(participant_, dds::topics::kGoal);
  msg::MissionGoal message;
  dds::stamp(message, clock_, "world", config_.basics.vehicle_id);
  fill_mission_goal(goal, goal_id, message);
  fill_operating_area(config_.scenario.world.area, message);
  message.source("scenario");
  scenario_goal_stamp_ns_ = message.header().stamp_ns();
  goal_writer_->write(message);
}

// Another writer's goal (an operator's), on the listener thread; this
// participant's own samples are not another writer's.
void SimNode::on_goal(const msg::MissionGoal& goal, const eprosima::fastdds::dds::SampleInfo& info) {
  if (info.sample_identity.writer_guid().guidPrefix == participant_.native()->guid().guidPrefix) return;
  if (goal.header().vehicle_id() != config_.basics.vehicle_id) return;
  std::uint64_t seen = newest_other_goal_ns_;
  while (goal.header().stamp_ns() > seen &&
         !newest_other_goal_ns_.compare_exchange_weak(seen, goal.header().stamp_ns())) {
  }
}

void SimNode::withdraw_superseded_goal() {
  if (!goal_writer_ || newest_other_goal_ns_ <= scenario_goal_stamp_ns_) return;
  goal_writer_.reset();
  spdlog::info("a newer goal from another writer supersedes the scenario's: its goal writer is withdrawn");
}

// What the sensors see now.
void SimNode::publish_sensors(double t_s, std::uint64_t stamp_ns) {
  // With the Otter's interface emulated the vessel's navigation state goes
  // out over it (otter_bridge publishes it), as on the real vessel.
  if (!otter_) publish_vessel_state();
  dds::stamp(true_msg_, clock_, "world", config_.basics.vehicle_id);
  fill_vessel_state(simulation_.true_state(), simulation_.hull(), true_msg_);
  true_state_writer_.write(true_msg_);
  publish_uav(t_s);
  publish_clock(t_s);
  if (scan_due_.due(t_s)) publish_scan();
  if (truth_due_.due(t_s)) publish_ground_truth();
  if (tracks_true_due_.due(t_s)) publish_true_tracks();
  if (camera_due_.due(t_s)) publish_camera(t_s, stamp_ns);
  if (otter_) publish_otter_state();
}

void SimNode::publish_vessel_state() {
  dds::stamp(state_msg_, clock_, "world", config_.basics.vehicle_id);
  fill_vessel_state(simulation_.estimated_state(), simulation_.hull(), state_msg_);
  state_writer_.write(state_msg_);
}

// The UAV's state on Tandem's topic, or (PX4 emulated) on PX4's, whose
// setpoints then command the UAV.
void SimNode::publish_uav(double t_s) {
  if (px4_) {
    simulation_.command_uav(px4_->step(t_s, simulation_.uav()));
    return;
  }
  dds::stamp(uav_msg_, clock_, "world", config_.uav_id);
  fill_uav_state(simulation_.uav(), uav_msg_);
  uav_writer_.write(uav_msg_);
}

void SimNode::publish_clock(double t_s) {
  dds::stamp(clock_msg_, clock_, "none", "fleet");
  clock_msg_.elapsed_ns(static_cast<std::uint64_t>(core::seconds_to_ns(t_s)));
  clock_msg_.real_time_factor(lockstep_ ? 0.0 : config_.real_time_factor);
  clock_writer_.write(clock_msg_);
}

void SimNode::publish_scan() {
  dds::stamp(scan_msg_, clock_, "world", config_.basics.vehicle_id);
  fill_range_scan(simulation_.scan(), scan_msg_);
  scan_writer_.write(scan_msg_);
}

// The true obstacles in the camera's view (a perfect perception).
void SimNode::publish_ground_truth() {
  const Eigen::Isometry3d pose = simulation_.T_world_camera();
  const auto region =
      camera_footprint(simulation_.camera_config().intrinsics, pose, simulation_.camera_config().max_range_m);
  const auto cloud = oracle_cloud(simulation_.snapshot(), region, config_.ground_truth_spacing_m);
  dds::stamp(truth_msg_, clock_, "world", config_.uav_id);
  fill_oracle_cloud(cloud, pose.translation(), config_.ground_truth_spacing_m, truth_msg_);
  truth_writer_->write(truth_msg_);
}

void SimNode::publish_true_tracks() {
  fill_true_tracks(config_.scenario.world, simulation_.snapshot(), tracks_true_msg_);
  dds::stamp(tracks_true_msg_, clock_, "world", "fleet");
  tracks_true_writer_.write(tracks_true_msg_);
}

// Real time: handed to the render thread. Lockstep: rendered here.
void SimNode::publish_camera(double t_s, std::uint64_t stamp_ns) {
  if (camera_) {
    camera_->submit(simulation_.snapshot(), simulation_.T_world_camera(), t_s, stamp_ns, frame_index_++);
    return;
  }
  const auto image = simulation_.render_camera(frame_index_++);
  fill_camera_frame(image, simulation_.camera_config(), simulation_.T_world_camera(), true, frame_msg_);
  dds::stamp(frame_msg_, clock_, "camera", config_.uav_id);
  camera_writer_.write(frame_msg_);
}

// The vessel's true state as the Otter's on-board system reports it.
void SimNode::publish_otter_state() {
  const core::HullState& x = simulation_.true_state();
  OtterEmulatorState e;
  e.x_m = x(0);
  e.y_m = x(1);
  e.psi_rad = x(2);
  e.u_mps = x(3);
  e.v_mps = x(4);
  e.r_radps = x(5);
  constexpr double kRpmPerRadps = 60.0 / (2.0 * M_PI);
  e.rpm_port = simulation_.hull().n_port_radps() * kRpmPerRadps;
  e.rpm_stb = simulation_.hull().n_starboard_radps() * kRpmPerRadps;
  const auto& propulsion = config_.simulation.hull.propulsion;
  e.power_port_w = propulsion_power_w(propulsion, simulation_.hull().thrusts().port_n, x(3));
  e.power_stb_w = propulsion_power_w(propulsion, simulation_.hull().thrusts().starboard_n, x(3));
  otter_->publish_state(e);
}

// Lockstep: waits (up to lockstep_timeout_s) for a command stamped at or
// after this state's stamp.
void SimNode::wait_for_answer(std::uint64_t stamp_ns) {
  std::unique_lock<std::mutex> lock(inputs_.mutex);
  const bool answered = inputs_.command_arrived.wait_for(
      lock, std::chrono::duration<double>(config_.lockstep_timeout_s),
      [&] { return inputs_.thrust_stamp_ns >= stamp_ns || core::Shutdown::requested(); });
  if (!answered) ++lockstep_timeouts_;
}

// The latest thrust command (each only once) and UAV setpoint from DDS, or
// the Otter emulation's command.
void SimNode::take_commands() {
  {
    std::lock_guard<std::mutex> lock(inputs_.mutex);
    if (!otter_ && inputs_.thrust && inputs_.thrust_stamp_ns != last_thrust_stamp_ns_) {
      last_thrust_stamp_ns_ = inputs_.thrust_stamp_ns;
      simulation_.command_thrust(core::HullControl(inputs_.thrust->tau_u_n(), inputs_.thrust->tau_r_nm()),
                                 std::min(inputs_.thrust->valid_for_s(), config_.command_watchdog_s));
    }
    if (inputs_.setpoint && !px4_) {
      simulation_.command_uav(*inputs_.setpoint);
      inputs_.setpoint.reset();
    }
  }
  if (otter_) take_otter_command();
}

// Manual mode and not timed out: the Otter's command; else zero thrust.
void SimNode::take_otter_command() {
  const OtterCommand c = otter_->latest_command();
  if (c.mode == OtterCommandMode::kManual && !c.timed_out) {
    simulation_.command_thrust(core::HullControl(c.tau_u_n, c.tau_r_nm), config_.command_watchdog_s);
  } else {
    simulation_.command_thrust(core::HullControl::Zero(), 0.0);
  }
}

void SimNode::advance() {
  const std::uint64_t trips_before = simulation_.hull().watchdog_trips();
  simulation_.advance(step_s_);
  if (simulation_.hull().watchdog_trips() != trips_before) {
    spdlog::warn("watchdog: no fresh ThrusterCommand, thrust zeroed at {:.2f} s (trip {})", simulation_.time_s(),
                 simulation_.hull().watchdog_trips());
  }
}

// --- Reporting -------------------------------------------------------------

// Every heartbeat_period_s of wall time (counted from the last one sent).
void SimNode::publish_heartbeat() {
  const auto now = core::SteadyClock::now();
  if (now < next_heartbeat_) return;
  heartbeat_.set_value("sim_time_s", simulation_.time_s());
  heartbeat_.set_value("thrust_commands_rx", static_cast<double>(inputs_.thrust_rx));
  heartbeat_.set_value("watchdog_trips", static_cast<double>(simulation_.hull().watchdog_trips()));
  heartbeat_.set_value("energy_j", simulation_.hull().energy_j());
  heartbeat_.set_value("camera_frames_tx", static_cast<double>(camera_frames_tx()));
  if (camera_) heartbeat_.set_value("camera_frames_skipped", static_cast<double>(camera_->skipped()));
  if (lockstep_) heartbeat_.set_value("lockstep_timeouts", static_cast<double>(lockstep_timeouts_));
  if (otter_) {
    const auto stats = otter_->stats();
    heartbeat_.set_value("otter_commands_accepted", static_cast<double>(stats.commands_accepted));
    heartbeat_.set_value("otter_sentences_rejected", static_cast<double>(stats.rejected_total()));
    heartbeat_.set_value("otter_telemetry_sets_dropped", static_cast<double>(stats.telemetry_sets_dropped));
  }
  if (px4_) {
    const auto stats = px4_->stats();
    heartbeat_.set_value("px4_nav_state", stats.nav_state);
    heartbeat_.set_value("px4_offboard_losses", static_cast<double>(stats.offboard_losses));
    heartbeat_.set_value("px4_commands_accepted", static_cast<double>(stats.commands_accepted));
  }
  heartbeat_.publish();
  next_heartbeat_ = now + core::steady_seconds(config_.basics.heartbeat_period_s);
}

std::uint64_t SimNode::camera_frames_tx() const { return camera_ ? camera_->published() : camera_writer_.written(); }

void SimNode::log_emulator_summaries() const {
  if (otter_) {
    const auto s = otter_->stats();
    spdlog::info(
        "Otter interface: {} clients, {} commands accepted, {} sentences rejected, {} "
        "telemetry sets sent",
        s.clients_accepted, s.commands_accepted, s.rejected_total(), s.telemetry_sets_sent);
  }
  if (px4_) {
    const auto s = px4_->stats();
    spdlog::info(
        "PX4 topics: sent {} VehicleOdometry; received {} offboard heartbeats, {} TrajectorySetpoint, {} "
        "VehicleCommand ({} accepted); {} offboard losses; mode at the end {} ({})",
        s.odometry_tx, s.heartbeats_rx, s.setpoints_rx, s.commands_rx, s.commands_accepted, s.offboard_losses,
        s.nav_state,
        s.nav_state == 14  ? "offboard"
        : s.nav_state == 4 ? "hold"
                           : "other");
  }
}

void SimNode::log_summary(double wall_s) const {
  const core::HullState& x = simulation_.true_state();
  spdlog::info(
      "summary: simulated {:.1f} s in {:.1f} s wall ({:.1f}x); vessel at ({:.1f}, {:.1f}) m, "
      "heading {:.0f} deg, u {:.2f} m/s, energy {:.0f} J; published {} VesselState, {} "
      "CameraFrame, {} RangeScan; received {} ThrusterCommand, {} UavSetpoint; peers: {}",
      simulation_.time_s(), wall_s, simulation_.time_s() / std::max(wall_s, 1e-9), x(0), x(1),
      std::remainder(x(2), 2 * M_PI) * 180.0 / M_PI, x(3), simulation_.hull().energy_j(), state_writer_.written(),
      camera_frames_tx(), scan_writer_.written(), inputs_.thrust_rx, inputs_.setpoint_rx, peers_.alive_summary());
}

}  // namespace tandem::sim
