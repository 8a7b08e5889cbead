// From obstacle pixels to world points (the paper's equation): for pixel
// (u, v) with depth s along the optical axis,
//   p_world = T_world_camera * (s K^-1 [u v 1]^T),  T_world_camera = T_world_uav * T_uav_camera,
// and where the depth is missing the pixel's ray meets the water plane z = 0
// (exact for a flat sea). Then a voxel grid thins the points, each voxel
// keeping the cluster most of its points came from.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "uav_node/perception/frame.hpp"

namespace tandem::uav {

struct ProjectedPoints {
  std::vector<Eigen::Vector3f> points_m;   // world NED
  std::vector<std::uint32_t> cluster_ids;  // one per point
  int from_depth = 0;                      // pixels placed by their depth
  int from_water_plane = 0;                // pixels placed on the water plane (no depth)
  int dropped = 0;                         // pixels whose ray meets neither (above the horizon, beyond range)
};

// A mask pixel (r, c) of a mask smaller than the image by sx = width /
// mask width, sy likewise, stands for the full-size pixel (floor(c sx),
// floor(r sy)): the training labels are the full-size labels reduced by
// nearest neighbour (cv::INTER_NEAREST takes that pixel), so that is the
// ray whose label the segmenter estimates. (Taking the full-size pixel at
// the mask pixel's centre, floor((c + 0.5) sx) = 2c + 1 at half size,
// would put every point one full-size pixel, 0.1 m at 50 m, off the label
// it came from.)

// The depth of each mask pixel: the full-size depth of the pixel it stands for.
cv::Mat depth_at_mask(const cv::Mat& depth_full_m, const cv::Size& mask_size);

// Depths for the expanded mask, so that the expansion grows an obstacle at
// its own distance instead of reaching the water behind it: a pixel of the
// expansion ring takes the nearest (smallest) depth of the raw obstacle
// pixels within radius_px + 1, and so does a raw obstacle pixel whose own
// depth lies more than jump_m behind that (a silhouette edge, where the
// centre ray just missed the top and met the water far behind). Pixels with
// no obstacle depth nearby keep their own (or NaN).
cv::Mat expansion_depth(const cv::Mat& raw_mask, const cv::Mat& expanded_mask, const cv::Mat& depth_at_mask_m,
                        int radius_px, double jump_m);

// Projects every pixel with a cluster label (CV_32SC1, > 0) of a mask made at
// labels.size() from `frame` (whose image may be larger: each mask pixel
// takes the ray of the full-size pixel it stands for, above). `depth_m` is at the
// frame's size (sampled at those pixels) or at the labels' size (used as it
// is); empty: none.
ProjectedPoints project_clusters(const cv::Mat& labels, const Frame& frame, const cv::Mat& depth_m, double min_depth_m,
                                 double max_range_m);

// One point per occupied voxel of side voxel_m (the mean of its points),
// with the cluster most of them came from; voxel_m <= 0 keeps every point.
// The output is ordered by voxel (deterministic).
ProjectedPoints voxel_downsample(const ProjectedPoints& in, double voxel_m);

}  // namespace tandem::uav
