// uav_node's configuration (config/uav_node.yaml).
#pragma once

#include <string>

#include "shared/dds/node_runtime.hpp"
#include "uav_node/overhead_guidance.hpp"
#include "uav_node/perception/perception_pipeline.hpp"

namespace tandem::uav {

struct PerceptionNodeConfig {
  bool enabled = true;
  std::string source = "dds";  // dds (CameraFrame, the simulator), video (cv::VideoCapture), folder
  std::string video_uri;       // source video: a device number, a file or a stream URL
  std::string folder;          // source folder: images and poses.csv
  std::string calibration;     // source video / folder: the camera's calibration file
  PerceptionConfig pipeline;
};

struct UavNodeConfig {
  dds::NodeBasics basics;          // node_name defaults to "uav_node", vehicle_id to "uav1"
  std::string usv_id = "usv1";     // the vessel this UAV serves
  double guidance_period_s = 0.1;  // setpoints at this period
  double state_timeout_s = 1.0;    // no VesselState this long: hold position (no setpoints)
  OverheadGuidanceConfig guidance;
  bool follow_plan = true;  // fly over the USV's plan ahead of it (else ahead along its heading)
  PerceptionNodeConfig perception;
};

UavNodeConfig load_uav_node_config(const std::string& path);

}  // namespace tandem::uav
