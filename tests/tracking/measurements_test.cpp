#include "shared/tracking/measurements.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace tandem::tracking {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Points on a 0.25 m lattice filling a length x width box centred at c,
// its long side at angle yaw, tagged `id`.
void add_box(Cloud& cloud, const Eigen::Vector2d& c, double length, double width, double yaw, std::uint32_t id) {
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), w(-std::sin(yaw), std::cos(yaw));
  for (double a = -0.5 * length; a <= 0.5 * length + 1e-9; a += 0.25) {
    for (double b = -0.5 * width; b <= 0.5 * width + 1e-9; b += 0.25) {
      cloud.points_m.push_back(c + a * u + b * w);
      cloud.cluster_ids.push_back(id);
    }
  }
}

std::vector<Eigen::Vector2d> square(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

TEST(Measurements, OneMeasurementPerClusterWithItsCentroidAndOrientedExtent) {
  Cloud cloud;
  cloud.t_s = 12.5;
  cloud.source = Source::kUavCamera;
  cloud.observed_region_m = square(0, 0, 100, 100);
  add_box(cloud, {30, 40}, 12.0, 4.0, 0.6, 7);
  add_box(cloud, {70, 60}, 5.0, 2.0, -1.2, 3);
  MeasurementExtractor x;
  const auto m = x.from_cloud(cloud);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].cluster_id, 3u);  // by increasing id
  EXPECT_EQ(m[1].cluster_id, 7u);
  EXPECT_NEAR((m[1].position_m - Eigen::Vector2d(30, 40)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(m[1].length_m, 12.0, 1e-6);
  EXPECT_NEAR(m[1].width_m, 4.0, 1e-6);
  EXPECT_NEAR(m[1].orientation_rad, 0.6, 1e-6);
  EXPECT_NEAR(m[0].orientation_rad, -1.2, 1e-6);
  EXPECT_NEAR(m[0].length_m, 5.0, 1e-6);
  EXPECT_EQ(m[1].point_count, 49u * 17u);
  EXPECT_TRUE(m[1].has_extent);
  EXPECT_FALSE(m[1].truncated);
  EXPECT_DOUBLE_EQ(m[1].t_s, 12.5);
  EXPECT_EQ(m[1].source, Source::kUavCamera);
  EXPECT_NEAR(m[1].covariance_m2(0, 0), 1.0, 1e-12);  // the default 1 m
  EXPECT_FALSE(x.last_refused());
  EXPECT_EQ(x.rejections().total(), 0u);
}

TEST(Measurements, AnAxisPastHalfATurnIsFoldedIntoMinusToPlusHalfPi) {
  Cloud cloud;
  add_box(cloud, {0, 0}, 10.0, 2.0, 2.0, 1);  // the axis at 2 rad is the axis at 2 - pi
  const auto m = MeasurementExtractor().from_cloud(cloud);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].orientation_rad, 2.0 - M_PI, 1e-6);
}

TEST(Measurements, AClusterAtTheRegionsEdgeIsTruncatedWithNoiseAlongTheEdgesNormal) {
  Cloud cloud;
  cloud.observed_region_m = square(0, 0, 50, 50);
  // Only the part with x <= 50 of a 10 m boat centred at x = 50 is in view.
  for (double x = 45.0; x <= 50.0 + 1e-9; x += 0.25) {
    for (double y = 19.0; y <= 21.0 + 1e-9; y += 0.25) {
      cloud.points_m.emplace_back(x, y);
      cloud.cluster_ids.push_back(1);
    }
  }
  add_box(cloud, {25, 25}, 6.0, 2.0, 0.0, 2);  // well inside
  MeasurementConfig config;
  config.truncation_stddev_m = 4.0;
  const auto m = MeasurementExtractor(config).from_cloud(cloud);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_TRUE(m[0].truncated);
  EXPECT_NEAR(m[0].truncation_normal.x(), 1.0, 1e-12);  // out of the region: +x
  EXPECT_NEAR(m[0].truncation_normal.y(), 0.0, 1e-12);
  EXPECT_NEAR(m[0].covariance_m2(0, 0), 1.0 + 16.0, 1e-9);  // inflated along x only
  EXPECT_NEAR(m[0].covariance_m2(1, 1), 1.0, 1e-9);
  EXPECT_FALSE(m[1].truncated);
  EXPECT_NEAR(m[1].covariance_m2(0, 0), 1.0, 1e-9);
}

