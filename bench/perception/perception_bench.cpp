// perception_bench: the UAV perception's quality and speed on this machine.
//   build/bench/perception/perception_bench [--quick]
// 1. Segmentation on the held-out set of the data set (the test split of
//    tools/render_dataset: terrains and seeds training never saw, and the 8
//    scenario files), at the network's input size: mIoU and obstacle F1 of the
//    network and of the classical baseline.
// 2. Projection: obstacle points against the simulator's true obstacles (3-D
//    distance to the nearest prism surface) at 20, 30 and 50 m with up to
//    5 deg of sway, over the scenario worlds; with the network's mask or the
//    true mask, depth from the frame's depth map or from stereo (SGBM on a
//    0.5 m pair, full resolution); the pipeline's silhouette rule, but no
//    image expansion and no voxel grid (the published cloud adds both on
//    purpose).
// 3. Speed end to end: CameraFrame message in (640 x 480 RGB + depth), Frame
//    checked and decoded, segmented, expanded, clustered, projected, voxel
//    grid, ObstacleCloud filled and written to a DDS writer (loopback).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "shared/dds/participant.hpp"
#include "shared/dds/topics.hpp"
#include "shared/dds/writer.hpp"
#include "sim/scenario.hpp"
#include "sim/sim_messages.hpp"
#include "tools/dataset_scenes.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/perception/perception_pipeline.hpp"
#include "uav_node/perception/post_processing.hpp"

using namespace tandem;

namespace {

const std::string kSource = TANDEM_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

struct Confusion {
  double m[2][2] = {{0, 0}, {0, 0}};  // [truth][prediction]
  void add(const cv::Mat& truth, const cv::Mat& pred) {
    for (int r = 0; r < truth.rows; ++r) {
      const std::uint8_t* t = truth.ptr<std::uint8_t>(r);
      const std::uint8_t* p = pred.ptr<std::uint8_t>(r);
      for (int c = 0; c < truth.cols; ++c) m[t[c] ? 1 : 0][p[c] ? 1 : 0] += 1.0;
    }
  }
  double iou(int k) const { return m[k][k] / std::max(1.0, m[k][0] + m[k][1] + m[0][k] + m[1][k] - m[k][k]); }
  double miou() const { return 0.5 * (iou(0) + iou(1)); }
  double f1() const {
    const double p = m[1][1] / std::max(1.0, m[0][1] + m[1][1]);
    const double r = m[1][1] / std::max(1.0, m[1][0] + m[1][1]);
    return 2 * p * r / std::max(1e-12, p + r);
  }
};

// A segmenter that returns the true label (isolates the projection).
class TruthSegmenter : public uav::Segmenter {
 public:
  cv::Mat truth;
  cv::Mat segment(const cv::Mat&) override { return truth.clone(); }
  cv::Size working_size(const cv::Size& s) const override { return s; }
  std::string name() const override { return "truth"; }
};

// 3-D distance from p (NED) to the surface of the nearest prism.
double distance_to_prisms(const sim::WorldSnapshot& world, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  const double up = -p.z();  // height above the water
  for (const sim::Prism& prism : world.prisms()) {
    const Eigen::Vector2d xy = p.head<2>();
    const double edge = sim::distance_to_polygon(prism.vertices_m, xy);  // 0 inside
    const bool inside = sim::point_in_polygon(prism.vertices_m, xy);
    double d;
    if (inside) {
      // To the top face, or to a wall (horizontal distance to the boundary) when below the top.
      double to_boundary = std::numeric_limits<double>::infinity();
      const auto& v = prism.vertices_m;
      for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
        const Eigen::Vector2d ab = v[i] - v[j];
        const double t = std::clamp((xy - v[j]).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
        to_boundary = std::min(to_boundary, (xy - (v[j] + t * ab)).norm());
      }
      d = std::abs(up - prism.height_m);
      if (up >= 0.0 && up <= prism.height_m) d = std::min(d, to_boundary);
    } else {
      const double dz = up > prism.height_m ? up - prism.height_m : (up < 0.0 ? -up : 0.0);
      d = std::hypot(edge, dz);
    }
    best = std::min(best, d);
  }
  return best;
}

struct ErrorStats {
  std::vector<double> e;
  void add(double v) { e.push_back(v); }
  double rms() const {
    double s = 0;
    for (double v : e) s += v * v;
    return e.empty() ? 0.0 : std::sqrt(s / e.size());
  }
  double pct(double q) {
    if (e.empty()) return 0.0;
    std::sort(e.begin(), e.end());
    return e[std::min(e.size() - 1, static_cast<std::size_t>(q * e.size()))];
  }
};

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  uav::PerceptionConfig base;
  base.segmenter.model_config = kSource + "/models/segmenter.yaml";
  base.segmenter.classical_config = kSource + "/models/classical_segmenter.yaml";

