#include "uav_node/perception/projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace tandem::uav {

cv::Mat depth_at_mask(const cv::Mat& depth_full_m, const cv::Size& mask_size) {
  cv::Mat out(mask_size, CV_32FC1);
  const double sx = static_cast<double>(depth_full_m.cols) / mask_size.width;
  const double sy = static_cast<double>(depth_full_m.rows) / mask_size.height;
  for (int r = 0; r < mask_size.height; ++r) {
    const int v = std::clamp(static_cast<int>(std::floor(r * sy)), 0, depth_full_m.rows - 1);
    const float* in = depth_full_m.ptr<float>(v);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < mask_size.width; ++c) {
      o[c] = in[std::clamp(static_cast<int>(std::floor(c * sx)), 0, depth_full_m.cols - 1)];
    }
  }
  return out;
}

cv::Mat expansion_depth(const cv::Mat& raw_mask, const cv::Mat& expanded_mask, const cv::Mat& depth_m, int radius_px,
                        double jump_m) {
  constexpr float kFar = std::numeric_limits<float>::max();
  cv::Mat obstacle(depth_m.size(), CV_32FC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* d = depth_m.ptr<float>(r);
    const std::uint8_t* m = raw_mask.ptr<std::uint8_t>(r);
    float* o = obstacle.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; ++c) o[c] = (m[c] != 0 && std::isfinite(d[c])) ? d[c] : kFar;
  }
  cv::Mat nearest;  // local minimum of the obstacle depths
  const int k = 2 * (radius_px + 1) + 1;
  cv::erode(obstacle, nearest, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  cv::Mat out = depth_m.clone();
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* d = depth_m.ptr<float>(r);
    const float* n = nearest.ptr<float>(r);
    const std::uint8_t* raw = raw_mask.ptr<std::uint8_t>(r);
    const std::uint8_t* grown = expanded_mask.ptr<std::uint8_t>(r);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      if (n[c] == kFar || grown[c] == 0) continue;
      const bool ring = raw[c] == 0;
      const bool silhouette = !std::isfinite(d[c]) || d[c] - n[c] > jump_m;
      if (ring || silhouette) o[c] = n[c];
    }
  }
  return out;
}

ProjectedPoints project_clusters(const cv::Mat& labels, const Frame& frame, const cv::Mat& depth_m, double min_depth_m,
                                 double max_range_m) {
  ProjectedPoints out;
  const core::PinholeIntrinsics& k = frame.intrinsics;
  const double sx = static_cast<double>(k.width_px) / labels.cols;
  const double sy = static_cast<double>(k.height_px) / labels.rows;
  const bool have_depth = !depth_m.empty();
  const bool at_mask_size = have_depth && depth_m.size() == labels.size();
  for (int r = 0; r < labels.rows; ++r) {
    const int* lr = labels.ptr<int>(r);
    // The full-size pixel this mask row's labels were sampled at (see the header).
    const int v = std::clamp(static_cast<int>(std::floor(r * sy)), 0, k.height_px - 1);
    for (int c = 0; c < labels.cols; ++c) {
      if (lr[c] <= 0) continue;
      const int u = std::clamp(static_cast<int>(std::floor(c * sx)), 0, k.width_px - 1);
      const float d = !have_depth    ? std::numeric_limits<float>::quiet_NaN()
                      : at_mask_size ? depth_m.at<float>(r, c)
                                     : depth_m.at<float>(v, u);
      Eigen::Vector3d p;
      if (std::isfinite(d) && d >= min_depth_m && d <= max_range_m) {
        p = core::back_project(k, frame.T_world_camera, u, v, d);
        ++out.from_depth;
      } else if (const auto w = core::water_plane_point(k, frame.T_world_camera, u, v, max_range_m)) {
        p = *w;
        ++out.from_water_plane;
      } else {
        ++out.dropped;
        continue;
      }
      out.points_m.push_back(p.cast<float>());
      out.cluster_ids.push_back(static_cast<std::uint32_t>(lr[c]));
    }
  }
  return out;
}

ProjectedPoints voxel_downsample(const ProjectedPoints& in, double voxel_m) {
  if (!(voxel_m > 0.0)) return in;
  // Voxel index packed into 64 bits (21 bits per axis: +-1e6 voxels).
  constexpr std::int64_t kOffset = 1 << 20;
  auto key_of = [voxel_m](const Eigen::Vector3f& p) {
    auto axis = [voxel_m](float v) {
      return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(v / voxel_m)) + kOffset, 0,
                                      (std::int64_t{1} << 21) - 1);
    };
    return (axis(p.x()) << 42) | (axis(p.y()) << 21) | axis(p.z());
  };
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    std::vector<std::pair<std::uint32_t, int>> votes;  // cluster, points
  };
  std::unordered_map<std::int64_t, Cell> cells;
  cells.reserve(in.points_m.size() / 4 + 16);
  for (std::size_t i = 0; i < in.points_m.size(); ++i) {
    Cell& c = cells[key_of(in.points_m[i])];
    c.sum += in.points_m[i].cast<double>();
    ++c.n;
    auto it = std::find_if(c.votes.begin(), c.votes.end(), [&](const auto& v) { return v.first == in.cluster_ids[i]; });
    if (it == c.votes.end()) {
      c.votes.emplace_back(in.cluster_ids[i], 1);
    } else {
      ++it->second;
    }
  }
  std::vector<std::int64_t> keys;
  keys.reserve(cells.size());
  for (const auto& kv : cells) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());  // deterministic order
  ProjectedPoints out;
  out.from_depth = in.from_depth;
  out.from_water_plane = in.from_water_plane;
  out.dropped = in.dropped;
  out.points_m.reserve(keys.size());
  out.cluster_ids.reserve(keys.size());
  for (std::int64_t k : keys) {
    const Cell& c = cells[k];
    out.points_m.push_back((c.sum / c.n).cast<float>());
    // The most votes; ties to the smaller cluster id.
    std::pair<std::uint32_t, int> best = c.votes.front();
    for (const auto& v : c.votes) {
      if (v.second > best.second || (v.second == best.second && v.first < best.first)) best = v;
    }
    out.cluster_ids.push_back(best.first);
  }
  return out;
}

}  // namespace tandem::uav
