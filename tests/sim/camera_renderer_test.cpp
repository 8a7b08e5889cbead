#include "sim/camera_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace tandem::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

Obstacle make_obstacle(ObstacleKind kind, std::vector<Eigen::Vector2d> footprint, double height_m,
                       std::array<std::uint8_t, 3> colour) {
  Obstacle o;
  o.kind = kind;
  o.footprint_m = std::move(footprint);
  o.height_m = height_m;
  o.colour_rgb = colour;
  return o;
}

World one_block(const Eigen::Vector2d& centre_m, double length_m, double width_m, double height_m, double yaw_rad) {
  World w;
  w.obstacles.push_back(make_obstacle(ObstacleKind::kBlock, box_footprint(centre_m, length_m, width_m, yaw_rad),
                                      height_m, {130, 120, 110}));
  return w;
}

// Every kind, a moving boat among them, and blocks tall enough to rise above
// a low camera.
World mixed_world() {
  World w;
  w.obstacles.push_back(make_obstacle(ObstacleKind::kBlock, box_footprint({12, 4}, 6, 4, 0.3), 3.0, {150, 140, 130}));
  w.obstacles.push_back(make_obstacle(ObstacleKind::kBlock, box_footprint({-8, -10}, 5, 5, -0.7), 6.0, {90, 80, 140}));
  w.obstacles.push_back(make_obstacle(ObstacleKind::kBlock, box_footprint({30, -6}, 9, 3, 1.1), 5.0, {160, 90, 60}));
  w.obstacles.push_back(make_obstacle(ObstacleKind::kPier, box_footprint({-4, 14}, 20, 3, 0.1), 1.0, {140, 105, 70}));
  w.obstacles.push_back(make_obstacle(ObstacleKind::kShoreline,
                                      {{-30, -30}, {40, -32}, {40, -22}, {10, -18}, {-5, -24}, {-30, -20}}, 1.5,
                                      {120, 100, 70}));
  Obstacle boat = make_obstacle(ObstacleKind::kBoat, {{-3, -1}, {2, -1}, {3, 0}, {2, 1}, {-3, 1}}, 1.2, {180, 40, 40});
  boat.path_m = {{-15, 5}, {15, 5}, {15, 25}};
  boat.speed_mps = 2.0;
  w.obstacles.push_back(boat);
  return w;
}

CameraRendererConfig quiet_config() {
  CameraRendererConfig c;
  c.appearance.noise_stddev = 0.0;
  c.appearance.exposure_jitter = 0.0;
  return c;
}

