#include "uav_node/perception/camera_source.hpp"

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "shared/core/config_reader.hpp"

namespace tandem::uav {

CameraCalibration load_camera_calibration(const std::string& path) {
  core::ConfigReader r = core::ConfigReader::from_file(path);
  CameraCalibration c;
  core::PinholeIntrinsics& k = c.intrinsics;
  r.require("width_px", k.width_px, core::in_range(1, 20000));
  r.require("height_px", k.height_px, core::in_range(1, 20000));
  r.require("fx_px", k.fx_px, core::positive<double>());
  r.require("fy_px", k.fy_px, core::positive<double>());
  r.require("cx_px", k.cx_px);
  r.require("cy_px", k.cy_px);
  std::vector<double> d;
  r.read("distortion", d);
  if (!d.empty()) {
    if (d.size() != 5) r.fail("distortion", "5 numbers (k1, k2, p1, p2, k3)");
    std::copy(d.begin(), d.end(), c.distortion.begin());
  }
  std::vector<double> t;
  r.require("T_uav_camera", t);
  if (t.size() != 16) r.fail("T_uav_camera", "16 numbers (a row-major 4 x 4)");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = t[static_cast<std::size_t>(i)];
  c.T_uav_camera.matrix() = m;
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  if (!(rot.transpose() * rot).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || rot.determinant() < 0.0 ||
      !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) {
    r.fail("T_uav_camera", "a rigid transform (rotation and translation)");
  }
  r.finish();
  return c;
}

// --- video ------------------------------------------------------------------------

VideoSource::VideoSource(const std::string& uri, const CameraCalibration& calibration, UavPoseAt uav_pose)
    : uri_(uri), calibration_(calibration), uav_pose_(std::move(uav_pose)) {
  const bool device = !uri.empty() && uri.find_first_not_of("0123456789") == std::string::npos;
  const bool opened = device ? capture_.open(std::stoi(uri)) : capture_.open(uri);
  if (!opened) throw std::runtime_error("cannot open video source '" + uri + "'");
  const auto& d = calibration_.distortion;
  if (std::any_of(d.begin(), d.end(), [](double v) { return v != 0.0; })) {
    const core::PinholeIntrinsics& k = calibration_.intrinsics;
    const cv::Matx33d K(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
    cv::initUndistortRectifyMap(K, cv::Mat(d.size(), 1, CV_64F, const_cast<double*>(d.data())), cv::noArray(), K,
                                cv::Size(k.width_px, k.height_px), CV_16SC2, map1_, map2_);
  }
}

std::optional<Frame> VideoSource::next(std::chrono::milliseconds) {
  if (finished_) return std::nullopt;
  cv::Mat bgr;
  if (!capture_.read(bgr) || bgr.empty()) {
    finished_ = true;
    return std::nullopt;
  }
  Frame f;
  f.stamp_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  f.sequence = sequence_++;
  const core::PinholeIntrinsics& k = calibration_.intrinsics;
  if (bgr.cols != k.width_px || bgr.rows != k.height_px) {
    cv::resize(bgr, bgr, cv::Size(k.width_px, k.height_px), 0, 0, cv::INTER_AREA);
  }
  if (!map1_.empty()) {
    cv::Mat undistorted;
    cv::remap(bgr, undistorted, map1_, map2_, cv::INTER_LINEAR);
    bgr = undistorted;
  }
  if (bgr.channels() == 1) {
    cv::cvtColor(bgr, f.rgb, cv::COLOR_GRAY2RGB);
  } else {
    cv::cvtColor(bgr, f.rgb, cv::COLOR_BGR2RGB);
  }
  f.intrinsics = k;
  const std::optional<Eigen::Isometry3d> uav = uav_pose_ ? uav_pose_(f.stamp_ns) : std::nullopt;
  if (!uav) return std::nullopt;  // no pose to project with: skip this frame
  f.T_world_camera = *uav * calibration_.T_uav_camera;
  return f;
}

// --- folder -----------------------------------------------------------------------

FolderSource::FolderSource(const std::string& folder, const CameraCalibration& calibration)
    : folder_(folder), calibration_(calibration) {
  const std::string path = (std::filesystem::path(folder) / "poses.csv").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.rfind("file,", 0) == 0) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != 18) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) +
                               ": expected 18 fields (file, stamp_ns, 16 pose numbers)");
    }
    Entry e;
    e.file = cells[0];
    try {
      e.stamp_ns = std::stoll(cells[1]);
      Eigen::Matrix4d m;
      for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = std::stod(cells[static_cast<std::size_t>(2 + i)]);
      e.T_world_camera.matrix() = m;
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number");
    }
    entries_.push_back(e);
  }
}

std::optional<Frame> FolderSource::next(std::chrono::milliseconds) {
  while (index_ < entries_.size()) {
    const Entry& e = entries_[index_++];
    const cv::Mat bgr = cv::imread((std::filesystem::path(folder_) / e.file).string(), cv::IMREAD_COLOR);
    if (bgr.empty()) continue;  // unreadable: the next one
    Frame f;
    f.stamp_ns = e.stamp_ns;
    f.sequence = index_ - 1;
    cv::cvtColor(bgr, f.rgb, cv::COLOR_BGR2RGB);
    f.intrinsics = calibration_.intrinsics;
    f.T_world_camera = e.T_world_camera;
    return f;
  }
  return std::nullopt;
}

std::string pose_line(const std::string& file, std::int64_t stamp_ns, const Eigen::Isometry3d& T) {
  std::ostringstream out;
  out.precision(12);
  out << file << ',' << stamp_ns;
  for (int i = 0; i < 16; ++i) out << ',' << T.matrix()(i / 4, i % 4);
  return out.str();
}

}  // namespace tandem::uav
