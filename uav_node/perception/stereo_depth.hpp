// Depth from the rectified stereo pair (the paper's source of s): OpenCV's
// semi-global block matching on the grey images, depth = fx * baseline /
// disparity along the left camera's optical axis.
#pragma once

#include <opencv2/core.hpp>

namespace tandem::uav {

struct StereoConfig {
  int num_disparities = 64;   // multiple of 16: the nearest depth is fx * baseline / num_disparities
  int block_size = 5;         // odd
  int uniqueness_ratio = 10;  // percent
  int speckle_window = 50;
  int speckle_range = 2;
  double scale = 0.5;  // matched at this share of the image size (speed), depth returned at full size
};

// CV_32FC1 depth at the left image's size, NaN where the match failed.
cv::Mat stereo_depth(const cv::Mat& left_rgb, const cv::Mat& right_rgb, double fx_px, double baseline_m,
                     const StereoConfig& config);

}  // namespace tandem::uav