Eigen::Isometry3d tilted(const Eigen::Isometry3d& T, double about_x_rad, double about_y_rad) {
  return T * Eigen::AngleAxisd(about_x_rad, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(about_y_rad, Eigen::Vector3d::UnitY());
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type() || !a.isContinuous() || !b.isContinuous()) return false;
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// The water plane's depth along the ray through pixel (u, v); +inf when the ray misses it.
double water_depth(const PinholeIntrinsics& k, const Eigen::Isometry3d& T, int u, int v) {
  const Eigen::Vector3d d = pixel_ray_world(k, T, u, v);
  if (!(d.z() > 0.0)) return kInf;
  const double t = -T.translation().z() / d.z();
  return t * d.dot(T.linear().col(2));
}

// 1. The label mask is the image of the box: the filled convex hull of its
// eight projected corners, seen by a tilted camera from the side (so the
// near walls show below the top).
TEST(CameraRenderer, LabelMatchesTheProjectedHullOfABox) {
  const World world = one_block({0, 0}, 10, 7, 4, 0.3);
  const CameraRenderer renderer(quiet_config(), 1);
  const PinholeIntrinsics& k = renderer.config().intrinsics;
  const Eigen::Isometry3d T = tilted(nadir_camera_pose({-13, 3, -18}, 0.2), 0.55, -0.1);
  const RenderedFrame frame = renderer.render(world, world.at(0), T, 0.0, 0);

  std::vector<cv::Point2f> corners;
  for (const auto& v : world.obstacles[0].footprint_m)
    for (double z : {0.0, -4.0}) {
      const auto p = project_to_pixel(k, T, Eigen::Vector3d(v.x(), v.y(), z));
      ASSERT_TRUE(p);
      ASSERT_GT(p->x(), 0.0);
      ASSERT_LT(p->x(), k.width_px - 1.0);
      ASSERT_GT(p->y(), 0.0);
      ASSERT_LT(p->y(), k.height_px - 1.0);
      corners.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
    }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  constexpr int kShift = 8;  // sub-pixel vertices for fillConvexPoly
  std::vector<cv::Point> fixed;
  for (const auto& p : hull) fixed.emplace_back(cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift)));
  cv::Mat expected = cv::Mat::zeros(k.height_px, k.width_px, CV_8UC1);
  cv::fillConvexPoly(expected, fixed, cv::Scalar(1), cv::LINE_8, kShift);

  const cv::Mat rendered = frame.label == kLabelObstacle;
  const cv::Mat wanted = expected == 1;
  const double intersection = cv::countNonZero(rendered & wanted);
  const double union_px = cv::countNonZero(rendered | wanted);
  ASSERT_GT(union_px, 10000.0);  // a big target, so the IoU means something
  EXPECT_GE(intersection / union_px, 0.99);
  // Exactly: a pixel is obstacle iff its centre is inside the hull (pixels
  // within 1e-3 px of the hull's edge left out). fillConvexPoly also paints
  // the pixels its edges touch, which is what keeps the IoU below 1.
  int decided = 0, wrong = 0;
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      const double distance_px = cv::pointPolygonTest(hull, cv::Point2f(u, v), true);
      if (std::abs(distance_px) < 1e-3) continue;
      ++decided;
      wrong += (distance_px > 0) != (frame.label.at<std::uint8_t>(v, u) == kLabelObstacle);
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(decided, k.width_px * k.height_px - 100);
  // Walls in view: the mask is more than the top's projection alone.
  std::vector<cv::Point2f> top;
  for (const auto& v : world.obstacles[0].footprint_m) {
    const auto p = project_to_pixel(k, T, Eigen::Vector3d(v.x(), v.y(), -4.0));
    top.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
  }
  EXPECT_GT(cv::countNonZero(rendered), 1.05 * cv::contourArea(top));
}

// 2. Nadir camera at altitude H over a block directly below: water depth is
// H, the block's top (the only face it sees) H - h, and the top's image has
// the size the intrinsics give.
TEST(CameraRenderer, DepthIsExactOnWaterAndOnTheBlockTop) {
  constexpr double kAltitude_m = 30.0, kHeight_m = 4.0;
  const World world = one_block({5, -3}, 10, 7, kHeight_m, 0.0);
  const CameraRenderer renderer(quiet_config(), 1);
  const PinholeIntrinsics& k = renderer.config().intrinsics;
  const RenderedFrame frame =
      renderer.render(world, world.at(0), nadir_camera_pose({5, -3, -kAltitude_m}, 0.0), 0.0, 0);
  ASSERT_EQ(frame.depth_m.type(), CV_32FC1);
  int water = 0, top = 0;
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      const double d = frame.depth_m.at<float>(v, u);
      if (frame.label.at<std::uint8_t>(v, u) == kLabelWater) {
        ++water;
        ASSERT_NEAR(d, kAltitude_m, 1e-3) << u << ", " << v;
      } else {
        ++top;
        ASSERT_NEAR(d, kAltitude_m - kHeight_m, 1e-3) << u << ", " << v;
      }
    }
  const double range_m = kAltitude_m - kHeight_m;
  const double expected_px = (10.0 * k.fy_px / range_m) * (7.0 * k.fx_px / range_m);  // north = image up
  EXPECT_NEAR(top, expected_px, 0.02 * expected_px);
  EXPECT_GT(water, top);
}