  // --- 1. segmentation ---------------------------------------------------------
  uav::SegmenterConfig net_cfg = base.segmenter;
  net_cfg.kind = "network";
  uav::SegmenterConfig cls_cfg = base.segmenter;
  cls_cfg.kind = "classical";
  auto network = uav::make_segmenter(net_cfg);
  auto classical = uav::make_segmenter(cls_cfg);
  const cv::Size input = network->working_size(cv::Size(640, 480));
  dataset::SplitSpec spec;
  spec.test = true;
  spec.scenes = quick ? 8 : 40;
  spec.seed = 1;
  spec.width_px = input.width;
  spec.height_px = input.height;
  spec.scenarios_dir = kSource + "/config/scenarios";
  Confusion cn, cc, cn_scen, cc_scen;
  int frames = 0;
  dataset::render_split(spec, [&](const dataset::LabelledFrame& f) {
    const cv::Mat pn = network->segment(f.rgb);
    cv::Mat pc = classical->segment(f.rgb);
    cv::resize(pc, pc, f.label.size(), 0, 0, cv::INTER_NEAREST);
    cn.add(f.label, pn);
    cc.add(f.label, pc);
    if (f.terrain.rfind("scenario:", 0) == 0) {
      cn_scen.add(f.label, pn);
      cc_scen.add(f.label, pc);
    }
    ++frames;
  });
  std::printf("Segmentation, held-out set (%d frames at %d x %d; %d of them the scenario files)\n\n", frames,
              input.width, input.height, 8 * spec.frames_per_scene);
  std::printf(
      "| segmenter | mIoU | IoU water | IoU obstacle | obstacle F1 | mIoU, scenario files "
      "|\n|---|---|---|---|---|---|\n");
  std::printf("| network | %.4f | %.4f | %.4f | %.4f | %.4f |\n", cn.miou(), cn.iou(0), cn.iou(1), cn.f1(),
              cn_scen.miou());
  std::printf("| classical baseline | %.4f | %.4f | %.4f | %.4f | %.4f |\n\n", cc.miou(), cc.iou(0), cc.iou(1), cc.f1(),
              cc_scen.miou());
  std::fflush(stdout);

