// One camera frame as the perception sees it, with no middleware types: the
// DDS message, a video device or a folder of images all become this.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "shared/core/pinhole.hpp"

namespace tandem::uav {

struct Frame {
  std::int64_t stamp_ns = 0;  // exposure time
  std::uint64_t sequence = 0;
  cv::Mat rgb;        // CV_8UC3, R, G, B
  cv::Mat depth_m;    // CV_32FC1 along the optical axis, NaN / inf where unknown; empty: none
  cv::Mat rgb_right;  // right image of a rectified stereo pair (CV_8UC3); empty: none
  double stereo_baseline_m = 0.0;
  core::PinholeIntrinsics intrinsics;                                // of rgb
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // at stamp_ns
};

// Why a frame cannot be used (nullopt: it can): empty or wrong-typed image,
// intrinsics that do not match it, a depth map or right image of another
// size, a non-finite or non-rigid pose.
std::optional<std::string> check_frame(const Frame& frame);

}  // namespace tandem::uav