// 3. Deterministic: same seed and inputs, the same bytes; another seed or
// frame, other pixels, but the same label and depth.
TEST(CameraRenderer, SameSeedSameImagesOtherSeedOtherImagesSameGeometry) {
  const World world = mixed_world();
  const WorldSnapshot snapshot = world.at(3.0);
  const Eigen::Isometry3d T = tilted(nadir_camera_pose({0, 0, -35}, 0.4), 0.3, 0.1);
  const CameraRendererConfig config;  // noise on
  const RenderedFrame a = CameraRenderer(config, 7).render(world, snapshot, T, 3.0, 11);
  const RenderedFrame b = CameraRenderer(config, 7).render(world, snapshot, T, 3.0, 11);
  const RenderedFrame other_seed = CameraRenderer(config, 8).render(world, snapshot, T, 3.0, 11);
  const RenderedFrame other_frame = CameraRenderer(config, 7).render(world, snapshot, T, 3.0, 12);
  EXPECT_TRUE(same_bytes(a.rgb, b.rgb));
  EXPECT_TRUE(same_bytes(a.depth_m, b.depth_m));
  EXPECT_TRUE(same_bytes(a.label, b.label));

  cv::Mat diff;
  cv::absdiff(a.rgb, other_seed.rgb, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)),
            static_cast<int>(a.rgb.total()));  // most channels differ
  cv::absdiff(a.rgb, other_frame.rgb, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), static_cast<int>(a.rgb.total()));
  for (const RenderedFrame* f : {&other_seed, &other_frame}) {
    EXPECT_TRUE(same_bytes(a.depth_m, f->depth_m));
    EXPECT_TRUE(same_bytes(a.label, f->label));
  }
  // The seed changes the look, not only the noise.
  const RenderedFrame quiet7 = CameraRenderer(quiet_config(), 7).render(world, snapshot, T, 3.0, 11);
  const RenderedFrame quiet8 = CameraRenderer(quiet_config(), 8).render(world, snapshot, T, 3.0, 11);
  EXPECT_GT(cv::norm(quiet7.rgb, quiet8.rgb, cv::NORM_L1) / static_cast<double>(quiet7.rgb.total()), 3.0);
}

// 4. Stereo: the right image comes from the camera moved by the baseline
// along camera x, so a water point's disparity is fx * baseline / depth.
TEST(CameraRenderer, StereoRightImageHasTheBaselineDisparity) {
  constexpr double kBaseline_m = 0.5;
  const World world = mixed_world();
  const WorldSnapshot snapshot = world.at(0.0);
  CameraRendererConfig config = quiet_config();
  config.stereo_baseline_m = kBaseline_m;
  const CameraRenderer renderer(config, 3);
  const PinholeIntrinsics& k = config.intrinsics;
  const Eigen::Isometry3d T = tilted(nadir_camera_pose({0, 0, -25}, 0.0), 0.2, 0.0);
  const RenderedFrame frame = renderer.render(world, snapshot, T, 0.0, 0);
  ASSERT_FALSE(frame.rgb_right.empty());
  ASSERT_EQ(frame.rgb_right.size(), frame.rgb.size());
  ASSERT_EQ(frame.rgb_right.type(), CV_8UC3);
  EXPECT_GT(cv::norm(frame.rgb, frame.rgb_right, cv::NORM_L1), 0.0);

  const Eigen::Isometry3d T_right = stereo_right_pose(T, kBaseline_m);
  EXPECT_TRUE(T_right.linear().isApprox(T.linear()));
  EXPECT_TRUE((T_right.translation() - T.translation()).isApprox(kBaseline_m * T.linear().col(0)));
  int checked = 0;
  for (int v = 20; v < k.height_px; v += 57)
    for (int u = 20; u < k.width_px; u += 61) {
      if (frame.label.at<std::uint8_t>(v, u) != kLabelWater) continue;
      const double depth = frame.depth_m.at<float>(v, u);
      const Eigen::Vector3d d = pixel_ray_world(k, T, u, v);
      const Eigen::Vector3d p = T.translation() + depth / d.dot(T.linear().col(2)) * d;
      EXPECT_NEAR(p.z(), 0.0, 1e-4);  // on the water
      const auto left = project_to_pixel(k, T, p);
      const auto right = project_to_pixel(k, T_right, p);
      ASSERT_TRUE(left && right);
      EXPECT_NEAR(left->x(), u, 1e-3);
      EXPECT_NEAR(left->y(), v, 1e-3);
      EXPECT_NEAR(left->x() - right->x(), k.fx_px * kBaseline_m / depth, 0.5);
      EXPECT_NEAR(right->y(), v, 1e-3);  // rectified: same row
      ++checked;
    }
  EXPECT_GT(checked, 20);

  // The right image is exactly what a mono camera at the right pose sees.
  CameraRendererConfig mono = config;
  mono.stereo_baseline_m = 0.0;
  const RenderedFrame from_right = CameraRenderer(mono, 3).render(world, snapshot, T_right, 0.0, 0);
  EXPECT_TRUE(from_right.rgb_right.empty());
  EXPECT_TRUE(same_bytes(frame.rgb_right, from_right.rgb));
}

