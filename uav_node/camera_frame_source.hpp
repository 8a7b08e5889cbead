// uav_node's perception on DDS: the simulator's (or a camera driver's)
// CameraFrame as a camera source, the checks that turn a message into a Frame
// or refuse it with a reason, and the ObstacleCloud made of a result.
#pragma once

#include <atomic>
#include <map>
#include <string>

#include "CameraFrame.h"
#include "ObstacleCloud.h"
#include "shared/core/latest_sample.hpp"
#include "shared/core/rejection_counter.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/topics.hpp"
#include "uav_node/perception/camera_source.hpp"
#include "uav_node/perception/perception_pipeline.hpp"

namespace tandem::uav {

// Fills `out` from the message; returns the reason when it cannot: sizes out
// of range, an image or depth of the wrong length, an unknown encoding, an
// image that does not decode, a non-finite pose. Encodings: rgb8, bgr8,
// mono8, jpeg, png (the right image of a pair in the same encoding).
std::optional<std::string> frame_from_message(const msg::CameraFrame& message, Frame& out);

// The ObstacleCloud of a perception result (header left to the caller).
void fill_cloud(const PerceptionResult& result, double voxel_m, msg::ObstacleCloud& out);

// Largest accepted image side (px).
constexpr std::uint32_t kMaxImageSidePx = 8192;

// Newest-frame source: frames that arrive while one is being processed are
// dropped (counted); refused messages are counted by reason.
class DdsCameraSource : public CameraSource {
 public:
  DdsCameraSource(dds::Participant& participant, const std::string& vehicle_id);
  std::optional<Frame> next(std::chrono::milliseconds timeout) override;
  std::string describe() const override { return "DDS " + std::string(dds::topics::kCamera.name); }

  std::uint64_t received() const { return latest_.count(); }
  std::uint64_t rejected() const { return rejections_.total(); }
  std::map<std::string, std::uint64_t> rejections() const { return rejections_.counts(); }

 private:
  std::string vehicle_id_;
  core::LatestSample<msg::CameraFrame> latest_;
  dds::Reader<msg::CameraFrame> reader_;
  core::RejectionCounter rejections_;
};

}  // namespace tandem::uav