TEST(Measurements, BadCloudsAreRefusedAndCountedByReason) {
  MeasurementConfig config;
  config.max_cluster_points = 50;
  MeasurementExtractor x(config);
  Cloud good;
  good.t_s = 1.0;
  add_box(good, {10, 10}, 1.0, 1.0, 0.0, 1);  // 25 points
  ASSERT_EQ(x.from_cloud(good).size(), 1u);

  Cloud c = good;
  c.points_m[3].x() = kNan;
  EXPECT_TRUE(x.from_cloud(c).empty());
  EXPECT_TRUE(x.last_refused());
  c = good;
  c.cluster_ids.pop_back();
  EXPECT_TRUE(x.from_cloud(c).empty());
  c = good;
  c.t_s = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(x.from_cloud(c).empty());
  c = good;
  c.observed_region_m = {{0, 0}, {kNan, 0}, {1, 1}};
  EXPECT_TRUE(x.from_cloud(c).empty());
  // One cluster too big, one too long, one fine: only the fine one.
  c = good;
  add_box(c, {30, 30}, 4.0, 4.0, 0.0, 2);  // 289 points > 50
  for (int i = 0; i <= 40; ++i) {          // a 500 m line
    c.points_m.emplace_back(100.0 + 12.5 * i, 0.0);
    c.cluster_ids.push_back(3);
  }
  const auto m = x.from_cloud(c);
  EXPECT_FALSE(x.last_refused());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].cluster_id, 1u);

  const auto counts = x.rejections().counts();
  EXPECT_EQ(counts.at("cloud_non_finite_point"), 1u);
  EXPECT_EQ(counts.at("cloud_ids_mismatch"), 1u);
  EXPECT_EQ(counts.at("cloud_non_finite_time"), 1u);
  EXPECT_EQ(counts.at("cloud_non_finite_region"), 1u);
  EXPECT_EQ(counts.at("cluster_too_many_points"), 1u);
  EXPECT_EQ(counts.at("cluster_too_large"), 1u);
  EXPECT_EQ(x.rejections().total(), 6u);
}

TEST(Measurements, TheDefaultClusterLimitIsAHundredThousandPoints) {
  Cloud c;
  for (int i = 0; i < 100001; ++i) {
    c.points_m.emplace_back(0.001 * i, 0.0);
    c.cluster_ids.push_back(5);
  }
  MeasurementExtractor x;
  EXPECT_TRUE(x.from_cloud(c).empty());
  EXPECT_EQ(x.rejections().counts().at("cluster_too_many_points"), 1u);
  c.points_m.pop_back();
  c.cluster_ids.pop_back();
  EXPECT_EQ(x.from_cloud(c).size(), 1u);
}

// A scan from the origin heading north, beams every degree over +-90 deg.
Scan scan_with(const std::function<float(double)>& range_at_bearing) {
  Scan s;
  s.t_s = 3.0;
  s.origin_m = Eigen::Vector2d(0, 0);
  s.heading_rad = 0.0;
  s.angle_min_rad = -M_PI / 2;
  s.angle_increment_rad = M_PI / 180.0;
  s.range_min_m = 0.5;
  s.range_max_m = 40.0;
  for (int i = 0; i <= 180; ++i) s.ranges_m.push_back(range_at_bearing(s.angle_min_rad + i * s.angle_increment_rad));
  return s;
}

