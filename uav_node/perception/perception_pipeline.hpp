// The UAV's perception, frame in, obstacle points out (the paper's first
// contribution): segment the downward image into water and obstacles, expand
// the obstacle mask by a margin (the paper's; off by default), split it into
// connected clusters, put every cluster pixel into the world with its depth
// (the frame's depth map, or stereo matching of the rectified pair; the
// water plane where there is none; the expansion ring at the depth of the
// obstacle it grows), thin the points on a voxel grid, and say which water
// the camera saw (its footprint on the water plane). No middleware: uav_node
// turns the result into an ObstacleCloud.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "uav_node/perception/frame.hpp"
#include "uav_node/perception/projection.hpp"
#include "uav_node/perception/segmenter.hpp"
#include "uav_node/perception/stereo_depth.hpp"

namespace tandem::core {
class ConfigReader;
}

namespace tandem::uav {

struct PerceptionConfig {
  SegmenterConfig segmenter;
  // The paper's image expansion: the obstacle mask dilated by this on the
  // water (in whole pixels, rounded up). Off by default: the map already
  // grows every edge to its cell, and the planner keeps the hull's
  // half-width + safety margin from it; 0.25 m closed a 4 m gap
  // (docs/perception.md, "Gaps and recall").
  double expansion_margin_m = 0.0;
  int min_cluster_px = 4;  // smaller connected components are dropped (noise)
  double voxel_m = 0.25;   // voxel grid of the published points
  // "auto": the frame's depth map, else stereo when the frame has a pair,
  // else the water plane; or force "depth_map", "stereo" or "water_plane".
  std::string depth_source = "auto";
  StereoConfig stereo;
  double min_depth_m = 0.5;
  // An obstacle pixel whose depth lies this far behind its obstacle
  // neighbours is a silhouette edge (see expansion_depth).
  double silhouette_jump_m = 1.0;
  double max_range_m = 300.0;  // farther rays and depths are ignored
};

// Reads the keys of a "perception" section (paths relative to `base_dir`).
void read_perception_config(core::ConfigReader& section, const std::string& base_dir, PerceptionConfig& config);

struct PerceptionResult {
  ProjectedPoints cloud;  // after the voxel grid
  std::uint32_t cluster_count = 0;
  std::vector<Eigen::Vector2d> observed_region_m;  // the camera's footprint on the water
  Eigen::Vector3d sensor_origin_m = Eigen::Vector3d::Zero();
  cv::Mat mask;  // the segmenter's raw mask (before expansion)
  int expansion_px = 0;
  std::string depth_used;  // "depth_map", "stereo" or "water_plane"
  // Wall time of the stages (ms).
  double segment_ms = 0.0;
  double post_ms = 0.0;
  double project_ms = 0.0;
  double total_ms = 0.0;
};

class PerceptionPipeline {
 public:
  // Throws std::runtime_error when the segmenter cannot be built.
  explicit PerceptionPipeline(const PerceptionConfig& config);

  // Throws std::invalid_argument naming the reason when check_frame() refuses the frame.
  PerceptionResult process(const Frame& frame);

  const Segmenter& segmenter() const { return *segmenter_; }
  const std::string& segmenter_note() const { return note_; }

 private:
  PerceptionConfig config_;
  std::string note_;
  std::unique_ptr<Segmenter> segmenter_;
};

}  // namespace tandem::uav
