#include "tools/mission_runner.hpp"

#include <spdlog/spdlog.h>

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
#include "usv_node/goal_arbiter.hpp"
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

std::uint64_t stamp_ns(double t_s) { return static_cast<std::uint64_t>(core::seconds_to_ns(t_s)); }

// One mission: the simulator, usv_node's and uav_node's pieces, stepped
// together every control period.
class MissionRun {
 public:
  explicit MissionRun(const RunnerConfig& config)
      : config_(config),
        plant_model_(config.sim.vessel),
        simulation_(config.sim.scenario, plant_model_, config.sim.simulation),
        usv_model_(config.usv.vessel),
        planning_(usv::PlanningWorker::synchronous(config.usv.planning, usv_model_)),
        mission_(config.usv.mission, usv_model_, *planning_),
        goal_changes_(config.sim.scenario.goal_changes),
        camera_due_(config.obstacles == ObstacleSource::kCamera ? config.sim.camera_period_s : 0.0),
        truth_due_(config.obstacles == ObstacleSource::kTruth ? config.sim.ground_truth_period_s : 0.0),
        scan_due_(config.sim.scan_period_s) {
    if (config.obstacles == ObstacleSource::kCamera) {
      perception_ = std::make_unique<uav::PerceptionPipeline>(config.uav.perception.pipeline);
    }
    mission_.on_new_plan([this](const usv::PlanUpdate& update) { record_plan(update); });
    give_goal(config.sim.scenario.goal, 1);  // the scenario's goal at the start, as sim_node publishes it
  }

  RunResult run(const std::function<void(double, const std::string&, double)>& progress) {
    const core::Stopwatch wall;
    double next_progress_s = 0.0;
    while (simulation_.time_s() <= config_.timeout_s) {
      const double t = simulation_.time_s();
      while (const auto due = goal_changes_.next_due(t)) give_goal(due->change.goal, due->goal_id);
      const core::HullState x = sense(t);
      act(x, t);
      if (progress && t >= next_progress_s) {
        progress(t, usv::to_string(out_.state), out_.distance_to_go_m);
        next_progress_s = t + 1.0;
      }
      if (out_.state == usv::MissionState::kArrived && goal_changes_.remaining() == 0) {
        result_.arrived = true;
        break;
      }
      simulation_.advance(config_.sim.lockstep_period_s);
    }
    result_.final_state = usv::to_string(out_.state);
    result_.sim_time_s = simulation_.time_s();
    result_.log = record_.log();
    result_.wall_time_s = wall.elapsed_s();
    return result_;
  }

 private:
  void give_goal(const sim::ScenarioGoal& goal, std::uint32_t goal_id) {
    msg::MissionGoal g;  // what sim_node publishes for the operator, with the scenario's area
    sim::fill_mission_goal(goal, goal_id, g);
    sim::fill_operating_area(config_.sim.scenario.world.area, g);
    // The map covers the goal's area, as usv_node makes it.
    const auto& a = g.area_m();
    const usv::OperatingArea area{a[0], a[1], a[2], a[3]};
    if (!usv::same_area(area, planning_->area())) planning_->set_area(area);
    mission_.set_goal({goal_id, usv::plan_goal_of(g), g.cruise_speed_mps(), false});
  }

  // The trajectories as usv_node publishes them (the tracked ones, initial
  // and optimised), and the UAV's corridor: the newest of them.
  void record_plan(const usv::PlanUpdate& update) {
    if (!update.result.ok()) {
      spdlog::warn("t {:.1f} s: plan {} ({}) failed: {} - {}", simulation_.time_s(), update.plan_id, update.trigger,
                   usv::to_string(update.result.status), update.result.reason);
    }
    for (const msg::Trajectory& plan_msg : plan_messages_.of(update)) {
      if (plan_msg.points().empty()) continue;  // not optimised: no trajectory of its own
      corridor_.clear();
      for (const auto& q : plan_msg.points()) corridor_.emplace_back(q.x_m(), q.y_m());
      record_.plan(report::plan_record_of(plan_msg, update.start_time_s));
    }
  }

  // The simulator's sensors at time t, through the messages the nodes
  // exchange, into the record and the USV's map; returns the vessel state
  // usv_node would receive.
  core::HullState sense(double t) {
    sim::fill_vessel_state(simulation_.true_state(), simulation_.hull(), state_msg_);
    record_.vessel({t, state_msg_.x_m(), state_msg_.y_m(), state_msg_.psi_rad(), state_msg_.u_mps(), state_msg_.v_mps(),
                    state_msg_.r_radps(), state_msg_.energy_j()});
    const Eigen::Vector3d& uav_at = simulation_.uav().position_ned_m();
    record_.uav({t, uav_at.x(), uav_at.y(), uav_at.z()});
    result_.collided = result_.collided || simulation_.collided(config_.usv.planning.planner.footprint.half_width_m);
    sim::fill_vessel_state(simulation_.estimated_state(), simulation_.hull(), state_msg_);
    core::HullState x;
    x << state_msg_.x_m(), state_msg_.y_m(), state_msg_.psi_rad(), state_msg_.u_mps(), state_msg_.v_mps(),
        state_msg_.r_radps();
    planning_->update_vessel({x(0), x(1), x(2)}, x(3));
    if (scan_due_.due(t)) {
      sim::fill_range_scan(simulation_.scan(), scan_msg_);
      scan_msg_.header().stamp_ns(stamp_ns(t));
      planning_->add_scan(usv::scan_input_of(scan_msg_));
    }
    bool frame = camera_due_.due(t);
    if (frame) add_camera_cloud(t);
    if (truth_due_.due(t)) {
      add_truth_cloud(t);
      frame = true;
    }
    planning_->step();
    record_tracks(t, frame);
    return x;
  }