// 5. Obstacles are 3-D: from above, every obstacle pixel is closer than any
// water pixel; from any pose, closer than the water along its own ray.
TEST(CameraRenderer, ObstacleTopsAreCloserThanTheWater) {
  const World world = mixed_world();
  const WorldSnapshot snapshot = world.at(2.0);
  const CameraRenderer renderer(quiet_config(), 1);
  const PinholeIntrinsics& k = renderer.config().intrinsics;
  {
    const RenderedFrame f = renderer.render(world, snapshot, nadir_camera_pose({5, 0, -30}, 0.0), 2.0, 0);
    double obstacle_max = -kInf, water_min = kInf;
    int obstacle_px = 0;
    for (int v = 0; v < k.height_px; ++v)
      for (int u = 0; u < k.width_px; ++u) {
        const double d = f.depth_m.at<float>(v, u);
        if (f.label.at<std::uint8_t>(v, u) == kLabelObstacle) {
          obstacle_max = std::max(obstacle_max, d);
          ++obstacle_px;
        } else {
          water_min = std::min(water_min, d);
        }
      }
    ASSERT_GT(obstacle_px, 1000);
    EXPECT_LT(obstacle_max, water_min);
  }
  const Eigen::Isometry3d T = tilted(nadir_camera_pose({-20, 0, -15}, 1.2), 0.9, 0.0);
  const RenderedFrame f = renderer.render(world, snapshot, T, 2.0, 0);
  int obstacle_px = 0;
  for (int v = 0; v < k.height_px; v += 2)
    for (int u = 0; u < k.width_px; u += 2) {
      if (f.label.at<std::uint8_t>(v, u) != kLabelObstacle) continue;
      ++obstacle_px;
      ASSERT_LT(f.depth_m.at<float>(v, u), water_depth(k, T, u, v)) << u << ", " << v;
    }
  EXPECT_GT(obstacle_px, 1000);
}

