#include "uav_node/uav_node_config.hpp"

#include <cmath>
#include <filesystem>

namespace tandem::uav {

UavNodeConfig load_uav_node_config(const std::string& path) {
  UavNodeConfig config;
  config.basics.node_name = "uav_node";
  config.basics.vehicle_id = "uav1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, config.basics);
  reader.read("usv_id", config.usv_id, core::not_empty());
  auto guidance = reader.section("guidance");
  guidance.read("period_s", config.guidance_period_s, core::in_range(0.01, 1.0));
  guidance.read("state_timeout_s", config.state_timeout_s, core::in_range(0.05, 10.0));
  guidance.read("altitude_m", config.guidance.altitude_m, core::in_range(2.0, 120.0));
  guidance.read("lead_distance_m", config.guidance.lead_distance_m, core::in_range(-50.0, 100.0));
  guidance.read("follow_plan", config.follow_plan);
  double yaw_offset_deg = config.guidance.yaw_offset_rad * 180.0 / M_PI;
  guidance.read("yaw_offset_deg", yaw_offset_deg, core::in_range(-180.0, 180.0));
  config.guidance.yaw_offset_rad = yaw_offset_deg * M_PI / 180.0;

  auto perception = reader.section("perception");
  PerceptionNodeConfig& p = config.perception;
  const std::string base = std::filesystem::path(path).parent_path().string();
  auto relative = [&base](std::string& value) {
    if (!value.empty() && std::filesystem::path(value).is_relative()) {
      value = (std::filesystem::path(base) / value).lexically_normal().string();
    }
  };
  perception.read("enabled", p.enabled);
  perception.read("source", p.source, core::one_of({"dds", "video", "folder"}));
  perception.read("video_uri", p.video_uri);
  perception.read("folder", p.folder);
  perception.read("calibration", p.calibration);
  relative(p.folder);
  relative(p.calibration);
  if (p.source == "video" && p.video_uri.empty()) perception.fail("video_uri", "a device number, file or URL");
  if (p.source == "folder" && p.folder.empty()) perception.fail("folder", "a folder with images and poses.csv");
  if (p.source != "dds" && p.calibration.empty()) perception.fail("calibration", "a camera calibration file");
  read_perception_config(perception, base, p.pipeline);
  reader.finish();
  return config;
}

}  // namespace tandem::uav
