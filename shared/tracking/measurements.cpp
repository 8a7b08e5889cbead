#include "shared/tracking/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "shared/tracking/polygon.hpp"

namespace tandem::tracking {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Running sums of one cluster's points, relative to its first point.
struct ClusterSums {
  std::uint32_t id = 0;
  Eigen::Vector2d ref = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_outer = Eigen::Matrix2d::Zero();
  std::size_t count = 0;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  // Filled in the second pass.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  double orientation = 0.0;
  double u_min = 0.0, u_max = 0.0, w_min = 0.0, w_max = 0.0;
  std::vector<int> edges_touched;

  void add(const Eigen::Vector2d& p) {
    if (count == 0) ref = p;
    const Eigen::Vector2d d = p - ref;
    sum += d;
    sum_outer += d * d.transpose();
    ++count;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Centroid and the major axis of the points' covariance.
  void finish_moments() {
    const double n = static_cast<double>(count);
    const Eigen::Vector2d mean = sum / n;
    centroid = ref + mean;
    const Eigen::Matrix2d cov = sum_outer / n - mean * mean.transpose();
    orientation = 0.5 * std::atan2(2.0 * cov(0, 1), cov(0, 0) - cov(1, 1));  // in (-pi/2, pi/2]
    if (orientation >= 0.5 * kPi) orientation -= kPi;
    axis = Eigen::Vector2d(std::cos(orientation), std::sin(orientation));
    u_min = w_min = std::numeric_limits<double>::infinity();
    u_max = w_max = -std::numeric_limits<double>::infinity();
  }
  void extend_extent(const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - centroid;
    const double u = d.dot(axis);
    const double w = axis.x() * d.y() - axis.y() * d.x();
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    w_min = std::min(w_min, w);
    w_max = std::max(w_max, w);
  }
};

bool finite(double v) { return std::isfinite(v); }

}  // namespace

const char* to_string(Source source) {
  switch (source) {
    case Source::kUavCamera:
      return "uav_camera";
    case Source::kUsvRange:
      return "usv_range";
    case Source::kGroundTruth:
      return "ground_truth";
  }
  return "unknown";
}

std::vector<std::string> MeasurementExtractor::rejection_reasons() {
  return {"cloud_non_finite_time",   "cloud_non_finite_point", "cloud_ids_mismatch",   "cloud_non_finite_region",
          "cluster_too_many_points", "cluster_too_large",      "scan_non_finite_time", "scan_non_finite_pose",
          "scan_bad_range",          "scan_too_many_beams"};
}

MeasurementExtractor::MeasurementExtractor(const MeasurementConfig& config)
    : config_(config), rejections_(rejection_reasons()) {}

std::vector<Measurement> MeasurementExtractor::refuse(const char* reason) {
  rejections_.count(reason);
  last_refused_ = true;
  return {};
}

std::vector<Measurement> MeasurementExtractor::from_cloud(const Cloud& cloud) {
  last_refused_ = false;
  std::vector<Measurement> out;
  if (!finite(cloud.t_s)) return refuse("cloud_non_finite_time");
  if (cloud.cluster_ids.size() != cloud.points_m.size()) return refuse("cloud_ids_mismatch");
  if (!all_finite(cloud.observed_region_m)) return refuse("cloud_non_finite_region");

  // First pass: sums per cluster (points of one cluster usually come together).
  std::vector<ClusterSums> clusters;
  std::unordered_map<std::uint32_t, std::uint32_t> slot_of;
  std::vector<std::uint32_t> slot(cloud.points_m.size());
  std::uint32_t last_id = 0, last_slot = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    const Eigen::Vector2d& p = cloud.points_m[i];
    if (!p.allFinite()) return refuse("cloud_non_finite_point");
    const std::uint32_t id = cloud.cluster_ids[i];
    if (last_slot == std::numeric_limits<std::uint32_t>::max() || id != last_id) {
      const auto [it, inserted] = slot_of.emplace(id, static_cast<std::uint32_t>(clusters.size()));
      if (inserted) {
        clusters.emplace_back();
        clusters.back().id = id;
      }
      last_id = id;
      last_slot = it->second;
    }
    slot[i] = last_slot;
    clusters[last_slot].add(p);
  }
  for (auto& c : clusters) c.finish_moments();