// The renderer's per-tile culling gives exactly WorldSnapshot::raycast's hits,
// also with prism corners behind the camera, rays to the sky and beyond range.
TEST(CameraRenderer, CulledRaycastAgreesWithWorldSnapshot) {
  const World world = mixed_world();
  CameraRendererConfig config = quiet_config();
  config.max_range_m = 150.0;
  const CameraRenderer renderer(config, 5);
  const PinholeIntrinsics& k = config.intrinsics;
  const double t_s = 5.0;
  const WorldSnapshot snapshot = world.at(t_s);
  const std::vector<Eigen::Isometry3d> poses = {
      nadir_camera_pose({0, 0, -30}, 0.0),
      tilted(nadir_camera_pose({10, -5, -40}, 2.0), 0.5, -0.3),
      tilted(nadir_camera_pose({0, -45, -12}, 1.57), 1.35, 0.0),  // to the horizon and beyond range
      tilted(nadir_camera_pose({-8, -4, -3}, 0.5), 1.2, 0.2),     // low, among the tall blocks
      tilted(nadir_camera_pose({20, 10, -8}, -2.5), 1.0, 0.6),
      tilted(nadir_camera_pose({0, -25, -4}, 0.0), 1.2,
             0.0),  // over the shoreline, which runs on behind
  };
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Isometry3d& T = poses[i];
    const RenderedFrame f = renderer.render(world, snapshot, T, t_s, 0);
    int mismatches = 0, obstacle_px = 0, missing_px = 0;
    for (int v = 0; v < k.height_px; ++v)
      for (int u = 0; u < k.width_px; ++u) {
        const Eigen::Vector3d d = pixel_ray_world(k, T, u, v);
        const auto hit = snapshot.raycast(T.translation(), d, config.max_range_m);
        const std::uint8_t label = hit && hit->obstacle >= 0 ? kLabelObstacle : kLabelWater;
        const double depth = hit ? hit->distance_m * d.dot(T.linear().col(2)) : kInf;
        const double got = f.depth_m.at<float>(v, u);
        const bool depth_ok = std::isinf(depth) ? std::isinf(got) : std::abs(got - depth) <= 1e-5 * depth;
        if (label != f.label.at<std::uint8_t>(v, u) || !depth_ok) ++mismatches;
        obstacle_px += label == kLabelObstacle;
        missing_px += !hit;
      }
    EXPECT_EQ(mismatches, 0) << "pose " << i;
    EXPECT_GT(obstacle_px, 0) << "pose " << i;
    if (i == 2) {
      EXPECT_GT(missing_px, 1000) << "pose " << i;
    }
  }
}

// Cast shadows, exactly: a water pixel is darker than without shadows iff
// the ray from its water point to the sun meets an obstacle, also for a
// caster outside the view whose shadow falls into it.
TEST(CameraRenderer, ObstaclesShadowTheWaterWhereTheSunIsBlocked) {
  World world = one_block({0, 0}, 6, 4, 5, 0.4);
  world.obstacles.push_back(  // east of the view (it spans about y = +-19 m); the low sun is in the east
      make_obstacle(ObstacleKind::kBlock, box_footprint({-5, 24}, 4, 4, 0.0), 6.0, {100, 100, 100}));
  CameraRendererConfig config = quiet_config();
  config.appearance.sun_azimuth_rad = 1.4;
  config.appearance.sun_elevation_rad = 0.35;
  config.appearance.cloud_shadow_strength = 0.0;
  config.appearance.wave_slope = 0.0;  // flat: the sun lights every unshadowed water pixel alike
  CameraRendererConfig unshadowed = config;
  unshadowed.appearance.cast_shadows = false;
  const WorldSnapshot snapshot = world.at(0);
  const Eigen::Isometry3d T = nadir_camera_pose({0, 0, -30}, 0.0);
  const RenderedFrame with = CameraRenderer(config, 1).render(world, snapshot, T, 0.0, 0);
  const RenderedFrame without = CameraRenderer(unshadowed, 1).render(world, snapshot, T, 0.0, 0);
  const Appearance& a = config.appearance;
  const Eigen::Vector3d sun(std::cos(a.sun_elevation_rad) * std::cos(a.sun_azimuth_rad),
                            std::cos(a.sun_elevation_rad) * std::sin(a.sun_azimuth_rad),
                            -std::sin(a.sun_elevation_rad));
  const PinholeIntrinsics& k = config.intrinsics;
  int shadowed = 0, wrong = 0, from_outside = 0;
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      if (with.label.at<std::uint8_t>(v, u) != kLabelWater) continue;
      const Eigen::Vector3d d = pixel_ray_world(k, T, u, v);
      const Eigen::Vector3d p = T.translation() + (-T.translation().z() / d.z()) * d;
      const auto blocker = snapshot.raycast_obstacles(p - Eigen::Vector3d(0, 0, 1e-6), sun, 1e3);
      const cv::Vec3b s = with.rgb.at<cv::Vec3b>(v, u), n = without.rgb.at<cv::Vec3b>(v, u);
      const int darker = (n[0] - s[0]) + (n[1] - s[1]) + (n[2] - s[2]);
      if (blocker) {
        ++shadowed;
        from_outside += blocker->obstacle == 1;
        wrong += darker < 15;
      } else {
        wrong += s != n;
      }
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(shadowed, 2000);
  EXPECT_GT(from_outside, 1000);
}

