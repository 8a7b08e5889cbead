// UavNode: the flying sensor, as a DDS node.
//
// It follows the USV from above: on the main loop (run()), each vessel state
// becomes a UavSetpoint over the USV's plan ahead of it (or ahead along its
// heading when there is no plan). It also turns its downward camera into
// obstacle point sets: perception runs on a thread of its own (segmentation,
// image expansion, clusters, pixels to world), newest frame first, and
// publishes one ObstacleCloud per frame. The algorithms are middleware-free
// (overhead_guidance, perception/); this class holds the subscriptions and
// publications around them, its counters go out on NodeStatus, and run()
// ends with one summary line.
#pragma once

#include <Eigen/Geometry>

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "shared/core/clock.hpp"
#include "shared/core/latest_sample.hpp"
#include "shared/core/schedule.hpp"
#include "shared/dds/mission_clock.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/topics.hpp"
#include "shared/dds/writer.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/uav_node_config.hpp"

namespace tandem::uav {

class UavNode {
 public:
  // Joins the DDS domain: readers, writers and the camera source (perception
  // starts with run()).
  explicit UavNode(const UavNodeConfig& config);
  // Stops and joins the perception thread if run() did not.
  ~UavNode();
  UavNode(const UavNode&) = delete;
  UavNode& operator=(const UavNode&) = delete;

  // The main loop, until SIGINT / SIGTERM or `run_for_s` (0: no limit);
  // logs the summary and returns the exit code.
  int run(double run_for_s);

 private:
  // The perception thread's counters, read by the main loop for NodeStatus.
  struct PerceptionStats {
    std::mutex mutex;
    std::uint64_t frames = 0;  // processed, one ObstacleCloud each
    double total_ms = 0.0;     // summed over frames
    double segment_ms = 0.0;
    std::map<std::string, std::uint64_t> rejected;  // by reason
  };
  using VesselSample = core::LatestSample<msg::VesselState>::Taken;

  // Listener threads.
  void on_vessel_state(const msg::VesselState& state);
  void on_uav_state(const msg::UavState& state);
  void on_plan(const msg::Trajectory& plan);

  // Perception (its own thread).
  std::unique_ptr<CameraSource> make_camera_source();
  void start_perception();
  void stop_perception();
  void perception_loop();
  void on_camera_frame(const Frame& frame);
  void publish_cloud(const PerceptionResult& result, std::int64_t image_stamp_ns);

  // The main loop.
  VesselSample take_vessel_state();
  void guidance_tick(const VesselSample& vessel);
  void set_state(const std::string& state);
  UavTarget guidance_target(const msg::VesselState& vessel) const;
  void publish_setpoint(const UavTarget& target);
  void publish_heartbeat(core::SteadyClock::time_point now);
  void set_perception_values();
  std::string perception_summary();
  void log_summary();

  const UavNodeConfig config_;
  const bool sim_time_;  // time_source "sim": one setpoint per new vessel state

  dds::Participant participant_;
  const core::SystemClock wall_clock_{};
  std::unique_ptr<dds::MissionClock> mission_clock_;  // only on simulated time
  const core::Clock& clock_;                          // one of the two above
  dds::Heartbeat heartbeat_;
  dds::PeerMonitor peers_;
  dds::Writer<msg::UavSetpoint> setpoint_writer_;

  core::LatestSample<msg::VesselState> vessel_;  // the served USV's newest state
  dds::Reader<msg::VesselState> vessel_reader_;
  // The UAV's own pose, for camera sources that do not carry one (video).
  core::LatestSample<Eigen::Isometry3d> uav_pose_;
  dds::Reader<msg::UavState> uav_reader_;

  // Perception: all null when it is off.
  std::unique_ptr<PerceptionPipeline> pipeline_;
  std::unique_ptr<CameraSource> source_;
  DdsCameraSource* dds_source_;  // source_ when it reads CameraFrame, else null
  dds::Writer<msg::ObstacleCloud> cloud_writer_;
  msg::ObstacleCloud cloud_;  // reused by the perception thread
  PerceptionStats perception_stats_;
  std::atomic<bool> stop_perception_{false};  // the main loop ended (a stop request or --run-for)
  std::thread perception_thread_;

  // The USV's newest plan (its optimised trajectory when there is one): the
  // corridor the camera should cover.
  std::atomic<std::uint64_t> plans_rx_{0};
  mutable std::mutex plan_mutex_;
  std::vector<Eigen::Vector2d> plan_xy_m_;
  std::uint32_t plan_id_ = 0;
  std::uint64_t plan_stamp_ns_ = 0;  // the guiding plan's start
  bool plan_optimised_ = false;
  dds::Reader<msg::Trajectory> plan_reader_;

  // The main loop's state.
  std::string last_state_;
  core::SteadyClock::time_point next_heartbeat_;
  msg::UavSetpoint setpoint_;
  UavTarget target_{};  // the last one sent
};

}  // namespace tandem::uav
