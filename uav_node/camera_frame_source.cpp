#include "uav_node/camera_frame_source.hpp"

#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace tandem::uav {

namespace {

// The image of `bytes` in `encoding` as RGB, or a reason.
std::optional<std::string> decode(const std::vector<std::uint8_t>& bytes, const std::string& encoding, int w, int h,
                                  cv::Mat& rgb) {
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (encoding == "rgb8" || encoding == "bgr8") {
    if (bytes.size() != 3 * pixels)
      return "image of " + std::to_string(bytes.size()) + " bytes for " + encoding + " " + std::to_string(w) + " x " +
             std::to_string(h);
    const cv::Mat view(h, w, CV_8UC3, const_cast<std::uint8_t*>(bytes.data()));
    if (encoding == "rgb8") {
      rgb = view.clone();
    } else {
      cv::cvtColor(view, rgb, cv::COLOR_BGR2RGB);
    }
    return std::nullopt;
  }
  if (encoding == "mono8") {
    if (bytes.size() != pixels) return "image of " + std::to_string(bytes.size()) + " bytes for mono8";
    const cv::Mat view(h, w, CV_8UC1, const_cast<std::uint8_t*>(bytes.data()));
    cv::cvtColor(view, rgb, cv::COLOR_GRAY2RGB);
    return std::nullopt;
  }
  if (encoding == "jpeg" || encoding == "png") {
    if (bytes.empty()) return "empty " + encoding + " image";
    const cv::Mat bgr = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.data())), cv::IMREAD_COLOR);
    if (bgr.empty()) return "the " + encoding + " image does not decode";
    if (bgr.cols != w || bgr.rows != h) return "decoded image size does not match the intrinsics";
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return std::nullopt;
  }
  return "unknown encoding '" + encoding + "'";
}

}  // namespace

void fill_cloud(const PerceptionResult& r, double voxel_m, msg::ObstacleCloud& out) {
  out.source(msg::OBSTACLE_SOURCE_UAV_CAMERA);
  for (int i = 0; i < 3; ++i) out.sensor_origin_m()[static_cast<std::size_t>(i)] = r.sensor_origin_m[i];
  out.points_xyz_m().resize(3 * r.cloud.points_m.size());
  for (std::size_t i = 0; i < r.cloud.points_m.size(); ++i) {
    for (int j = 0; j < 3; ++j) out.points_xyz_m()[3 * i + static_cast<std::size_t>(j)] = r.cloud.points_m[i][j];
  }
  out.cluster_ids(r.cloud.cluster_ids);
  out.cluster_count(r.cluster_count);
  out.voxel_size_m(voxel_m);
  out.observed_region_xy_m().clear();
  for (const auto& p : r.observed_region_m) {
    out.observed_region_xy_m().push_back(static_cast<float>(p.x()));
    out.observed_region_xy_m().push_back(static_cast<float>(p.y()));
  }
}

std::optional<std::string> frame_from_message(const msg::CameraFrame& m, Frame& out) {
  const auto& k = m.intrinsics();
  if (k.width_px() == 0 || k.height_px() == 0 || k.width_px() > kMaxImageSidePx || k.height_px() > kMaxImageSidePx) {
    return "image size " + std::to_string(k.width_px()) + " x " + std::to_string(k.height_px()) + " out of range";
  }
  for (double d : k.distortion()) {
    if (d != 0.0) return "distorted image (send it rectified)";
  }
  const int w = static_cast<int>(k.width_px());
  const int h = static_cast<int>(k.height_px());
  if (auto problem = decode(m.image(), m.encoding(), w, h, out.rgb)) return problem;
  out.rgb_right.release();
  if (!m.image_right().empty()) {
    if (auto problem = decode(m.image_right(), m.encoding(), w, h, out.rgb_right)) return "right " + *problem;
  }
  out.stereo_baseline_m = m.stereo_baseline_m();
  out.depth_m.release();
  if (!m.depth_m().empty()) {
    if (m.depth_m().size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
      return "depth of " + std::to_string(m.depth_m().size()) + " values for " + std::to_string(w) + " x " +
             std::to_string(h);
    }
    out.depth_m = cv::Mat(h, w, CV_32FC1);
    std::memcpy(out.depth_m.ptr<float>(), m.depth_m().data(), m.depth_m().size() * sizeof(float));
  }
  out.intrinsics.width_px = w;
  out.intrinsics.height_px = h;
  out.intrinsics.fx_px = k.fx_px();
  out.intrinsics.fy_px = k.fy_px();
  out.intrinsics.cx_px = k.cx_px();
  out.intrinsics.cy_px = k.cy_px();
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = m.T_world_camera()[static_cast<std::size_t>(i)];
  out.T_world_camera.matrix() = T;
  out.stamp_ns = static_cast<std::int64_t>(m.header().stamp_ns());
  out.sequence = m.header().sequence_number();
  return check_frame(out);
}

DdsCameraSource::DdsCameraSource(dds::Participant& participant, const std::string& vehicle_id)
    : vehicle_id_(vehicle_id),
      reader_(participant, dds::topics::kCamera,
              [this](const msg::CameraFrame& f, const eprosima::fastdds::dds::SampleInfo&) {
                if (!vehicle_id_.empty() && f.header().vehicle_id() != vehicle_id_) return;
                latest_.put(f, f.header().stamp_ns());
              }) {}

std::optional<Frame> DdsCameraSource::next(std::chrono::milliseconds timeout) {
  const auto taken = latest_.take_next(timeout);
  if (!taken.fresh || !taken.value) return std::nullopt;
  Frame f;
  if (auto problem = frame_from_message(*taken.value, f)) {
    rejections_.count(*problem);
    return std::nullopt;
  }
  return f;
}

}  // namespace tandem::uav