// Rays that meet nothing in range (the sky, water beyond max_range_m): depth
// +inf, label water.
TEST(CameraRenderer, NothingInRangeIsInfinitelyFarWater) {
  World world;  // water only
  CameraRendererConfig config = quiet_config();
  config.max_range_m = 100.0;
  const CameraRenderer renderer(config, 1);
  const PinholeIntrinsics& k = config.intrinsics;
  const Eigen::Isometry3d T = tilted(nadir_camera_pose({0, 0, -10}, 0.0), 1.4, 0.0);
  const RenderedFrame f = renderer.render(world, world.at(0), T, 0.0, 0);
  int far = 0;
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      const double expected = water_depth(k, T, u, v);
      const Eigen::Vector3d d = pixel_ray_world(k, T, u, v);
      const bool in_range = d.z() > 0.0 && -T.translation().z() / d.z() < config.max_range_m;
      ASSERT_EQ(f.label.at<std::uint8_t>(v, u), kLabelWater);
      if (in_range) {
        ASSERT_NEAR(f.depth_m.at<float>(v, u), expected, 1e-4 * expected);
      } else {
        ASSERT_TRUE(std::isinf(f.depth_m.at<float>(v, u)));
        ++far;
      }
    }
  EXPECT_GT(far, k.width_px * 10);  // the top rows at least
}