  // usv_node's tracks when the tracker took a frame (what it would publish),
  // and the simulator's truth at each sensor frame.
  void record_tracks(double t, bool frame) {
    const usv::TrackSnapshot snapshot = planning_->tracks();
    if (snapshot.version != tracks_version_) {
      tracks_version_ = snapshot.version;
      for (const auto& k : snapshot.tracks) {
        record_.track({snapshot.t_s, static_cast<std::uint32_t>(k.id), k.confirmed, k.moving, k.position_m.x(),
                       k.position_m.y(), k.velocity_mps.x(), k.velocity_mps.y(), k.length_m, k.width_m, k.existence});
      }
    }
    if (!frame) return;
    sim::fill_true_tracks(config_.sim.scenario.world, simulation_.snapshot(), true_tracks_msg_);
    for (const auto& k : true_tracks_msg_.tracks()) {
      record_.true_track({t, k.track_id(), true, k.moving(), k.x_m(), k.y_m(), k.vx_mps(), k.vy_mps(), k.length_m(),
                          k.width_m(), 1.0});
    }
  }

  // uav_node's perception on the simulator's camera frame.
  void add_camera_cloud(double t) {
    const sim::RenderedFrame image = simulation_.render_camera(frame_index_++);
    sim::fill_camera_frame(image, simulation_.camera_config(), simulation_.T_world_camera(), true, frame_msg_);
    frame_msg_.header().stamp_ns(stamp_ns(t));
    uav::Frame frame;
    if (const auto refused = uav::frame_from_message(frame_msg_, frame)) {
      throw std::runtime_error("the simulator's camera frame was refused: " + *refused);
    }
    uav::fill_cloud(perception_->process(frame), config_.uav.perception.pipeline.voxel_m, cloud_msg_);
    cloud_msg_.source(msg::OBSTACLE_SOURCE_UAV_CAMERA);
    add_cloud(t);
    ++result_.frames;
  }

  // The simulator's ground-truth cloud of what the camera sees.
  void add_truth_cloud(double t) {
    const Eigen::Isometry3d pose = simulation_.T_world_camera();
    const auto region =
        sim::camera_footprint(simulation_.camera_config().intrinsics, pose, simulation_.camera_config().max_range_m);
    const auto truth = sim::oracle_cloud(simulation_.snapshot(), region, config_.sim.ground_truth_spacing_m);
    sim::fill_oracle_cloud(truth, pose.translation(), config_.sim.ground_truth_spacing_m, cloud_msg_);
    add_cloud(t);
  }

  // The UAV's obstacle cloud, stamped with the frame's time, into the map and the record.
  void add_cloud(double t) {
    cloud_msg_.header().stamp_ns(stamp_ns(t));
    planning_->add_cloud(usv::cloud_input_of(cloud_msg_, config_.usv.planning.map.min_point_height_m));
    const auto& p = cloud_msg_.points_xyz_m();
    for (std::size_t i = 0; i + 2 < p.size(); i += 3) record_.mapped(t, p[i], p[i + 1]);
  }

  // usv_node's answer to the state `x` at time t, and uav_node's.
  void act(const core::HullState& x, double t) {
    out_ = mission_.step(x, t, t);
    record_.state(t, config_.usv.basics.node_name, usv::to_string(out_.state));
    record_.command({t, out_.tau[0], out_.tau[1], out_.control_time_s, out_.plan_id});
    simulation_.command_thrust(out_.tau, std::min(config_.usv.command_valid_for_s, config_.sim.command_watchdog_s));
    static const std::vector<Eigen::Vector2d> kNoPlan;
    const uav::UavTarget target =
        uav::guidance_target(config_.uav.guidance, config_.uav.follow_plan ? corridor_ : kNoPlan,
                             Eigen::Vector2d(x(0), x(1)), x(2), x(3), x(4));
    simulation_.command_uav({target.position_ned_m, target.velocity_ff_ned_mps, target.yaw_rad});
  }

  const RunnerConfig& config_;
  const core::OtterModel plant_model_;
  sim::Simulation simulation_;
  const core::OtterModel usv_model_;
  std::unique_ptr<usv::PlanningWorker> planning_;
  usv::MissionController mission_;
  std::unique_ptr<uav::PerceptionPipeline> perception_;
  sim::GoalChangeSchedule goal_changes_;
  core::Schedule camera_due_, truth_due_, scan_due_;
  usv::PlanMessages plan_messages_;
  std::vector<Eigen::Vector2d> corridor_;
  report::MissionLogBuilder record_;
  RunResult result_;
  usv::ControlStep out_;
  msg::VesselState state_msg_;
  msg::RangeScan scan_msg_;
  msg::ObstacleTracks true_tracks_msg_;
  std::uint64_t tracks_version_ = 0;
  msg::CameraFrame frame_msg_;
  msg::ObstacleCloud cloud_msg_;
  std::uint64_t frame_index_ = 0;
};

}  // namespace

RunResult run_mission(const RunnerConfig& config,
                      const std::function<void(double, const std::string&, double)>& progress) {
  return MissionRun(config).run(progress);
}

}  // namespace tandem::runner
