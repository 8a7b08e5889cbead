// What the tracker is fed: one Measurement per obstacle cluster of a cloud
// (the UAV's segmented camera image projected to the water, or the
// simulator's true obstacles), and one per group of consecutive returns of
// the USV's range scan.
//
// Frames and units: the world plane, x north, y east (NED without z),
// metres; angles from x towards y, radians; times in seconds of the mission
// clock (the integrator converts message stamps, e.g. stamp_ns * 1e-9).
//
// No DDS types: the integrator fills Cloud from an ObstacleCloud message
// (points_xyz_m -> points_m, dropping z; cluster_ids as they are;
// observed_region_xy_m -> observed_region_m; header stamp -> t_s; source) and
// Scan from a RangeScan (origin_x_m, origin_y_m, heading_rad, angle_min_rad,
// angle_increment_rad, range_min_m, range_max_m, ranges_m, stamp).
//
// Bad input is refused and counted by reason (MeasurementExtractor::rejections):
//   whole cloud:  "cloud_non_finite_time", "cloud_non_finite_point",
//                 "cloud_ids_mismatch" (not one id per point),
//                 "cloud_non_finite_region"
//   one cluster:  "cluster_too_many_points" (> max_cluster_points),
//                 "cluster_too_large" (extent > max_extent_m)
//   whole scan:   "scan_non_finite_time", "scan_non_finite_pose" (origin,
//                 heading, angles, range limits), "scan_bad_range" (NaN or
//                 negative), "scan_too_many_beams" (> max_scan_beams)
// A refused cloud or scan yields no measurements (and the tracker should not
// be updated with its region: nothing trustworthy was seen).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "shared/core/rejection_counter.hpp"

namespace tandem::tracking {

// Where a measurement came from (the ObstacleCloud's ObstacleSource, and the scan).
enum class Source : std::uint8_t { kUavCamera = 0, kUsvRange = 1, kGroundTruth = 2 };
const char* to_string(Source source);
// Track::sources is a bit set of these.
constexpr std::uint32_t source_bit(Source source) { return 1u << static_cast<unsigned>(source); }

struct Measurement {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();         // the cluster's centroid
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();  // its noise (R), symmetric positive definite
  // Oriented extent from the points' principal axes: length along the major
  // axis, width across it, orientation of the major axis in [-pi/2, pi/2)
  // (an axis: theta and theta + pi are the same). has_extent false: not
  // meaningful (a range scan sees one side only).
  double length_m = 0.0;
  double width_m = 0.0;
  double orientation_rad = 0.0;
  bool has_extent = false;
  // The cluster reaches the observed region's edge: part of the object may
  // lie outside the view, so the centroid is displaced towards the inside
  // and the extent is a lower bound. The covariance is then inflated along
  // truncation_normal (unit, pointing out of the region).
  bool truncated = false;
  Eigen::Vector2d truncation_normal = Eigen::Vector2d::Zero();
  std::size_t point_count = 0;
  double t_s = 0.0;
  Source source = Source::kUavCamera;
  std::uint32_t cluster_id = 0;  // the cloud's cluster id; for a scan, the segment's index in it
};

struct Cloud {
  double t_s = 0.0;
  Source source = Source::kUavCamera;
  std::vector<Eigen::Vector2d> points_m;           // world x, y
  std::vector<std::uint32_t> cluster_ids;          // one per point: its connected component
  std::vector<Eigen::Vector2d> observed_region_m;  // polygon of the water the sensor saw; empty: unknown
};

struct Scan {
  double t_s = 0.0;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // the sensor
  double heading_rad = 0.0;                            // the beam at angle 0
  double angle_min_rad = 0.0;                          // first beam, relative to heading_rad
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;  // one per beam; +inf (or > range_max_m): no return
};

struct MeasurementConfig {
  // Refusals.
  std::size_t max_cluster_points = 100000;  // a cluster with more points is refused (a broken producer)
  double max_extent_m = 400.0;              // a cluster longer than this is refused (no vessel is)
  std::size_t max_scan_beams = 100000;
  std::size_t min_cluster_points = 1;  // smaller clusters are dropped silently (specks)
  // Camera clusters.
  // Centroid noise per axis: the projection error of the UAV's pose and the
  // segmentation. 1 m: sim_node's attitude sway of 0.03 rad at 30 m moves a
  // whole cloud by about 0.9 m (a smaller value makes the gate too tight
  // for such clouds and tracks break up).
  double cloud_position_stddev_m = 1.0;
  // A cluster with a point this close to the observed region's edge is
  // truncated (about two of the cloud's point spacings).
  double truncation_margin_m = 0.75;
  // Extra centroid noise along the edge's normal for a truncated cluster:
  // about the half length of a vessel of which an unknown part is out of view.
  double truncation_stddev_m = 4.0;
  // Range scans.
  double scan_gap_m = 1.5;              // consecutive returns further apart start a new segment
  std::size_t scan_min_returns = 2;     // shorter segments are dropped (spray, single-beam noise)
  double scan_position_stddev_m = 1.5;  // the returns' centroid, each axis
  // A scan sees the near side only: the object's centroid lies behind it,
  // by half its depth along the beam (1.5 m for a 3 m wide boat seen
  // abeam, 7 m for a 14 m ferry seen end on). The measurement is moved this
  // far away from the sensor and given this much more noise along the beam.
  double scan_depth_offset_m = 1.5;
  double scan_depth_stddev_m = 3.0;
};

// Turns clouds and scans into measurements. Not thread-safe (one caller);
// rejections() may be read from another thread.
class MeasurementExtractor {
 public:
  explicit MeasurementExtractor(const MeasurementConfig& config = MeasurementConfig{});

  // One measurement per accepted cluster of the cloud, in increasing
  // cluster id order; empty when the cloud is refused (counted).
  std::vector<Measurement> from_cloud(const Cloud& cloud);
  // One measurement per segment of consecutive returns; empty when refused.
  std::vector<Measurement> from_scan(const Scan& scan);
  // Whether the last from_cloud / from_scan refused the whole input.
  bool last_refused() const { return last_refused_; }

  const core::RejectionCounter& rejections() const { return rejections_; }
  const MeasurementConfig& config() const { return config_; }

  // Every reason this extractor counts (all start at zero).
  static std::vector<std::string> rejection_reasons();

 private:
  std::vector<Measurement> refuse(const char* reason);
  MeasurementConfig config_;
  core::RejectionCounter rejections_;
  bool last_refused_ = false;
};

// The region a scan saw: the sensor's position and, per beam, the end of
// the beam (its return, or range_max_m without one), as a polygon. Objects
// behind a return are outside it (hidden). Empty for a scan with fewer
// than two beams or with non-finite values.
std::vector<Eigen::Vector2d> scan_observed_region(const Scan& scan);

}  // namespace tandem::tracking
