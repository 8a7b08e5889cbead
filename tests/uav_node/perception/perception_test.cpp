// The UAV perception: the pinhole round trip, the water-plane fallback, the
// seed's image expansion and clusters, the voxel grid, the committed network
// against its model card, clouds from the simulator's camera against the
// scenario's obstacles, malformed frames, and the camera sources.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "shared/core/config_reader.hpp"
#include "shared/core/pinhole.hpp"
#include "sim/scenario.hpp"
#include "sim/sim_messages.hpp"
#include "tools/dataset_scenes.hpp"
#include "uav_node/camera_frame_source.hpp"
#include "uav_node/perception/camera_source.hpp"
#include "uav_node/perception/perception_pipeline.hpp"
#include "uav_node/perception/post_processing.hpp"
#include "uav_node/perception/projection.hpp"

namespace tandem::uav {
namespace {

const std::string kSource = TANDEM_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d some_pose(double altitude = 30.0) {
  return dataset::swayed_nadir_pose(Eigen::Vector3d(40.0, 50.0, -altitude), 0.7, 0.05, -0.04);
}

TEST(Pinhole, WorldToPixelToWorldRoundTripWithinAMillimetre) {
  const core::PinholeIntrinsics k;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> xy(-15.0, 15.0), z(-4.0, 0.0);
  const Eigen::Isometry3d T = some_pose();
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p(40.0 + xy(rng), 50.0 + xy(rng), z(rng));
    const auto uv = core::project_to_pixel(k, T, p);
    ASSERT_TRUE(uv.has_value());
    const double depth = (T.inverse() * p).z();
    const Eigen::Vector3d back = core::back_project(k, T, uv->x(), uv->y(), depth);
    worst = std::max(worst, (back - p).norm());
  }
  EXPECT_LT(worst, 1e-3);
  // Scaled intrinsics map pixel centres onto pixel centres.
  const core::PinholeIntrinsics half = core::scaled(k, 320, 240);
  EXPECT_DOUBLE_EQ(half.cx_px, 159.5);
  EXPECT_DOUBLE_EQ(half.fx_px, 250.0);
}

TEST(Pinhole, WaterPlaneFallbackIsExactOnFlatWater) {
  const core::PinholeIntrinsics k;
  const Eigen::Isometry3d T = some_pose(25.0);
  for (double u : {0.0, 100.5, 319.5, 639.0}) {
    for (double v : {0.0, 240.0, 479.0}) {
      const auto p = core::water_plane_point(k, T, u, v, 500.0);
      ASSERT_TRUE(p.has_value());
      EXPECT_EQ(p->z(), 0.0);
      const auto uv = core::project_to_pixel(k, T, *p);
      ASSERT_TRUE(uv.has_value());
      EXPECT_NEAR(uv->x(), u, 1e-6);
      EXPECT_NEAR(uv->y(), v, 1e-6);
    }
  }
  // The pipeline's projection without depth: every point on the plane, and
  // each reprojects into the mask pixel it came from.
  Frame frame;
  frame.intrinsics = k;
  frame.T_world_camera = T;
  cv::Mat labels = cv::Mat::zeros(240, 320, CV_32SC1);
  cv::rectangle(labels, cv::Rect(100, 60, 40, 30), cv::Scalar(1), cv::FILLED);
  const ProjectedPoints pts = project_clusters(labels, frame, cv::Mat(), 0.5, 500.0);
  EXPECT_EQ(pts.from_water_plane, 40 * 30);
  EXPECT_EQ(pts.from_depth, 0);
  for (const auto& p : pts.points_m) {
    EXPECT_EQ(p.z(), 0.0f);
    const auto uv = core::project_to_pixel(k, T, p.cast<double>());
    ASSERT_TRUE(uv.has_value());
    EXPECT_GE(uv->x() / 2.0, 100.0 - 1e-3);
    EXPECT_LT(uv->x() / 2.0, 140.0);
  }
}

TEST(PostProcessing, ExpansionByTheMarginAndConnectedClusters) {
  EXPECT_EQ(expansion_radius_px(0.25, 0.12), 3);  // ceil(2.08)
  EXPECT_EQ(expansion_radius_px(0.24, 0.12), 2);
  EXPECT_EQ(expansion_radius_px(0.0, 0.12), 0);
  cv::Mat mask = cv::Mat::zeros(60, 80, CV_8UC1);
  cv::rectangle(mask, cv::Rect(10, 10, 10, 10), cv::Scalar(1), cv::FILLED);
  cv::rectangle(mask, cv::Rect(40, 30, 15, 8), cv::Scalar(1), cv::FILLED);
  mask.at<std::uint8_t>(55, 75) = 1;  // a speck
  const cv::Mat grown = expand_mask(mask, 2);
  EXPECT_EQ(grown.at<std::uint8_t>(10, 8), 1);  // 2 px left of the first block
  EXPECT_EQ(grown.at<std::uint8_t>(10, 7), 0);  // 3 px: outside
  EXPECT_EQ(grown.at<std::uint8_t>(15, 15), 1);
  const Clusters c = cluster_mask(grown, 30);  // the grown speck has 21 pixels
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.removed, 1);
  EXPECT_EQ(c.labels.at<int>(15, 15), 1);
  EXPECT_EQ(c.labels.at<int>(33, 45), 2);
  EXPECT_EQ(c.labels.at<int>(55, 75), 0);
}

