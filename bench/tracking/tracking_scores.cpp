// The tracker's scores on the scenario runs of tests/tracking/tracking_harness.hpp
// (oracle clouds at 2 Hz under the UAV's footprint): mean GOSPA (c = 5 m,
// p = 2) and its parts, position and velocity RMSE over GOSPA's pairs,
// identity switches, time from first sight to confirmation, false tracks
// per minute, and the time from a vessel's first sight to its track's moving
// flag (with the objects that never moved but got a moving track); each
// scene without and with its 10 s dropout, for the IMM and the CV filter.
// Then, per object, the time to confirmation and to the moving flag.
//
//   build/bench/tracking/tracking_scores [--shift M] [--scans] [--network] [--model imm|cv|both]
//     --shift M   every cloud shifted by a random offset of M metres per axis
//                 (the UAV attitude's projection error; 0: the exact oracle)
//     --scans     also the USV's range scans at 10 Hz
//     --network   the clouds of uav_node's perception (config/uav_node.yaml:
//                 the trained network, its post-processing and projection)
//                 on the simulator's rendering of each frame (config/sim_node.yaml's
//                 camera), instead of the oracle's; the truth is still the oracle's
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/camera_renderer.hpp"
#include "sim/sim_messages.hpp"
#include "tests/tracking/tracking_harness.hpp"
#include "tools/mission_runner.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/perception/perception_pipeline.hpp"

namespace th = tandem::tracking::harness;
using tandem::tracking::MotionModel;
using tandem::tracking::TrackerConfig;

namespace {

// uav_node's perception on the simulator's camera, as the in-process
// mission runner runs it: render, the CameraFrame message, the network,
// the projection, the cloud usv_node takes (points lower than its
// min_point_height_m dropped).
class NetworkCamera {
 public:
  NetworkCamera()
      : config_(tandem::runner::load_runner_config(std::string(TANDEM_SOURCE_DIR) + "/config")),
        renderer_(config_.sim.simulation.camera.renderer, 7),
        perception_(config_.uav.perception.pipeline) {}

  tandem::tracking::Cloud operator()(const tandem::sim::World& world, const tandem::sim::WorldSnapshot& snapshot,
                                     const Eigen::Isometry3d& T_world_camera, double t_s) {
    const tandem::sim::RenderedFrame image = renderer_.render(world, snapshot, T_world_camera, t_s, frame_index_++);
    tandem::sim::fill_camera_frame(image, renderer_.config(), T_world_camera, true, message_);
    tandem::uav::Frame frame;
    if (const auto refused = tandem::uav::frame_from_message(message_, frame)) {
      throw std::runtime_error("the rendered frame was refused: " + *refused);
    }
    const tandem::uav::PerceptionResult r = perception_.process(frame);
    tandem::tracking::Cloud cloud;
    cloud.t_s = t_s;
    cloud.source = tandem::tracking::Source::kUavCamera;
    const double min_height_m = config_.usv.planning.map.min_point_height_m;
    for (std::size_t i = 0; i < r.cloud.points_m.size(); ++i) {
      const Eigen::Vector3f& p = r.cloud.points_m[i];
      if (-p.z() < min_height_m) continue;  // NED: height above the water is -z
      cloud.points_m.emplace_back(p.x(), p.y());
      cloud.cluster_ids.push_back(r.cloud.cluster_ids[i]);
    }
    cloud.observed_region_m = r.observed_region_m;
    return cloud;
  }

