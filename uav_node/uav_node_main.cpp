// uav_node: the flying sensor. Follows the USV from above (guidance, on the
// main loop) and turns its downward camera into obstacle point sets
// (perception, on a thread of its own: segmentation, image expansion,
// clusters, pixels to world), published as ObstacleCloud.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "shared/core/clock.hpp"
#include "shared/core/latest_sample.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_runtime.hpp"
#include "shared/dds/mission_clock.hpp"
#include "shared/dds/node_status.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/uav_node_config.hpp"

namespace tandem {
namespace {

using Steady = std::chrono::steady_clock;

// The perception loop's counters, read by the main loop for NodeStatus.
struct PerceptionStats {
  std::mutex mutex;
  std::uint64_t frames = 0;  // processed, one ObstacleCloud each
  double total_ms = 0.0;    // summed over frames
  double segment_ms = 0.0;
  std::map<std::string, std::uint64_t> rejected;  // by reason
};

int run(const uav::UavNodeConfig& config, double run_for_s) {
  const bool sim_time = config.basics.time_source == "sim";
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
  dds::Writer<msg::UavSetpoint> setpoint_writer(participant, dds::topics::kUavSetpoint);

  core::LatestSample<msg::VesselState> vessel;
  dds::Reader<msg::VesselState> vessel_reader(
      participant, dds::topics::kVesselState,
      [&](const msg::VesselState& s, const eprosima::fastdds::dds::SampleInfo&) {
        if (s.header().vehicle_id() == config.usv_id) vessel.put(s, s.header().stamp_ns());
      });
  // The UAV's own pose, for camera sources that do not carry one (video).
  core::LatestSample<Eigen::Isometry3d> uav_pose;
  dds::Reader<msg::UavState> uav_reader(
      participant, dds::topics::kUavState, [&](const msg::UavState& s, const eprosima::fastdds::dds::SampleInfo&) {
        if (s.header().vehicle_id() != vehicle) return;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::Quaterniond(s.q_world_body()[0], s.q_world_body()[1], s.q_world_body()[2],
                                        s.q_world_body()[3]).normalized().toRotationMatrix();
        T.translation() = Eigen::Vector3d(s.position_m()[0], s.position_m()[1], s.position_m()[2]);
        uav_pose.put(T, s.header().stamp_ns());
      });

  // Perception: its own thread, newest frame first (frames that arrive while
  // one is processed are skipped), one ObstacleCloud per frame.
  const uav::PerceptionNodeConfig& pc = config.perception;
  std::unique_ptr<uav::CameraSource> source;
  uav::DdsCameraSource* dds_source = nullptr;
  std::unique_ptr<uav::PerceptionPipeline> pipeline;
  if (pc.enabled) {
    pipeline = std::make_unique<uav::PerceptionPipeline>(pc.pipeline);
    if (pc.source == "dds") {
      auto s = std::make_unique<uav::DdsCameraSource>(participant, vehicle);
      dds_source = s.get();
      source = std::move(s);
    } else if (pc.source == "video") {
      source = std::make_unique<uav::VideoSource>(
          pc.video_uri, uav::load_camera_calibration(pc.calibration),
          [&uav_pose](std::int64_t) -> std::optional<Eigen::Isometry3d> {
            return uav_pose.take_newest(std::chrono::seconds(1)).value;
          });
    } else {
      source = std::make_unique<uav::FolderSource>(pc.folder, uav::load_camera_calibration(pc.calibration));
    }
    spdlog::info("perception: {} from {}", pipeline->segmenter_note(), source->describe());
  }
  dds::Writer<msg::ObstacleCloud> cloud_writer(participant, dds::topics::kObstacles);
  PerceptionStats pstats;
  std::atomic<bool> stop_perception{false};  // the main loop ended (a stop request or --run-for)
  std::thread perception_thread;
  if (pipeline) {
    perception_thread = std::thread([&] {
      msg::ObstacleCloud cloud;
      while (!core::Shutdown::requested() && !stop_perception) {
        std::optional<uav::Frame> frame = source->next(std::chrono::milliseconds(200));
        if (!frame) {
          if (source->finished()) {
            spdlog::info("perception: {} has no more frames", source->describe());
            break;
          }
          continue;
        }
        try {
          const uav::PerceptionResult r = pipeline->process(*frame);
          uav::fill_cloud(r, pc.pipeline.voxel_m, cloud);
          dds::stamp(cloud, clock, "world", vehicle);
          cloud.header().stamp_ns(static_cast<std::uint64_t>(frame->stamp_ns));  // the image's time
          cloud_writer.write(cloud);
          std::lock_guard<std::mutex> lock(pstats.mutex);
          ++pstats.frames;
          pstats.total_ms += r.total_ms;
          pstats.segment_ms += r.segment_ms;
        } catch (const std::invalid_argument& e) {
          std::lock_guard<std::mutex> lock(pstats.mutex);
          ++pstats.rejected[e.what()];
        }
      }
    });
  }

  // The USV's newest plan (its optimised trajectory when there is one): the
  // corridor the camera should cover.
  std::atomic<std::uint64_t> plans_rx{0};
  std::mutex plan_mutex;
  std::vector<Eigen::Vector2d> plan_xy;
  std::uint32_t plan_id = 0;
  bool plan_optimised = false;
  dds::Reader<msg::Trajectory> plan_reader(
      participant, dds::topics::kPlan, [&](const msg::Trajectory& t, const eprosima::fastdds::dds::SampleInfo&) {
        ++plans_rx;
        if (t.header().vehicle_id() != config.usv_id || t.points().size() < 2) return;
        const bool optimised = t.kind() == msg::TRAJECTORY_KIND_OPTIMISED;
        std::lock_guard<std::mutex> lock(plan_mutex);
        if (t.plan_id() < plan_id || (t.plan_id() == plan_id && plan_optimised && !optimised)) return;
        plan_id = t.plan_id();
        plan_optimised = optimised;
        plan_xy.clear();
        for (const auto& p : t.points()) plan_xy.emplace_back(p.x_m(), p.y_m());
      });

  heartbeat.set_state("waiting_for_vessel");
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(config.guidance_period_s));
  const auto start = Steady::now();
  auto next_tick = start;
  auto next_heartbeat = start;
  std::string last_state;
  msg::UavSetpoint setpoint;
  uav::UavTarget target{};
  while (!core::Shutdown::requested()) {
    // On simulated time: one setpoint per new vessel state.
    const auto taken = sim_time ? vessel.take_next(period)
                                : vessel.take_newest(std::chrono::duration<double>(config.state_timeout_s));
    const std::optional<msg::VesselState>& s = taken.value;
    const bool fresh = taken.fresh;
    if (sim_time && !fresh && s) {
      if (run_for_s > 0.0 && Steady::now() - start >= std::chrono::duration<double>(run_for_s)) break;
      continue;
    }
    const std::string state = fresh ? "following_vessel" : (s ? "vessel_lost" : "waiting_for_vessel");
    if (state != last_state) {
      spdlog::info("state: {}", state);
      heartbeat.set_state(state, state == "vessel_lost" ? msg::HEALTH_WARN : msg::HEALTH_OK);
      last_state = state;
    }
    if (fresh) {
      const double c = std::cos(s->psi_rad()), sn = std::sin(s->psi_rad());
      const Eigen::Vector2d velocity(s->u_mps() * c - s->v_mps() * sn,
                                     s->u_mps() * sn + s->v_mps() * c);
      std::vector<Eigen::Vector2d> corridor;
      if (config.follow_plan) {
        std::lock_guard<std::mutex> lock(plan_mutex);
        corridor = plan_xy;
      }
      target = corridor.size() >= 2
                   ? uav::corridor_target(config.guidance, corridor, Eigen::Vector2d(s->x_m(), s->y_m()), velocity)
                   : uav::overhead_target(config.guidance, Eigen::Vector2d(s->x_m(), s->y_m()), s->psi_rad(),
                                          velocity);
      dds::stamp(setpoint, clock, "world", vehicle);
      for (int i = 0; i < 3; ++i) {
        setpoint.position_m()[i] = target.position_ned_m[i];
        setpoint.velocity_ff_mps()[i] = target.velocity_ff_ned_mps[i];
      }
      setpoint.yaw_rad(target.yaw_rad);
      setpoint_writer.write(setpoint);
    }

    const auto now = Steady::now();
    if (now >= next_heartbeat) {
      heartbeat.set_value("vessel_states_rx", static_cast<double>(vessel.count()));
      heartbeat.set_value("setpoints_tx", setpoint_writer.written());
      heartbeat.set_value("plans_rx", static_cast<double>(plans_rx.load()));
      if (pipeline) {
        std::lock_guard<std::mutex> lock(pstats.mutex);
        std::uint64_t rejected = 0;
        for (const auto& [reason, n] : pstats.rejected) rejected += n;
        if (dds_source != nullptr) {
          rejected += dds_source->rejected();
          heartbeat.set_value("camera_frames_rx", static_cast<double>(dds_source->received()));
        }
        heartbeat.set_value("frames_processed", static_cast<double>(pstats.frames));
        heartbeat.set_value("frames_rejected", static_cast<double>(rejected));
        heartbeat.set_value("clouds_tx", cloud_writer.written());
        if (pstats.frames > 0) {
          heartbeat.set_value("perception_mean_ms", pstats.total_ms / static_cast<double>(pstats.frames));
          heartbeat.set_value("segmentation_mean_ms", pstats.segment_ms / static_cast<double>(pstats.frames));
        }
      }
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

  stop_perception = true;
  if (perception_thread.joinable()) perception_thread.join();
  std::string seen;
  for (const auto& p : peers.alive_peers()) seen += (seen.empty() ? "" : ", ") + p;
  std::string perception_words = "perception off";
  if (pipeline) {
    std::map<std::string, std::uint64_t> rejected = pstats.rejected;
    if (dds_source != nullptr) {
      for (const auto& [reason, n] : dds_source->rejections()) rejected[reason] += n;
    }
    std::string reasons;
    for (const auto& [reason, n] : rejected) reasons += fmt::format("{}{} x {}", reasons.empty() ? "" : "; ", n, reason);
    perception_words = fmt::format(
        "perception ({}): {} frames, {} ObstacleCloud, mean {:.1f} ms per frame; rejected: {}",
        pipeline->segmenter().name(), pstats.frames, static_cast<std::uint64_t>(cloud_writer.written()),
        pstats.frames > 0 ? pstats.total_ms / static_cast<double>(pstats.frames) : 0.0,
        reasons.empty() ? "none" : reasons);
  }
  spdlog::info("summary: final state {}; received {} VesselState, sent {} UavSetpoint "
               "(last at ({:.1f}, {:.1f}, {:.1f}) m NED); {}; peers: {}",
               last_state, vessel.count(), setpoint_writer.written(), target.position_ned_m.x(),
               target.position_ned_m.y(), target.position_ned_m.z(), perception_words,
               seen.empty() ? "none" : seen);
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"uav_node: the UAV as the USV's flying sensor, over DDS"};
  tandem::dds::CommandLine cli;
  tandem::dds::add_common_options(app, cli, "config/uav_node.yaml");
  CLI11_PARSE(app, argc, argv);
  return tandem::dds::run_guarded("uav_node", [&] {
    auto config = tandem::uav::load_uav_node_config(cli.config_path);
    tandem::dds::apply_command_line(cli, config.basics);
    tandem::dds::setup_logging(config.basics.node_name, cli.log_level);
    tandem::core::Shutdown::install();
    return tandem::run(config, cli.run_for_s);
  });
}
