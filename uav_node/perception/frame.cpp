#include "uav_node/perception/frame.hpp"

#include <cmath>

namespace tandem::uav {

std::optional<std::string> check_frame(const Frame& f) {
  if (f.rgb.empty()) return "empty image";
  if (f.rgb.type() != CV_8UC3) return "image is not 8-bit, 3 channels";
  const core::PinholeIntrinsics& k = f.intrinsics;
  if (f.rgb.cols != k.width_px || f.rgb.rows != k.height_px) return "image size does not match the intrinsics";
  if (!(k.fx_px > 0.0) || !(k.fy_px > 0.0) || !std::isfinite(k.cx_px) || !std::isfinite(k.cy_px)) {
    return "invalid intrinsics";
  }
  if (!f.depth_m.empty() && (f.depth_m.type() != CV_32FC1 || f.depth_m.size() != f.rgb.size())) {
    return "depth map of another size or type than the image";
  }
  if (!f.rgb_right.empty() && (f.rgb_right.type() != CV_8UC3 || f.rgb_right.size() != f.rgb.size())) {
    return "right image of another size or type than the left";
  }
  if (!f.rgb_right.empty() && !(f.stereo_baseline_m > 0.0)) return "stereo pair without a positive baseline";
  const Eigen::Matrix4d& m = f.T_world_camera.matrix();
  if (!m.allFinite()) return "non-finite camera pose";
  const Eigen::Matrix3d r = f.T_world_camera.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || r.determinant() < 0.0) {
    return "camera pose is not a rotation";
  }
  return std::nullopt;
}

}  // namespace tandem::uav
