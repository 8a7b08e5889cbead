// The paper's post-processing of the obstacle mask: "image expansion" (the
// mask dilated by a safety margin) and connected components as obstacle
// clusters.
#pragma once

#include <opencv2/core.hpp>

namespace tandem::uav {

// The dilation radius in pixels that covers `margin_m` on the water for a
// ground sampling distance of `metres_per_pixel`: ceil(margin / gsd).
int expansion_radius_px(double margin_m, double metres_per_pixel);

// The mask (CV_8UC1, non-zero = obstacle) dilated by a disc of radius_px
// (radius 0: a copy).
cv::Mat expand_mask(const cv::Mat& mask, int radius_px);

struct Clusters {
  cv::Mat labels;  // CV_32SC1: 0 water, 1..count the obstacle clusters
  int count = 0;
  int removed = 0;  // components smaller than min_area_px, dropped as noise
};

// 8-connected components of the mask; components of fewer than min_area_px
// pixels are dropped, the others numbered 1..count in scan order.
Clusters cluster_mask(const cv::Mat& mask, int min_area_px);

}  // namespace tandem::uav