  // Which region edges can come within the margin of which cluster.
  const auto& region = cloud.observed_region_m;
  const bool has_region = region.size() >= 3;
  const double margin = config_.truncation_margin_m;
  std::vector<std::vector<int>> near_edges(clusters.size());
  if (has_region) {
    for (std::size_t e = 0; e < region.size(); ++e) {
      const Eigen::Vector2d& a = region[e];
      const Eigen::Vector2d& b = region[(e + 1) % region.size()];
      const Eigen::Vector2d lo = a.cwiseMin(b).array() - margin;
      const Eigen::Vector2d hi = a.cwiseMax(b).array() + margin;
      for (std::size_t k = 0; k < clusters.size(); ++k) {
        const auto& c = clusters[k];
        if ((c.hi.array() >= lo.array()).all() && (c.lo.array() <= hi.array()).all()) {
          near_edges[k].push_back(static_cast<int>(e));
        }
      }
    }
  }

  // Second pass: extent along the principal axes, and truncation.
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    ClusterSums& c = clusters[slot[i]];
    const Eigen::Vector2d& p = cloud.points_m[i];
    c.extend_extent(p);
    for (const int e : near_edges[slot[i]]) {
      const Eigen::Vector2d& a = region[static_cast<std::size_t>(e)];
      const Eigen::Vector2d& b = region[(static_cast<std::size_t>(e) + 1) % region.size()];
      const Eigen::Vector2d ab = b - a;
      const double len2 = ab.squaredNorm();
      const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + s * ab - p).norm() <= margin &&
          std::find(c.edges_touched.begin(), c.edges_touched.end(), e) == c.edges_touched.end()) {
        c.edges_touched.push_back(e);
      }
    }
  }

  std::sort(clusters.begin(), clusters.end(), [](const ClusterSums& a, const ClusterSums& b) { return a.id < b.id; });
  const double s_c = config_.cloud_position_stddev_m;
  const double s_t = config_.truncation_stddev_m;
  for (const auto& c : clusters) {
    if (c.count < config_.min_cluster_points) continue;
    if (c.count > config_.max_cluster_points) {
      rejections_.count("cluster_too_many_points");
      continue;
    }
    Measurement m;
    m.length_m = c.u_max - c.u_min;
    m.width_m = c.w_max - c.w_min;
    if (!(m.length_m <= config_.max_extent_m)) {
      rejections_.count("cluster_too_large");
      continue;
    }
    m.position_m = c.centroid;
    m.orientation_rad = c.orientation;
    m.has_extent = true;
    m.covariance_m2 = s_c * s_c * Eigen::Matrix2d::Identity();
    if (!c.edges_touched.empty()) {
      m.truncated = true;
      Eigen::Vector2d n_sum = Eigen::Vector2d::Zero();
      for (const int e : c.edges_touched) {
        const Eigen::Vector2d n = outward_normal(region, e);
        m.covariance_m2 += s_t * s_t * n * n.transpose();
        n_sum += n;
      }
      m.truncation_normal = n_sum.norm() > 1e-9 ? Eigen::Vector2d(n_sum.normalized()) : Eigen::Vector2d::Zero();
    }
    m.point_count = c.count;
    m.t_s = cloud.t_s;
    m.source = cloud.source;
    m.cluster_id = c.id;
    out.push_back(m);
  }
  return out;
}

