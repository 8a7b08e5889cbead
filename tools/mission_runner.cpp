#include "tools/mission_runner.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "shared/core/schedule.hpp"
#include "sim/obstacle_oracle.hpp"
#include "sim/sim_messages.hpp"
#include "sim/simulation.hpp"
#include "tools/plan_record.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/overhead_guidance.hpp"
#include "uav_node/perception/perception_pipeline.hpp"
#include "usv_node/mission_controller.hpp"
#include "usv_node/planning_worker.hpp"
#include "usv_node/usv_messages.hpp"

namespace tandem::runner {

ObstacleSource obstacle_source_from_string(const std::string& name) {
  if (name == "camera") return ObstacleSource::kCamera;
  if (name == "truth") return ObstacleSource::kTruth;
  if (name == "none") return ObstacleSource::kNone;
  throw std::invalid_argument("obstacle source '" + name + "': expected camera, truth or none");
}

RunnerConfig load_runner_config(const std::string& config_dir, const std::string& scenario_file) {
  const std::filesystem::path dir(config_dir);
  RunnerConfig c;
  c.sim = sim::load_sim_node_config((dir / "sim_node.yaml").string(), scenario_file);
  c.uav = uav::load_uav_node_config((dir / "uav_node.yaml").string());
  c.usv = usv::load_usv_node_config((dir / "usv_node.yaml").string());
  return c;
}

namespace {

using Steady = std::chrono::steady_clock;

std::uint64_t stamp_ns(double t_s) { return static_cast<std::uint64_t>(core::seconds_to_ns(t_s)); }

}  // namespace

RunResult run_mission(const RunnerConfig& config,
                      const std::function<void(double, const std::string&, double)>& progress) {
  const auto wall_start = Steady::now();
  const sim::Scenario& scenario = config.sim.scenario;
  const core::OtterModel plant_model(config.sim.vessel);
  sim::Simulation simulation(scenario, plant_model, config.sim.simulation);
  const core::OtterModel usv_model(config.usv.vessel);
  auto planning = usv::PlanningWorker::synchronous(config.usv.planning, usv_model);
  usv::MissionController mission(config.usv.mission, usv_model, *planning);
  std::unique_ptr<uav::PerceptionPipeline> perception;
  if (config.obstacles == ObstacleSource::kCamera) {
    perception = std::make_unique<uav::PerceptionPipeline>(config.uav.perception.pipeline);
  }

  report::MissionLogBuilder record;
  RunResult result;
  const std::string usv_name = config.usv.basics.node_name;
  // The trajectories as usv_node publishes them (the tracked ones, initial
  // and optimised), and the UAV's corridor: the newest of them.
  usv::PlanMessages plan_messages;
  std::vector<Eigen::Vector2d> corridor;
  mission.on_new_plan([&](const usv::PlanUpdate& update) {
    if (!update.result.ok()) {
      spdlog::warn("t {:.1f} s: plan {} ({}) failed: {} - {}", simulation.time_s(), update.plan_id, update.trigger,
                   usv::to_string(update.result.status), update.result.reason);
    }
    for (const msg::Trajectory& plan_msg : plan_messages.of(update)) {
      corridor.clear();
      for (const auto& q : plan_msg.points()) corridor.emplace_back(q.x_m(), q.y_m());
      record.plan(report::plan_record_of(plan_msg, update.start_time_s));
    }
  });

  // The goals: the scenario's at the start (goal 1), then its goal changes.
  const auto give_goal = [&](const sim::ScenarioGoal& goal, std::uint32_t goal_id) {
    msg::MissionGoal g;  // what sim_node publishes for the operator
    sim::fill_mission_goal(goal, goal_id, g);
    mission.set_goal({goal_id, usv::plan_goal_of(g), g.cruise_speed_mps(), false});
  };
  give_goal(scenario.goal, 1);
  sim::GoalChangeSchedule goal_changes(scenario.goal_changes);

  const double step_s = config.sim.lockstep_period_s;
  core::Schedule camera_due(config.obstacles == ObstacleSource::kCamera ? config.sim.camera_period_s : 0.0);
  core::Schedule truth_due(config.obstacles == ObstacleSource::kTruth ? config.sim.ground_truth_period_s : 0.0);
  core::Schedule scan_due(config.sim.scan_period_s);
  const double hull_radius_m = config.usv.planning.planner.footprint.half_width_m;
  msg::VesselState state_msg;
  msg::RangeScan scan_msg;
  msg::CameraFrame frame_msg;
  msg::ObstacleCloud cloud_msg;
  std::uint64_t frame_index = 0;
  double next_progress_s = 0.0;
  usv::ControlStep out;
  while (simulation.time_s() <= config.timeout_s) {
    const double t = simulation.time_s();
    while (const auto due = goal_changes.next_due(t)) give_goal(due->change.goal, due->goal_id);

    // The simulator's sensors, through the messages the nodes exchange.
    sim::fill_vessel_state(simulation.true_state(), simulation.hull(), state_msg);
    record.vessel({t, state_msg.x_m(), state_msg.y_m(), state_msg.psi_rad(), state_msg.u_mps(), state_msg.v_mps(),
                   state_msg.r_radps(), state_msg.energy_j()});
    const Eigen::Vector3d& uav_at = simulation.uav().position_ned_m();
    record.uav({t, uav_at.x(), uav_at.y(), uav_at.z()});
    result.collided = result.collided || simulation.collided(hull_radius_m);
    sim::fill_vessel_state(simulation.estimated_state(), simulation.hull(), state_msg);
    core::HullState x;
    x << state_msg.x_m(), state_msg.y_m(), state_msg.psi_rad(), state_msg.u_mps(), state_msg.v_mps(),
        state_msg.r_radps();
    planning->update_vessel({x(0), x(1), x(2)}, x(3));
    if (scan_due.due(t)) {
      sim::fill_range_scan(simulation.scan(), scan_msg);
      planning->add_scan(usv::scan_input_of(scan_msg));
    }
    // The UAV's obstacle clouds, stamped with the frame's time.
    const auto add_cloud = [&]() {
      cloud_msg.header().stamp_ns(stamp_ns(t));
      planning->add_cloud(usv::cloud_input_of(cloud_msg, config.usv.planning.map.min_point_height_m));
      const auto& p = cloud_msg.points_xyz_m();
      for (std::size_t i = 0; i + 2 < p.size(); i += 3) record.mapped(t, p[i], p[i + 1]);
    };
    if (camera_due.due(t)) {
      const sim::RenderedFrame image = simulation.render_camera(frame_index++);
      sim::fill_camera_frame(image, simulation.camera_config(), simulation.T_world_camera(), true, frame_msg);
      frame_msg.header().stamp_ns(stamp_ns(t));
      uav::Frame frame;
      if (const auto refused = uav::frame_from_message(frame_msg, frame)) {
        throw std::runtime_error("the simulator's camera frame was refused: " + *refused);
      }
      uav::fill_cloud(perception->process(frame), config.uav.perception.pipeline.voxel_m, cloud_msg);
      cloud_msg.source(msg::OBSTACLE_SOURCE_UAV_CAMERA);
      add_cloud();
      ++result.frames;
    }
    if (truth_due.due(t)) {
      const Eigen::Isometry3d pose = simulation.T_world_camera();
      const auto region =
          sim::camera_footprint(simulation.camera_config().intrinsics, pose, simulation.camera_config().max_range_m);
      const auto truth = sim::oracle_cloud(simulation.snapshot(), region, config.sim.ground_truth_spacing_m);
      sim::fill_oracle_cloud(truth, pose.translation(), config.sim.ground_truth_spacing_m, cloud_msg);
      add_cloud();
    }
    planning->step();

    // usv_node's answer to this state, and uav_node's.
    out = mission.step(x, t, t);
    record.state(t, usv_name, usv::to_string(out.state));
    record.command({t, out.tau[0], out.tau[1], out.control_time_s, out.plan_id});
    simulation.command_thrust(out.tau, std::min(config.usv.command_valid_for_s, config.sim.command_watchdog_s));
    const double c = std::cos(x(2)), s = std::sin(x(2));
    const Eigen::Vector2d velocity(x(3) * c - x(4) * s, x(3) * s + x(4) * c);
    const uav::UavTarget target =
        config.uav.follow_plan && corridor.size() >= 2
            ? uav::corridor_target(config.uav.guidance, corridor, Eigen::Vector2d(x(0), x(1)), velocity)
            : uav::overhead_target(config.uav.guidance, Eigen::Vector2d(x(0), x(1)), x(2), velocity);
    simulation.command_uav({target.position_ned_m, target.velocity_ff_ned_mps, target.yaw_rad});

    if (progress && t >= next_progress_s) {
      progress(t, usv::to_string(out.state), out.distance_to_go_m);
      next_progress_s = t + 1.0;
    }
    if (out.state == usv::MissionState::kArrived && goal_changes.remaining() == 0) {
      result.arrived = true;
      break;
    }
    simulation.advance(step_s);
  }
  result.final_state = usv::to_string(out.state);
  result.sim_time_s = simulation.time_s();
  result.log = record.log();
  result.wall_time_s = std::chrono::duration<double>(Steady::now() - wall_start).count();
  return result;
}

}  // namespace tandem::runner
