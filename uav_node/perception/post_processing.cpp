#include "uav_node/perception/post_processing.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace tandem::uav {

int expansion_radius_px(double margin_m, double metres_per_pixel) {
  if (!(margin_m > 0.0) || !(metres_per_pixel > 0.0)) return 0;
  return static_cast<int>(std::ceil(margin_m / metres_per_pixel - 1e-9));
}

cv::Mat expand_mask(const cv::Mat& mask, int radius_px) {
  if (radius_px <= 0) return mask.clone();
  cv::Mat out;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius_px + 1, 2 * radius_px + 1));
  cv::dilate(mask, out, disc);
  return out;
}

Clusters cluster_mask(const cv::Mat& mask, int min_area_px) {
  Clusters c;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<int> remap(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= min_area_px) {
      remap[static_cast<std::size_t>(i)] = ++c.count;
    } else {
      ++c.removed;
    }
  }
  c.labels = cv::Mat(labels.size(), CV_32SC1);
  for (int r = 0; r < labels.rows; ++r) {
    const int* in = labels.ptr<int>(r);
    int* out = c.labels.ptr<int>(r);
    for (int col = 0; col < labels.cols; ++col) out[col] = remap[static_cast<std::size_t>(in[col])];
  }
  return c;
}

}  // namespace tandem::uav