TEST(Projection, TheExpansionGrowsAnObstacleAtItsOwnDepth) {
  // A block top at 28 m from the camera on water at 30 m; the raw mask has
  // one silhouette pixel whose centre ray met the water behind.
  cv::Mat depth(20, 20, CV_32FC1, cv::Scalar(30.0f));
  cv::Mat raw = cv::Mat::zeros(20, 20, CV_8UC1);
  cv::rectangle(raw, cv::Rect(8, 8, 4, 4), cv::Scalar(1), cv::FILLED);
  cv::rectangle(depth, cv::Rect(8, 8, 4, 4), cv::Scalar(28.0f), cv::FILLED);
  raw.at<std::uint8_t>(12, 10) = 1;  // silhouette: depth 30
  const cv::Mat grown = expand_mask(raw, 2);
  const cv::Mat d = expansion_depth(raw, grown, depth, 2, 1.0);
  EXPECT_FLOAT_EQ(d.at<float>(9, 9), 28.0f);    // the top keeps its depth
  EXPECT_FLOAT_EQ(d.at<float>(8, 6), 28.0f);    // ring: the obstacle's depth
  EXPECT_FLOAT_EQ(d.at<float>(12, 10), 28.0f);  // silhouette pixel: pulled to the top
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), 30.0f);    // water far away: untouched
}

TEST(Projection, VoxelGridKeepsOnePointPerVoxelWithTheMajorityCluster) {
  ProjectedPoints in;
  in.points_m = {{0.1f, 0.1f, -1.0f}, {0.2f, 0.1f, -1.0f}, {0.15f, 0.2f, -0.9f}, {1.1f, 0.1f, -1.0f}};
  in.cluster_ids = {4, 4, 7, 2};
  const ProjectedPoints out = voxel_downsample(in, 0.5);
  ASSERT_EQ(out.points_m.size(), 2u);
  for (std::size_t i = 0; i < out.points_m.size(); ++i) {
    if (out.points_m[i].x() < 0.5f) {
      EXPECT_EQ(out.cluster_ids[i], 4u);
      EXPECT_NEAR(out.points_m[i].x(), 0.15f, 1e-6);
    } else {
      EXPECT_EQ(out.cluster_ids[i], 2u);
    }
  }
}

// Fresh frames of a seed the data set never used (the training split is
// seed 1, the held-out split seed 1 at its own offset).
struct Scored {
  double miou = 0.0;
  int frames = 0;
};

Scored score(Segmenter& s, int scenes, std::uint64_t seed) {
  double m[2][2] = {{0, 0}, {0, 0}};
  dataset::SplitSpec spec;
  spec.test = true;
  spec.scenes = scenes;
  spec.frames_per_scene = 4;
  spec.seed = seed;
  const cv::Size size = s.working_size(cv::Size(640, 480));
  spec.width_px = size.width;
  spec.height_px = size.height;
  Scored out;
  dataset::render_split(spec, [&](const dataset::LabelledFrame& f) {
    const cv::Mat pred = s.segment(f.rgb);
    for (int r = 0; r < pred.rows; ++r) {
      for (int c = 0; c < pred.cols; ++c)
        m[f.label.at<std::uint8_t>(r, c) ? 1 : 0][pred.at<std::uint8_t>(r, c) ? 1 : 0]++;
    }
    ++out.frames;
  });
  const double iou0 = m[0][0] / (m[0][0] + m[0][1] + m[1][0]);
  const double iou1 = m[1][1] / (m[1][1] + m[0][1] + m[1][0]);
  out.miou = 0.5 * (iou0 + iou1);
  return out;
}