  // --- 2. projection -----------------------------------------------------------
  std::printf("Projection of obstacle points (no expansion, no voxel grid), 3-D distance to the true obstacles\n\n");
  std::printf("| altitude | mask | depth | points | RMS m | p95 m | max m |\n|---|---|---|---|---|---|---|\n");
  const char* worlds[] = {"paper", "harbour", "dense_blocks", "narrow_channel"};
  for (double altitude : {20.0, 30.0, 50.0}) {
    struct Variant {
      const char* mask;
      const char* depth;
      ErrorStats err;
    };
    Variant variants[] = {
        {"network", "depth map", {}}, {"truth", "depth map", {}}, {"network", "stereo", {}}, {"truth", "stereo", {}}};
    std::mt19937_64 rng(static_cast<std::uint64_t>(altitude) * 77);
    for (const char* name : worlds) {
      const sim::Scenario sc = sim::load_scenario(kSource + "/config/scenarios/" + name + ".yaml");
      const sim::WorldSnapshot snap = sc.world.at(0.0);
      sim::CameraRendererConfig rc;
      rc.stereo_baseline_m = 0.5;
      const sim::CameraRenderer renderer(rc, 99);
      const int per_world = quick ? 2 : 5;
      for (int i = 0; i < per_world; ++i) {
        // Over an obstacle (so that there is something to project).
        const auto& ob = sc.world.obstacles[rng() % sc.world.obstacles.size()];
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const auto& v : ob.footprint_m) c += v;
        c /= static_cast<double>(ob.footprint_m.size());
        std::uniform_real_distribution<double> off(-8.0, 8.0), sway(-5.0 * kPi / 180, 5.0 * kPi / 180), yaw(-kPi, kPi);
        const Eigen::Isometry3d T = dataset::swayed_nadir_pose(
            Eigen::Vector3d(c.x() + off(rng), c.y() + off(rng), -altitude), yaw(rng), sway(rng), sway(rng));
        const sim::RenderedFrame r = renderer.render(sc.world, snap, T, 0.0, static_cast<std::uint64_t>(i));
        uav::Frame frame;
        frame.rgb = r.rgb;
        frame.depth_m = r.depth_m;
        frame.rgb_right = r.rgb_right;
        frame.stereo_baseline_m = rc.stereo_baseline_m;
        frame.intrinsics = rc.intrinsics;
        frame.T_world_camera = T;
        const cv::Mat net_mask = network->segment(r.rgb);
        cv::Mat truth_mask;
        cv::resize(r.label, truth_mask, net_mask.size(), 0, 0, cv::INTER_NEAREST);
        uav::StereoConfig stc;
        stc.scale = 1.0;
        const cv::Mat stereo = uav::stereo_depth(r.rgb, r.rgb_right, rc.intrinsics.fx_px, rc.stereo_baseline_m, stc);
        for (Variant& v : variants) {
          const cv::Mat& mask = std::string(v.mask) == "network" ? net_mask : truth_mask;
          const uav::Clusters cl = uav::cluster_mask(mask, 1);
          const cv::Mat& full = std::string(v.depth) == "stereo" ? stereo : r.depth_m;
          // As the pipeline does: a silhouette pixel takes its obstacle's depth.
          const cv::Mat depth = uav::expansion_depth(mask, mask, uav::depth_at_mask(full, mask.size()), 0, 1.0);
          const uav::ProjectedPoints pts = uav::project_clusters(cl.labels, frame, depth, 0.5, 300.0);
          for (const auto& p : pts.points_m) v.err.add(distance_to_prisms(snap, p.cast<double>()));
        }
      }
    }
    for (Variant& v : variants) {
      std::printf("| %.0f m | %s | %s | %zu | %.3f | %.3f | %.3f |\n", altitude, v.mask, v.depth, v.err.e.size(),
                  v.err.rms(), v.err.pct(0.95), v.err.pct(1.0 - 1e-12));
    }
    std::fflush(stdout);
  }

  // --- 3. speed ------------------------------------------------------------------
  std::printf("\nEnd to end, CameraFrame in -> ObstacleCloud written (640 x 480 RGB + depth, 2 threads)\n\n");
  std::printf(
      "| segmenter | frames | mean ms | p99 ms | FPS | segment ms | post ms | project ms "
      "|\n|---|---|---|---|---|---|---|---|\n");
  std::vector<msg::CameraFrame> messages;
  {
    const sim::Scenario sc = sim::load_scenario(kSource + "/config/scenarios/paper.yaml");
    const sim::WorldSnapshot snap = sc.world.at(0.0);
    sim::CameraRendererConfig rc;
    const sim::CameraRenderer renderer(rc, 5);
    for (int i = 0; i < 10; ++i) {
      const Eigen::Isometry3d T =
          dataset::swayed_nadir_pose(Eigen::Vector3d(20.0 + 5.0 * i, 45.0, -30.0), 0.3 * i, 0.02, -0.03);
      const sim::RenderedFrame r = renderer.render(sc.world, snap, T, 0.1 * i, static_cast<std::uint64_t>(i));
      msg::CameraFrame m;
      sim::fill_camera_frame(r, rc, T, true, m);
      messages.push_back(m);
    }
  }
  tandem::dds::DdsConfig dds_config;
  dds_config.domain_id = 231;
  tandem::dds::Participant participant("perception_bench", dds_config);
  tandem::dds::Writer<msg::ObstacleCloud> writer(participant, tandem::dds::topics::kObstacles);
  for (const char* kind : {"network", "classical"}) {
    uav::PerceptionConfig pc = base;
    pc.segmenter.kind = kind;
    uav::PerceptionPipeline pipeline(pc);
    std::vector<double> total;
    double seg = 0, post = 0, proj = 0;
    msg::ObstacleCloud cloud;
    const int n = quick ? 30 : 200;
    for (int i = 0; i < n + 5; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      uav::Frame frame;
      if (uav::frame_from_message(messages[static_cast<std::size_t>(i) % messages.size()], frame)) return 1;
      const uav::PerceptionResult r = pipeline.process(frame);
      uav::fill_cloud(r, pc.voxel_m, cloud);
      writer.write(cloud);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i < 5) continue;  // warm-up
      total.push_back(ms);
      seg += r.segment_ms;
      post += r.post_ms;
      proj += r.project_ms;
    }
    std::vector<double> sorted = total;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double v : total) mean += v / total.size();
    std::printf("| %s | %d | %.1f | %.1f | %.0f | %.1f | %.1f | %.1f |\n", kind, n, mean,
                sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)], 1000.0 / mean, seg / n, post / n,
                proj / n);
    std::fflush(stdout);
  }
  return 0;
}