TEST(Measurements, ConsecutiveScanReturnsMakeOneSegmentEach) {
  const float inf = std::numeric_limits<float>::infinity();
  const Scan s = scan_with([&](double a) -> float {
    const double deg = a * 180.0 / M_PI;
    if (deg >= -10.5 && deg <= -3.5) return 20.0f;  // 7 beams at 20 m
    if (deg >= 4.5 && deg <= 8.5) return 30.0f;     // 4 beams at 30 m
    if (deg >= 59.5 && deg <= 60.5) return 10.0f;   // a single return: dropped
    return inf;
  });
  MeasurementExtractor x;
  const auto m = x.from_scan(s);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].source, Source::kUsvRange);
  EXPECT_FALSE(m[0].has_extent);
  EXPECT_EQ(m[0].point_count, 7u);
  EXPECT_EQ(m[1].point_count, 4u);
  // The near side at 20 m, the centroid put 1.5 m behind it along the beam.
  EXPECT_NEAR(m[0].position_m.norm(), 21.5, 0.1);
  EXPECT_NEAR(std::atan2(m[0].position_m.y(), m[0].position_m.x()), -7.0 * M_PI / 180.0, 1e-6);
  const Eigen::Vector2d along = m[0].position_m.normalized(), across(-along.y(), along.x());
  EXPECT_NEAR(along.dot(m[0].covariance_m2 * along), 1.5 * 1.5 + 3.0 * 3.0, 1e-9);
  EXPECT_NEAR(across.dot(m[0].covariance_m2 * across), 1.5 * 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(m[0].t_s, 3.0);
  // The region: the sensor plus one vertex per beam, cut at each return.
  const auto region = scan_observed_region(s);
  ASSERT_EQ(region.size(), 182u);
  EXPECT_EQ(region[0], Eigen::Vector2d(0, 0));
  EXPECT_NEAR(region[1 + 90].norm(), 40.0, 1e-9);  // straight ahead: nothing, to range_max
  EXPECT_NEAR(region[1 + 83].norm(), 20.0, 1e-5);  // -7 deg: the return
}

TEST(Measurements, AGapBetweenReturnsSplitsASegment) {
  // Beams from -10 to +10 deg: 20 m, except 35 m from +1 to +10 (a step of 15 m).
  const Scan s = scan_with([](double a) -> float {
    const double deg = a * 180.0 / M_PI;
    if (deg < -10.5 || deg > 10.5) return std::numeric_limits<float>::infinity();
    return deg > 0.5 ? 35.0f : 20.0f;
  });
  const auto m = MeasurementExtractor().from_scan(s);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].point_count, 11u);
  EXPECT_EQ(m[1].point_count, 10u);
  // The near one is whole; the far one is hidden at its low-angle end by the
  // near one: truncated, with more noise along the scan's tangent.
  EXPECT_FALSE(m[0].truncated);
  ASSERT_TRUE(m[1].truncated);
  const Eigen::Vector2d along = m[1].position_m.normalized(), tangent(-along.y(), along.x());
  EXPECT_NEAR(m[1].truncation_normal.dot(-tangent), 1.0, 1e-9);
  EXPECT_NEAR(tangent.dot(m[1].covariance_m2 * tangent), 1.5 * 1.5 + 4.0 * 4.0, 1e-9);
  const Eigen::Vector2d tangent0(-m[0].position_m.normalized().y(), m[0].position_m.normalized().x());
  EXPECT_NEAR(tangent0.dot(m[0].covariance_m2 * tangent0), 1.5 * 1.5, 1e-9);
}

TEST(Measurements, BadScansAreRefusedAndCountedByReason) {
  MeasurementExtractor x;
  const Scan good = scan_with([](double) { return 10.0f; });
  EXPECT_EQ(x.from_scan(good).size(), 1u);
  Scan s = good;
  s.ranges_m[10] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(x.from_scan(s).empty());
  EXPECT_TRUE(scan_observed_region(s).empty());
  s = good;
  s.ranges_m[10] = -1.0f;
  EXPECT_TRUE(x.from_scan(s).empty());
  s = good;
  s.heading_rad = kNan;
  EXPECT_TRUE(x.from_scan(s).empty());
  s = good;
  s.t_s = kNan;
  EXPECT_TRUE(x.from_scan(s).empty());
  const auto counts = x.rejections().counts();
  EXPECT_EQ(counts.at("scan_bad_range"), 2u);
  EXPECT_EQ(counts.at("scan_non_finite_pose"), 1u);
  EXPECT_EQ(counts.at("scan_non_finite_time"), 1u);
  EXPECT_EQ(x.rejections().total(), 4u);
}

}  // namespace
}  // namespace tandem::tracking