TEST(Segmentation, CommittedModelReachesItsModelCardOnFreshFrames) {
  const std::string card = kSource + "/models/segmenter.yaml";
  ASSERT_TRUE(std::filesystem::exists(card)) << "the trained model is part of the repository";
  double card_miou = 0.0;
  {
    auto reader = core::ConfigReader::from_file(card);
    reader.require("heldout_miou", card_miou);
  }
  NetworkSegmenter network(card);
  const Scored s = score(network, 12, 7);
  std::printf("network: mIoU %.4f on %d fresh frames (model card %.4f)\n", s.miou, s.frames, card_miou);
  EXPECT_GE(s.miou, card_miou - 0.02);
  ClassicalSegmenter classical(load_classical_model(kSource + "/models/classical_segmenter.yaml"));
  const Scored c = score(classical, 12, 7);
  std::printf("classical baseline: mIoU %.4f\n", c.miou);
  EXPECT_GT(c.miou, 0.6) << "the baseline is far better than chance";
  EXPECT_GT(s.miou, c.miou) << "the network beats the baseline";
}

TEST(Segmentation, AutoFallsBackToTheClassicalBaselineWithoutAModelFile) {
  SegmenterConfig c;
  c.kind = "auto";
  c.model_config = "/nonexistent/segmenter.yaml";
  std::string note;
  auto s = make_segmenter(c, &note);
  EXPECT_EQ(s->name(), "classical");
  EXPECT_NE(note.find("no network model"), std::string::npos) << note;
  c.kind = "network";
  EXPECT_THROW(make_segmenter(c), std::runtime_error);
  // The built-in parameters are the committed file's.
  const ClassicalModel a = default_classical_model();
  const ClassicalModel b = load_classical_model(kSource + "/models/classical_segmenter.yaml");
  EXPECT_NEAR(a.mean[1][0], b.mean[1][0], 1e-6);
  EXPECT_NEAR(a.log_normaliser[0], b.log_normaliser[0], 1e-6);
}

TEST(Perception, CloudFromTheSimulatorsCameraLinesUpWithTheScenarioObstacles) {
  const sim::Scenario sc = sim::load_scenario(kSource + "/config/scenarios/paper.yaml");
  const sim::WorldSnapshot snap = sc.world.at(0.0);
  sim::CameraRendererConfig rc;
  const sim::CameraRenderer renderer(rc, 21);
  PerceptionConfig pc;
  pc.segmenter.model_config = kSource + "/models/segmenter.yaml";
  PerceptionPipeline pipeline(pc);
  ASSERT_EQ(pipeline.segmenter().name(), "network") << pipeline.segmenter_note();
  int points = 0, near = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Isometry3d T =
        dataset::swayed_nadir_pose(Eigen::Vector3d(25.0 + 12.0 * i, 48.0, -30.0), 0.4 * i, 0.03, -0.05);
    const sim::RenderedFrame r = renderer.render(sc.world, snap, T, 0.0, static_cast<std::uint64_t>(i));
    Frame f;
    f.rgb = r.rgb;
    f.depth_m = r.depth_m;
    f.intrinsics = rc.intrinsics;
    f.T_world_camera = T;
    const PerceptionResult res = pipeline.process(f);
    EXPECT_EQ(res.depth_used, "depth_map");
    EXPECT_GT(res.cluster_count, 0u);
    EXPECT_EQ(res.observed_region_m.size(), 4u);
    for (const auto& p : res.cloud.points_m) {
      ++points;
      // Within the image expansion plus a voxel and a mask pixel of a true obstacle.
      if (snap.distance_to_obstacles(p.head<2>().cast<double>()) <= pc.expansion_margin_m + pc.voxel_m + 0.15) ++near;
    }
    // Every obstacle well inside the view has points on it.
    for (const sim::Prism& prism : snap.prisms()) {
      const Eigen::Vector2d c = prism.bounds.center();
      const auto uv = core::project_to_pixel(rc.intrinsics, T, Eigen::Vector3d(c.x(), c.y(), -prism.height_m));
      if (!uv || uv->x() < 40 || uv->x() > 600 || uv->y() < 40 || uv->y() > 440) continue;
      bool hit = false;
      for (const auto& p : res.cloud.points_m) {
        if (sim::distance_to_polygon(prism.vertices_m, p.head<2>().cast<double>()) < 0.3) hit = true;
      }
      EXPECT_TRUE(hit) << "no point on the obstacle at (" << c.x() << ", " << c.y() << ")";
    }
  }
  ASSERT_GT(points, 100);
  std::printf("%d points, %.1f %% within reach of a true obstacle\n", points, 100.0 * near / points);
  EXPECT_GE(static_cast<double>(near) / points, 0.95);
}

