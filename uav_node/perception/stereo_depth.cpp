#include "uav_node/perception/stereo_depth.hpp"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace tandem::uav {

cv::Mat stereo_depth(const cv::Mat& left_rgb, const cv::Mat& right_rgb, double fx_px, double baseline_m,
                     const StereoConfig& c) {
  cv::Mat left, right;
  cv::cvtColor(left_rgb, left, cv::COLOR_RGB2GRAY);
  cv::cvtColor(right_rgb, right, cv::COLOR_RGB2GRAY);
  const double s = c.scale > 0.0 && c.scale < 1.0 ? c.scale : 1.0;
  if (s < 1.0) {
    cv::resize(left, left, cv::Size(), s, s, cv::INTER_AREA);
    cv::resize(right, right, cv::Size(), s, s, cv::INTER_AREA);
  }
  const int block = c.block_size | 1;
  cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(0, c.num_disparities, block, 8 * block * block, 32 * block * block, 1, 0,
                             c.uniqueness_ratio, c.speckle_window, c.speckle_range, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disparity16;
  sgbm->compute(left, right, disparity16);  // fixed point, 4 fractional bits
  cv::Mat depth(left_rgb.size(), CV_32FC1);
  const double fx_small = fx_px * s;
  for (int r = 0; r < depth.rows; ++r) {
    const int rs = std::min(disparity16.rows - 1, static_cast<int>(r * s));
    float* out = depth.ptr<float>(r);
    const std::int16_t* d = disparity16.ptr<std::int16_t>(rs);
    for (int col = 0; col < depth.cols; ++col) {
      const int cs = std::min(disparity16.cols - 1, static_cast<int>(col * s));
      const double disp = d[cs] / 16.0;
      out[col] =
          disp > 0.0 ? static_cast<float>(fx_small * baseline_m / disp) : std::numeric_limits<float>::quiet_NaN();
    }
  }
  return depth;
}

}  // namespace tandem::uav
