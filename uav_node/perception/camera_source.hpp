// Where frames come from, behind one interface: the simulator's CameraFrame
// over DDS (uav_node/camera_frame_source.hpp), a cv::VideoCapture (a device,
// a file or a stream URL) with the UAV's pose from its state, or a folder of
// images with a pose file. Each gives a Frame with its intrinsics and
// T_world_camera at the exposure time.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <vector>

#include "uav_node/perception/frame.hpp"

namespace tandem::uav {

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The next frame, waiting up to `timeout`; nullopt when none came (or the
  // source is exhausted: see finished()).
  virtual std::optional<Frame> next(std::chrono::milliseconds timeout) = 0;
  virtual bool finished() const { return false; }
  virtual std::string describe() const = 0;
};

// A camera's calibration (the file format of config/camera/*.yaml):
// intrinsics, plumb-bob distortion (k1, k2, p1, p2, k3) and the camera's
// pose on the UAV (camera x right, y down, z optical axis; UAV body x
// forward, y right, z down), row-major 4 x 4.
struct CameraCalibration {
  core::PinholeIntrinsics intrinsics;
  std::array<double, 5> distortion{0.0, 0.0, 0.0, 0.0, 0.0};
  Eigen::Isometry3d T_uav_camera = Eigen::Isometry3d::Identity();
};
CameraCalibration load_camera_calibration(const std::string& path);

// The UAV's pose in the world at a time (nullopt: not known yet).
using UavPoseAt = std::function<std::optional<Eigen::Isometry3d>(std::int64_t stamp_ns)>;

// cv::VideoCapture: `uri` is a device number ("0"), a file or a stream URL.
// Frames are resized to the calibration's size if they differ, undistorted
// when the distortion is not zero, stamped with the wall clock, and posed as
// T_world_uav(stamp) * T_uav_camera; a frame without a UAV pose is skipped.
class VideoSource : public CameraSource {
 public:
  VideoSource(const std::string& uri, const CameraCalibration& calibration, UavPoseAt uav_pose);
  std::optional<Frame> next(std::chrono::milliseconds timeout) override;
  bool finished() const override { return finished_; }
  std::string describe() const override { return "video " + uri_; }

 private:
  std::string uri_;
  CameraCalibration calibration_;
  UavPoseAt uav_pose_;
  cv::VideoCapture capture_;
  cv::Mat map1_, map2_;
  bool finished_ = false;
  std::uint64_t sequence_ = 0;
};

// A folder of images with a pose file `poses.csv`:
//   file,stamp_ns,T00,T01,T02,T03,T10,...,T33
// (T_world_camera row-major), intrinsics from the calibration. Frames come in
// the file's order, as fast as they are asked for.
class FolderSource : public CameraSource {
 public:
  FolderSource(const std::string& folder, const CameraCalibration& calibration);
  std::optional<Frame> next(std::chrono::milliseconds timeout) override;
  bool finished() const override { return index_ >= entries_.size(); }
  std::string describe() const override { return "folder " + folder_; }
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string file;
    std::int64_t stamp_ns = 0;
    Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  };
  std::string folder_;
  CameraCalibration calibration_;
  std::vector<Entry> entries_;
  std::size_t index_ = 0;
};

// Writes the poses.csv line FolderSource reads (for recording a folder).
std::string pose_line(const std::string& file, std::int64_t stamp_ns, const Eigen::Isometry3d& T_world_camera);

}  // namespace tandem::uav