TEST(Perception, MalformedFramesAreRefusedWithAReason) {
  sim::CameraRendererConfig rc;
  rc.intrinsics.width_px = 64;
  rc.intrinsics.height_px = 48;
  rc.intrinsics.cx_px = 31.5;
  rc.intrinsics.cy_px = 23.5;
  rc.intrinsics.fx_px = rc.intrinsics.fy_px = 50.0;
  const sim::CameraRenderer renderer(rc, 1);
  const sim::Scenario sc = sim::load_scenario(kSource + "/config/scenarios/paper.yaml");
  const sim::RenderedFrame r = renderer.render(sc.world, sc.world.at(0.0), some_pose(), 0.0, 0);
  msg::CameraFrame good;
  sim::fill_camera_frame(r, rc, some_pose(), true, good);
  Frame f;
  EXPECT_FALSE(frame_from_message(good, f).has_value());
  EXPECT_EQ(f.rgb.size(), cv::Size(64, 48));

  auto refused = [](msg::CameraFrame m) {
    Frame out;
    const auto why = frame_from_message(m, out);
    return why.value_or("");
  };
  msg::CameraFrame m = good;
  m.image().resize(100);
  EXPECT_NE(refused(m).find("bytes"), std::string::npos);
  m = good;
  m.image().clear();
  EXPECT_FALSE(refused(m).empty());
  m = good;
  m.encoding("yuv422");
  EXPECT_NE(refused(m).find("unknown encoding"), std::string::npos);
  m = good;
  m.encoding("jpeg");
  m.image() = {0xff, 0xd8, 0x00, 0x01};
  EXPECT_NE(refused(m).find("does not decode"), std::string::npos);
  m = good;
  m.intrinsics().width_px(0);
  EXPECT_NE(refused(m).find("out of range"), std::string::npos);
  m = good;
  m.depth_m().resize(10);
  EXPECT_NE(refused(m).find("depth"), std::string::npos);
  m = good;
  m.T_world_camera()[3] = std::nan("");
  EXPECT_NE(refused(m).find("pose"), std::string::npos);
  m = good;
  m.T_world_camera()[0] = 2.0;
  EXPECT_NE(refused(m).find("rotation"), std::string::npos);
  // The pipeline refuses what check_frame refuses.
  PerceptionConfig pc;
  pc.segmenter.kind = "classical";
  PerceptionPipeline pipeline(pc);
  Frame empty;
  EXPECT_THROW(pipeline.process(empty), std::invalid_argument);
  EXPECT_NO_THROW(pipeline.process(f));
}

TEST(CameraSources, FolderWithPoseFileAndVideoFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tandem_camera_source_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const CameraCalibration cal = load_camera_calibration(kSource + "/config/camera/sim_downward.yaml");
  EXPECT_EQ(cal.intrinsics.width_px, 640);
  EXPECT_NEAR(cal.T_uav_camera.translation().z(), 0.1, 1e-12);
  std::ofstream poses(dir / "poses.csv");
  poses << "file,stamp_ns,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23,T30,T31,T32,T33\n";
  cv::VideoWriter video((dir / "clip.avi").string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                        10.0, cv::Size(640, 480));
  ASSERT_TRUE(video.isOpened());
  for (int i = 0; i < 3; ++i) {
    cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(40 + 50 * i, 80, 120));
    const std::string name = "frame" + std::to_string(i) + ".png";
    cv::imwrite((dir / name).string(), bgr);
    video.write(bgr);
    poses << pose_line(name, 1000 + i, some_pose(20.0 + i)) << "\n";
  }
  poses.close();
  video.release();
  FolderSource folder(dir.string(), cal);
  EXPECT_EQ(folder.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto f = folder.next(std::chrono::milliseconds(0));
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->stamp_ns, 1000 + i);
    EXPECT_NEAR(f->T_world_camera.translation().z(), -(20.0 + i), 1e-9);
    EXPECT_EQ(f->rgb.at<cv::Vec3b>(0, 0)[2], 40 + 50 * i);  // B of the file is the third RGB channel
    EXPECT_FALSE(check_frame(*f).has_value());
  }
  EXPECT_FALSE(folder.next(std::chrono::milliseconds(0)).has_value());
  EXPECT_TRUE(folder.finished());

  const Eigen::Isometry3d uav = Eigen::Translation3d(5.0, 6.0, -30.0) * Eigen::Isometry3d::Identity();
  VideoSource clip((dir / "clip.avi").string(), cal,
                   [&](std::int64_t) { return std::optional<Eigen::Isometry3d>(uav); });
  int frames = 0;
  while (auto f = clip.next(std::chrono::milliseconds(0))) {
    ++frames;
    EXPECT_TRUE((f->T_world_camera.matrix() - (uav * cal.T_uav_camera).matrix()).norm() < 1e-12);
    EXPECT_EQ(f->rgb.size(), cv::Size(640, 480));
  }
  EXPECT_EQ(frames, 3);
  EXPECT_TRUE(clip.finished());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tandem::uav
