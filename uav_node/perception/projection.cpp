#include "uav_node/perception/projection.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <limits>
#include <tuple>

namespace tandem::uav {

ProjectedPoints project_clusters(const cv::Mat& labels, const Frame& frame, const cv::Mat& depth_m,
                                 double min_depth_m, double max_range_m) {
  ProjectedPoints out;
  const core::PinholeIntrinsics& k = frame.intrinsics;
  const double sx = static_cast<double>(k.width_px) / labels.cols;
  const double sy = static_cast<double>(k.height_px) / labels.rows;
  const bool have_depth = !depth_m.empty();
  for (int r = 0; r < labels.rows; ++r) {
    const int* lr = labels.ptr<int>(r);
    // The full-size pixel at this mask row's centre.
    const int v = std::clamp(static_cast<int>(std::floor((r + 0.5) * sy)), 0, k.height_px - 1);
    for (int c = 0; c < labels.cols; ++c) {
      if (lr[c] <= 0) continue;
      const int u = std::clamp(static_cast<int>(std::floor((c + 0.5) * sx)), 0, k.width_px - 1);
      const float d = have_depth ? depth_m.at<float>(v, u) : std::numeric_limits<float>::quiet_NaN();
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
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    std::map<std::uint32_t, int> votes;
  };
  std::map<std::tuple<long, long, long>, Cell> cells;
  for (std::size_t i = 0; i < in.points_m.size(); ++i) {
    const Eigen::Vector3f& p = in.points_m[i];
    const auto key = std::make_tuple(static_cast<long>(std::floor(p.x() / voxel_m)),
                                     static_cast<long>(std::floor(p.y() / voxel_m)),
                                     static_cast<long>(std::floor(p.z() / voxel_m)));
    Cell& c = cells[key];
    c.sum += p.cast<double>();
    ++c.n;
    ++c.votes[in.cluster_ids[i]];
  }
  ProjectedPoints out;
  out.from_depth = in.from_depth;
  out.from_water_plane = in.from_water_plane;
  out.dropped = in.dropped;
  out.points_m.reserve(cells.size());
  out.cluster_ids.reserve(cells.size());
  for (const auto& [key, c] : cells) {
    out.points_m.push_back((c.sum / c.n).cast<float>());
    const auto best = std::max_element(c.votes.begin(), c.votes.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    out.cluster_ids.push_back(best->first);
  }
  return out;
}

}  // namespace tandem::uav