std::vector<Measurement> MeasurementExtractor::from_scan(const Scan& scan) {
  last_refused_ = false;
  std::vector<Measurement> out;
  if (!finite(scan.t_s)) return refuse("scan_non_finite_time");
  if (!scan.origin_m.allFinite() || !finite(scan.heading_rad) || !finite(scan.angle_min_rad) ||
      !finite(scan.angle_increment_rad) || !finite(scan.range_min_m) || !finite(scan.range_max_m)) {
    return refuse("scan_non_finite_pose");
  }
  if (scan.ranges_m.size() > config_.max_scan_beams) return refuse("scan_too_many_beams");
  for (const float r : scan.ranges_m) {
    if (std::isnan(r) || r < 0.0f) return refuse("scan_bad_range");
  }
  std::vector<Eigen::Vector2d> segment;
  std::size_t first_beam = 0, last_beam = 0;
  std::uint32_t index = 0;
  const std::size_t beams = scan.ranges_m.size();
  const auto range_of = [&](std::size_t i) {  // a return's range, or +inf
    const double r = scan.ranges_m[i];
    return std::isfinite(r) && r <= scan.range_max_m && r >= scan.range_min_m ? r
                                                                              : std::numeric_limits<double>::infinity();
  };
  // A segment's end is cut when it is the field of view's edge, or when the
  // beam beside it returns nearer (something in front hides the rest).
  const auto cut_beside = [&](std::size_t end, bool before) {
    if (before ? end == 0 : end + 1 >= beams) return true;
    const double beside = range_of(before ? end - 1 : end + 1);
    return std::isfinite(beside) && beside < range_of(end) - config_.scan_gap_m;
  };
  const double s = config_.scan_position_stddev_m;
  auto flush = [&]() {
    if (segment.size() >= std::max<std::size_t>(config_.scan_min_returns, 1)) {
      ClusterSums c;
      for (const auto& p : segment) c.add(p);
      c.finish_moments();
      for (const auto& p : segment) c.extend_extent(p);
      Measurement m;
      const Eigen::Vector2d ray = c.centroid - scan.origin_m;
      const Eigen::Vector2d u = ray.norm() > 1e-9 ? Eigen::Vector2d(ray.normalized()) : Eigen::Vector2d::UnitX();
      m.position_m = c.centroid + config_.scan_depth_offset_m * u;
      m.covariance_m2 = s * s * Eigen::Matrix2d::Identity() +
                        config_.scan_depth_stddev_m * config_.scan_depth_stddev_m * u * u.transpose();
      m.length_m = c.u_max - c.u_min;
      m.width_m = c.w_max - c.w_min;
      m.orientation_rad = c.orientation;
      m.has_extent = false;  // one side only
      // Cut ends: the rest of the object is hidden beyond them, along the
      // scan's tangent; more noise that way, as for a truncated cloud cluster.
      const Eigen::Vector2d tangent(-u.y(), u.x());  // towards increasing beam angle
      const bool cut_low = cut_beside(first_beam, true), cut_high = cut_beside(last_beam, false);
      if (cut_low || cut_high) {
        const double st = config_.truncation_stddev_m;
        m.truncated = true;
        m.covariance_m2 += st * st * tangent * tangent.transpose();
        m.truncation_normal = cut_low && cut_high ? Eigen::Vector2d::Zero()
                                                  : Eigen::Vector2d(cut_high ? tangent : Eigen::Vector2d(-tangent));
      }
      m.point_count = segment.size();
      m.t_s = scan.t_s;
      m.source = Source::kUsvRange;
      m.cluster_id = index++;
      if (m.length_m <= config_.max_extent_m) {
        out.push_back(m);
      } else {
        rejections_.count("cluster_too_large");
      }
    }
    segment.clear();
  };
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r > scan.range_max_m || r < scan.range_min_m) {
      flush();
      continue;
    }
    const double a = scan.heading_rad + scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector2d p = scan.origin_m + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (!segment.empty() && (p - segment.back()).norm() > config_.scan_gap_m) flush();
    if (segment.empty()) first_beam = i;
    last_beam = i;
    segment.push_back(p);
  }
  flush();
  return out;
}

std::vector<Eigen::Vector2d> scan_observed_region(const Scan& scan) {
  std::vector<Eigen::Vector2d> region;
  if (scan.ranges_m.size() < 2 || !scan.origin_m.allFinite() || !std::isfinite(scan.heading_rad) ||
      !std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      !std::isfinite(scan.range_max_m)) {
    return region;
  }
  region.reserve(scan.ranges_m.size() + 1);
  region.push_back(scan.origin_m);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    double r = scan.ranges_m[i];
    if (std::isnan(r) || r < 0.0) return {};
    if (!std::isfinite(r) || r > scan.range_max_m) r = scan.range_max_m;
    if (r < scan.range_min_m) r = scan.range_min_m;  // too near to measure: seen up to range_min_m only
    const double a = scan.heading_rad + scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    region.push_back(scan.origin_m + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return region;
}

}  // namespace tandem::tracking
