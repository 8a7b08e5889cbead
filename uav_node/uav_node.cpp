#include "uav_node/uav_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "shared/core/shutdown.hpp"
#include "shared/dds/node_runtime.hpp"

namespace tandem::uav {

using SampleInfo = eprosima::fastdds::dds::SampleInfo;

UavNode::UavNode(const UavNodeConfig& config)
    : config_(config),
      sim_time_(config.basics.time_source == dds::TimeSource::kSim),
      participant_(config.basics.node_name, config.basics.dds),
      mission_clock_(sim_time_ ? std::make_unique<dds::MissionClock>(participant_) : nullptr),
      clock_(mission_clock_ ? static_cast<const core::Clock&>(*mission_clock_) : wall_clock_),
      heartbeat_(participant_, config.basics.node_name, config.basics.vehicle_id, clock_),
      peers_(participant_, config.basics.node_name,
             [](const std::string& name, bool up) { spdlog::info("peer {} {}", name, up ? "up" : "lost"); }),
      setpoint_writer_(participant_, dds::topics::kUavSetpoint),
      vessel_reader_(participant_, dds::topics::kVesselState,
                     [this](const msg::VesselState& s, const SampleInfo&) { on_vessel_state(s); }),
      uav_reader_(participant_, dds::topics::kUavState,
                  [this](const msg::UavState& s, const SampleInfo&) { on_uav_state(s); }),
      pipeline_(config.perception.enabled ? std::make_unique<PerceptionPipeline>(config.perception.pipeline) : nullptr),
      source_(make_camera_source()),
      dds_source_(dynamic_cast<DdsCameraSource*>(source_.get())),
      cloud_writer_(participant_, dds::topics::kObstacles),
      plan_reader_(participant_, dds::topics::kPlan,
                   [this](const msg::Trajectory& t, const SampleInfo&) { on_plan(t); }) {
  heartbeat_.set_state("waiting_for_vessel");
}

UavNode::~UavNode() { stop_perception(); }

// ---- Listener threads -------------------------------------------------------

void UavNode::on_vessel_state(const msg::VesselState& state) {
  if (state.header().vehicle_id() == config_.usv_id) vessel_.put(state, state.header().stamp_ns());
}

void UavNode::on_uav_state(const msg::UavState& state) {
  if (state.header().vehicle_id() != config_.basics.vehicle_id) return;
  const auto& q = state.q_world_body();
  const auto& p = state.position_m();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  uav_pose_.put(pose, state.header().stamp_ns());
}

// Keeps the newest plan of the served USV; an optimised plan is not replaced
// by the initial one of the same id.
void UavNode::on_plan(const msg::Trajectory& plan) {
  ++plans_rx_;
  // No points: a plan not optimised, or a cancel; the last route stays the guide.
  if (plan.header().vehicle_id() != config_.usv_id || plan.points().size() < 2) return;
  const bool optimised = plan.kind() == msg::TRAJECTORY_KIND_OPTIMISED;
  std::lock_guard<std::mutex> lock(plan_mutex_);
  // Newer plans start later (ids restart with a usv_node that keeps no state
  // file); of one plan, the optimised trajectory replaces the initial one.
  const std::uint64_t stamp_ns = plan.header().stamp_ns();
  if (stamp_ns < plan_stamp_ns_) return;
  if (plan.plan_id() == plan_id_ && stamp_ns == plan_stamp_ns_ && plan_optimised_ && !optimised) return;
  plan_stamp_ns_ = stamp_ns;
  plan_id_ = plan.plan_id();
  plan_optimised_ = optimised;
  plan_xy_m_.clear();
  for (const auto& point : plan.points()) plan_xy_m_.emplace_back(point.x_m(), point.y_m());
}

// ---- Perception -------------------------------------------------------------

// The configured camera source (null when perception is off): CameraFrame
// over DDS, a video, or a folder of images.
std::unique_ptr<CameraSource> UavNode::make_camera_source() {
  const PerceptionNodeConfig& pc = config_.perception;
  if (!pc.enabled) return nullptr;
  std::unique_ptr<CameraSource> source;
  if (pc.source == "dds") {
    source = std::make_unique<DdsCameraSource>(participant_, config_.basics.vehicle_id);
  } else if (pc.source == "video") {
    source = std::make_unique<VideoSource>(pc.video_uri, load_camera_calibration(pc.calibration),
                                           [this](std::int64_t) -> std::optional<Eigen::Isometry3d> {
                                             return uav_pose_.take_newest(std::chrono::seconds(1)).value;
                                           });
  } else {
    source = std::make_unique<FolderSource>(pc.folder, load_camera_calibration(pc.calibration));
  }
  spdlog::info("perception: {} from {}", pipeline_->segmenter_note(), source->describe());
  return source;
}

void UavNode::start_perception() {
  if (pipeline_) perception_thread_ = std::thread([this] { perception_loop(); });
}

void UavNode::stop_perception() {
  stop_perception_ = true;
  if (perception_thread_.joinable()) perception_thread_.join();
}

// Newest frame first: frames that arrive while one is processed are skipped.
void UavNode::perception_loop() {
  while (!core::Shutdown::requested() && !stop_perception_) {
    const std::optional<Frame> frame = source_->next(std::chrono::milliseconds(200));
    if (frame) {
      on_camera_frame(*frame);
    } else if (source_->finished()) {
      spdlog::info("perception: {} has no more frames", source_->describe());
      break;
    }
  }
}

// One ObstacleCloud per frame; a frame the pipeline refuses is counted by reason.
void UavNode::on_camera_frame(const Frame& frame) {
  try {
    const PerceptionResult result = pipeline_->process(frame);
    publish_cloud(result, frame.stamp_ns);
    std::lock_guard<std::mutex> lock(perception_stats_.mutex);
    ++perception_stats_.frames;
    perception_stats_.total_ms += result.total_ms;
    perception_stats_.segment_ms += result.segment_ms;
  } catch (const std::invalid_argument& e) {
    std::lock_guard<std::mutex> lock(perception_stats_.mutex);
    ++perception_stats_.rejected[e.what()];
  }
}

void UavNode::publish_cloud(const PerceptionResult& result, std::int64_t image_stamp_ns) {
  fill_cloud(result, config_.perception.pipeline.voxel_m, cloud_);
  dds::stamp(cloud_, clock_, "world", config_.basics.vehicle_id);
  cloud_.header().stamp_ns(static_cast<std::uint64_t>(image_stamp_ns));  // the image's time
  cloud_writer_.write(cloud_);
}

// ---- The main loop ----------------------------------------------------------

int UavNode::run(double run_for_s) {
  start_perception();
  const core::Deadline deadline(run_for_s);
  core::Ticker ticker(config_.guidance_period_s);
  next_heartbeat_ = core::SteadyClock::now();
  while (!core::Shutdown::requested()) {
    const VesselSample vessel = take_vessel_state();
    if (sim_time_ && !vessel.fresh && vessel.value) {  // lockstep: no new state yet
      if (deadline.passed()) break;
      continue;
    }
    guidance_tick(vessel);
    const auto now = core::SteadyClock::now();
    if (now >= next_heartbeat_) publish_heartbeat(now);
    if (deadline.passed()) break;
    if (!sim_time_ && !ticker.wait()) break;
  }
  stop_perception();
  log_summary();
  return dds::kExitOk;
}

// On simulated time: waits for the next vessel state (one setpoint each). On
// wall time: the newest, fresh while younger than state_timeout_s.
UavNode::VesselSample UavNode::take_vessel_state() {
  if (sim_time_) return vessel_.take_next(core::steady_seconds(config_.guidance_period_s));
  return vessel_.take_newest(std::chrono::duration<double>(config_.state_timeout_s));
}

// A setpoint for each fresh vessel state; none (the UAV holds) without one.
void UavNode::guidance_tick(const VesselSample& vessel) {
  set_state(vessel.fresh ? "following_vessel" : (vessel.value ? "vessel_lost" : "waiting_for_vessel"));
  if (!vessel.fresh) return;
  target_ = guidance_target(*vessel.value);
  publish_setpoint(target_);
}

void UavNode::set_state(const std::string& state) {
  if (state == last_state_) return;
  spdlog::info("state: {}", state);
  heartbeat_.set_state(state, state == "vessel_lost" ? msg::HEALTH_WARN : msg::HEALTH_OK);
  last_state_ = state;
}

// Over the USV's plan when following it and there is one, else ahead along
// the USV's heading.
UavTarget UavNode::guidance_target(const msg::VesselState& vessel) const {
  std::vector<Eigen::Vector2d> corridor_xy_m;
  if (config_.follow_plan) {
    std::lock_guard<std::mutex> lock(plan_mutex_);
    corridor_xy_m = plan_xy_m_;
  }
  return uav::guidance_target(config_.guidance, corridor_xy_m, Eigen::Vector2d(vessel.x_m(), vessel.y_m()),
                              vessel.psi_rad(), vessel.u_mps(), vessel.v_mps());
}

void UavNode::publish_setpoint(const UavTarget& target) {
  dds::stamp(setpoint_, clock_, "world", config_.basics.vehicle_id);
  for (int i = 0; i < 3; ++i) {
    setpoint_.position_m()[i] = target.position_ned_m[i];
    setpoint_.velocity_ff_mps()[i] = target.velocity_ff_ned_mps[i];
  }
  setpoint_.yaw_rad(target.yaw_rad);
  setpoint_writer_.write(setpoint_);
}

void UavNode::publish_heartbeat(core::SteadyClock::time_point now) {
  heartbeat_.set_value("vessel_states_rx", static_cast<double>(vessel_.count()));
  heartbeat_.set_value("setpoints_tx", setpoint_writer_.written());
  heartbeat_.set_value("plans_rx", static_cast<double>(plans_rx_.load()));
  if (pipeline_) set_perception_values();
  heartbeat_.publish();
  next_heartbeat_ = now + core::steady_seconds(config_.basics.heartbeat_period_s);
}

// The perception's NodeStatus values: frames in, processed and refused (by
// the pipeline and by the camera source), clouds out, mean times.
void UavNode::set_perception_values() {
  std::lock_guard<std::mutex> lock(perception_stats_.mutex);
  const PerceptionStats& stats = perception_stats_;
  std::uint64_t rejected = 0;
  for (const auto& [reason, n] : stats.rejected) rejected += n;
  if (dds_source_ != nullptr) {
    rejected += dds_source_->rejected();
    heartbeat_.set_value("camera_frames_rx", static_cast<double>(dds_source_->received()));
  }
  heartbeat_.set_value("frames_processed", static_cast<double>(stats.frames));
  heartbeat_.set_value("frames_rejected", static_cast<double>(rejected));
  heartbeat_.set_value("clouds_tx", cloud_writer_.written());
  if (stats.frames > 0) {
    heartbeat_.set_value("perception_mean_ms", stats.total_ms / static_cast<double>(stats.frames));
    heartbeat_.set_value("segmentation_mean_ms", stats.segment_ms / static_cast<double>(stats.frames));
  }
}

// The summary's perception part, once the perception thread has ended.
std::string UavNode::perception_summary() {
  if (!pipeline_) return "perception off";
  std::lock_guard<std::mutex> lock(perception_stats_.mutex);
  const PerceptionStats& stats = perception_stats_;
  std::map<std::string, std::uint64_t> rejected = stats.rejected;
  if (dds_source_ != nullptr) {
    for (const auto& [reason, n] : dds_source_->rejections()) rejected[reason] += n;
  }
  std::string reasons;
  for (const auto& [reason, n] : rejected) reasons += fmt::format("{}{} x {}", reasons.empty() ? "" : "; ", n, reason);
  return fmt::format("perception ({}): {} frames, {} ObstacleCloud, mean {:.1f} ms per frame; rejected: {}",
                     pipeline_->segmenter().name(), stats.frames, static_cast<std::uint64_t>(cloud_writer_.written()),
                     stats.frames > 0 ? stats.total_ms / static_cast<double>(stats.frames) : 0.0,
                     reasons.empty() ? "none" : reasons);
}

void UavNode::log_summary() {
  spdlog::info(
      "summary: final state {}; received {} VesselState, sent {} UavSetpoint "
      "(last at ({:.1f}, {:.1f}, {:.1f}) m NED); {}; peers: {}",
      last_state_, vessel_.count(), setpoint_writer_.written(), target_.position_ned_m.x(), target_.position_ned_m.y(),
      target_.position_ned_m.z(), perception_summary(), peers_.alive_summary());
}

}  // namespace tandem::uav