 private:
  tandem::runner::RunnerConfig config_;
  tandem::sim::CameraRenderer renderer_;
  tandem::uav::PerceptionPipeline perception_;
  tandem::msg::CameraFrame message_;
  std::uint64_t frame_index_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  bool scans = false;
  bool network = false;
  double shift = 0.0;
  std::string models = "both";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scans") == 0) {
      scans = true;
    } else if (std::strcmp(argv[i], "--network") == 0) {
      network = true;
    } else if (std::strcmp(argv[i], "--shift") == 0 && i + 1 < argc) {
      shift = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--model") == 0 && i + 1 < argc) {
      models = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--shift M] [--scans] [--network] [--model imm|cv|both]\n", argv[0]);
      return 2;
    }
  }
  if (network) {
    std::printf(
        "the network's clouds (uav_node's perception on the simulator's rendering) at 2 Hz%s; GOSPA c = 5 m, p = 2\n",
        scans ? "; and the USV's range scans at 10 Hz" : "");
  } else {
    std::printf("oracle clouds at 2 Hz, 0.25 m spacing, shifted %.2f m per axis%s; GOSPA c = 5 m, p = 2\n", shift,
                scans ? "; and the USV's range scans at 10 Hz" : "");
  }
  std::printf(
      "(GOSPA in m, its parts in m^2; RMSE in m and m/s; confirmation and moving flag in s after the first sight;"
      " stat_mv: objects never under way given a moving track)\n");
  std::printf("%-17s %-5s %-7s %6s %6s %6s %6s %6s %7s %7s %4s %7s %7s %6s %8s %6s %6s %7s\n", "scene", "model",
              "dropout", "frames", "GOSPA", "loc", "missed", "false", "pos_rms", "vel_rms", "IDsw", "conf_mn",
              "conf_mx", "unconf", "false/mn", "mov_mn", "mov_mx", "stat_mv");
  std::vector<std::pair<std::string, th::RunSummary>> details;
  for (const th::Scene& scene : th::all_scenes()) {
    for (const MotionModel model : {MotionModel::kImm, MotionModel::kConstantVelocity}) {
      if (models == "cv" && model != MotionModel::kConstantVelocity) continue;
      if (models == "imm" && model != MotionModel::kImm) continue;
      for (const bool dropout : {false, true}) {
        TrackerConfig config;
        config.motion.model = model;
        th::RunOptions options;
        options.dropout = dropout;
        options.scans = scans;
        options.shift_stddev_m = shift;
        if (network) {
          auto camera = std::make_shared<NetworkCamera>();
          options.camera_cloud = [camera](const tandem::sim::World& world, const tandem::sim::WorldSnapshot& snapshot,
                                          const Eigen::Isometry3d& T,
                                          double t_s) { return (*camera)(world, snapshot, T, t_s); };
        }
        const th::RunSummary r = th::run(scene, options, config);
        const auto& s = r.scores;
        char drop[32];
        std::snprintf(drop, sizeof drop, "%s", dropout ? "10 s" : "none");
        std::printf(
            "%-17s %-5s %-7s %6zu %6.3f %6.3f %6.3f %6.3f %7.3f %7.3f %4zu %7.2f %7.2f %6zu %8.2f %6.2f %6.2f %7zu\n",
            scene.name.c_str(), model == MotionModel::kImm ? "imm" : "cv", drop, s.frames, s.mean_gospa_m,
            s.mean_localisation, s.mean_missed, s.mean_false, s.position_rmse_m, s.velocity_rmse_mps,
            s.identity_switches, s.mean_confirmation_delay_s, s.max_confirmation_delay_s, s.truths_never_confirmed,
            s.false_tracks_per_minute, s.mean_moving_delay_s, s.max_moving_delay_s, s.static_truths_flagged_moving);
        if (s.moving_truths_never_flagged > 0) {
          std::printf("  (%zu objects under way never got a moving track)\n", s.moving_truths_never_flagged);
        }
        if (model == MotionModel::kImm) details.emplace_back(scene.name + (dropout ? " (10 s dropout)" : ""), r);
      }
    }
  }
  std::printf("\nper object (imm): first sight, time to a confirmed track, to a moving one\n");
  std::printf("%-32s %-14s %9s %9s %9s\n", "scene", "object", "first_s", "confirm_s", "moving_s");
  const std::vector<th::Scene> scenes = th::all_scenes();
  for (const auto& [name, r] : details) {
    const th::Scene* scene = nullptr;
    for (const auto& s : scenes) {
      if (name.rfind(s.name, 0) == 0 && (name.size() == s.name.size() || name[s.name.size()] == ' ')) scene = &s;
    }
    for (const auto& c : r.scores.confirmations) {
      char moving[32] = "static";
      if (c.ever_moving && !c.ever_flagged_moving) std::snprintf(moving, sizeof moving, "never");
      if (c.ever_moving && c.ever_flagged_moving) {
        std::snprintf(moving, sizeof moving, "%.2f", c.flagged_moving_s - c.first_seen_s);
      }
      std::printf("%-32s %-14s %9.1f %9.2f %9s\n", name.c_str(), scene->world.obstacles.at(c.truth_id).name.c_str(),
                  c.first_seen_s, c.delay_s(), moving);
    }
  }
  return 0;
}