// The water's texture is fixed in the world: moving the camera by ten
// pixels' worth moves the image by ten pixels (with the view-dependent glint
// and reflection off). And the waves move in time.
TEST(CameraRenderer, WaterTextureIsFixedInTheWorldAndWavesMove) {
  World world;
  CameraRendererConfig config = quiet_config();
  config.appearance.vignetting = 0.0;
  config.appearance.glare_strength = 0.0;
  config.appearance.glare_halo_strength = 0.0;
  config.appearance.water_fresnel_f0 = 0.0;
  const CameraRenderer renderer(config, 2);
  const PinholeIntrinsics& k = config.intrinsics;
  constexpr double kAltitude_m = 30.0;
  constexpr int kShift_px = 10;
  const double shift_m = kShift_px * kAltitude_m / k.fx_px;
  const WorldSnapshot snapshot = world.at(0);
  const cv::Mat a = renderer.render(world, snapshot, nadir_camera_pose({3, 4, -kAltitude_m}, 0.0), 1.0, 0).rgb;
  const cv::Mat b =
      renderer.render(world, snapshot, nadir_camera_pose({3, 4 + shift_m, -kAltitude_m}, 0.0), 1.0, 0).rgb;
  const cv::Rect in_a(kShift_px, 0, k.width_px - kShift_px, k.height_px);
  const cv::Rect in_b(0, 0, k.width_px - kShift_px, k.height_px);
  EXPECT_LE(cv::norm(a(in_a), b(in_b), cv::NORM_INF), 1.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(a.reshape(1), mean, stddev);
  EXPECT_GT(stddev[0], 3.0);  // textured, not flat

  const CameraRenderer full(quiet_config(), 2);
  const Eigen::Isometry3d T = nadir_camera_pose({3, 4, -kAltitude_m}, 0.0);
  const cv::Mat now = full.render(world, snapshot, T, 1.0, 0).rgb;
  const cv::Mat later = full.render(world, snapshot, T, 1.5, 0).rgb;
  EXPECT_GT(cv::norm(now, later, cv::NORM_L1) / static_cast<double>(now.total()), 2.0);
}

// The glint is where the sun's mirror image is: on the sun's side.
TEST(CameraRenderer, SunGlareIsOnTheSunsSide) {
  World world;
  const auto brightness_east_minus_west = [&world](double sun_azimuth_rad) {
    CameraRendererConfig config = quiet_config();
    config.appearance.sun_azimuth_rad = sun_azimuth_rad;
    config.appearance.sun_elevation_rad = 1.2;
    config.appearance.cloud_shadow_strength = 0.0;
    const CameraRenderer renderer(config, 4);
    const cv::Mat rgb = renderer.render(world, world.at(0), nadir_camera_pose({0, 0, -30}, 0.0), 0.0, 0).rgb;
    const int half = rgb.cols / 2;
    const double west = cv::mean(rgb(cv::Rect(0, 0, half, rgb.rows)))[0];
    const double east = cv::mean(rgb(cv::Rect(half, 0, half, rgb.rows)))[0];
    return east - west;  // image x is east at yaw 0
  };
  EXPECT_GT(brightness_east_minus_west(kPi / 2), 5.0);
  EXPECT_LT(brightness_east_minus_west(-kPi / 2), -5.0);
}

TEST(CameraRenderer, NadirPoseAxesAndProjection) {
  const PinholeIntrinsics k;
  const Eigen::Isometry3d T = nadir_camera_pose({10, 20, -30}, 0.0);
  EXPECT_TRUE(T.linear().col(0).isApprox(Eigen::Vector3d::UnitY()));   // image x: east
  EXPECT_TRUE(T.linear().col(1).isApprox(-Eigen::Vector3d::UnitX()));  // image y: south
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));   // optical axis: down
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  const auto north = project_to_pixel(k, T, {16, 20, 0});
  const auto east = project_to_pixel(k, T, {10, 26, 0});
  ASSERT_TRUE(north && east);
  EXPECT_NEAR(north->x(), k.cx_px, 1e-9);
  EXPECT_NEAR(north->y(), k.cy_px - 6.0 * k.fy_px / 30.0, 1e-9);
  EXPECT_NEAR(east->x(), k.cx_px + 6.0 * k.fx_px / 30.0, 1e-9);
  EXPECT_FALSE(project_to_pixel(k, T, {10, 20, -40}));  // above the camera: behind it
  // Heading east: image up is east.
  const auto ahead = project_to_pixel(k, nadir_camera_pose({10, 20, -30}, kPi / 2), {10, 26, 0});
  EXPECT_NEAR(ahead->x(), k.cx_px, 1e-9);
  EXPECT_LT(ahead->y(), k.cy_px);
  // The ray through a projection comes back to the point.
  const Eigen::Isometry3d Tt = tilted(T, 0.3, -0.2);
  const Eigen::Vector3d p(14, 17, -1.5);
  const auto uv = project_to_pixel(k, Tt, p);
  ASSERT_TRUE(uv);
  const Eigen::Vector3d d = pixel_ray_world(k, Tt, uv->x(), uv->y());
  EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  EXPECT_TRUE(d.isApprox((p - Tt.translation()).normalized(), 1e-9));
}

TEST(CameraRenderer, RejectsBadConfigsAndMismatchedWorlds) {
  const auto with = [](auto edit) {
    CameraRendererConfig c;
    edit(c);
    return c;
  };
  EXPECT_THROW(CameraRenderer(with([](auto& c) { c.intrinsics.width_px = 0; }), 1), std::invalid_argument);
  EXPECT_THROW(CameraRenderer(with([](auto& c) { c.intrinsics.fx_px = 0; }), 1), std::invalid_argument);
  EXPECT_THROW(CameraRenderer(with([](auto& c) { c.max_range_m = 0; }), 1), std::invalid_argument);
  EXPECT_THROW(CameraRenderer(with([](auto& c) { c.tile_px = 0; }), 1), std::invalid_argument);
  EXPECT_THROW(CameraRenderer(with([](auto& c) { c.stereo_baseline_m = -0.1; }), 1), std::invalid_argument);
  const World world = mixed_world();
  const World empty;
  const CameraRenderer renderer(CameraRendererConfig{}, 1);
  EXPECT_THROW(renderer.render(empty, world.at(0), nadir_camera_pose({0, 0, -30}, 0), 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::sim
