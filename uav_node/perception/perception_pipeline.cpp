#include "uav_node/perception/perception_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "shared/core/config_reader.hpp"
#include "uav_node/perception/post_processing.hpp"

namespace tandem::uav {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void read_perception_config(core::ConfigReader& r, const std::string& base_dir, PerceptionConfig& c) {
  auto s = r.section("segmenter");
  s.read("kind", c.segmenter.kind, core::one_of({"auto", "network", "classical"}));
  auto path = [&](core::ConfigReader& reader, const std::string& key, std::string& value) {
    if (!reader.has(key)) return;
    reader.read(key, value);
    if (!value.empty() && std::filesystem::path(value).is_relative()) {
      value = (std::filesystem::path(base_dir) / value).lexically_normal().string();
    }
  };
  path(s, "model_config", c.segmenter.model_config);
  path(s, "classical_config", c.segmenter.classical_config);
  s.read("threads", c.segmenter.threads, core::in_range(1, 64));
  r.read("expansion_margin_m", c.expansion_margin_m, core::in_range(0.0, 10.0));
  r.read("min_cluster_px", c.min_cluster_px, core::in_range(1, 100000));
  r.read("voxel_m", c.voxel_m, core::in_range(0.0, 10.0));
  r.read("depth_source", c.depth_source, core::one_of({"auto", "depth_map", "stereo", "water_plane"}));
  r.read("min_depth_m", c.min_depth_m, core::in_range(0.0, 100.0));
  r.read("max_range_m", c.max_range_m, core::in_range(1.0, 10000.0));
  r.read("silhouette_jump_m", c.silhouette_jump_m, core::in_range(0.0, 100.0));
  auto st = r.section("stereo");
  st.read("num_disparities", c.stereo.num_disparities, core::in_range(16, 512));
  if (c.stereo.num_disparities % 16 != 0) st.fail("num_disparities", "a multiple of 16");
  st.read("block_size", c.stereo.block_size, core::in_range(1, 31));
  st.read("scale", c.stereo.scale, core::in_range(0.1, 1.0));
}

PerceptionPipeline::PerceptionPipeline(const PerceptionConfig& config)
    : config_(config), segmenter_(make_segmenter(config.segmenter, &note_)) {}

PerceptionResult PerceptionPipeline::process(const Frame& frame) {
  if (const auto problem = check_frame(frame)) throw std::invalid_argument(*problem);
  const auto t0 = std::chrono::steady_clock::now();
  PerceptionResult out;
  out.sensor_origin_m = frame.T_world_camera.translation();
  out.observed_region_m = core::camera_footprint(frame.intrinsics, frame.T_world_camera, config_.max_range_m);

  auto t = std::chrono::steady_clock::now();
  out.mask = segmenter_->segment(frame.rgb);
  out.segment_ms = ms_since(t);

  // Image expansion: the margin in pixels of the mask at the camera's height
  // above the water (ground sampling distance of the mask at nadir).
  t = std::chrono::steady_clock::now();
  const core::PinholeIntrinsics k_mask = core::scaled(frame.intrinsics, out.mask.cols, out.mask.rows);
  const double height_m = std::max(1e-3, -frame.T_world_camera.translation().z());
  out.expansion_px = expansion_radius_px(config_.expansion_margin_m, height_m / k_mask.fx_px);
  const cv::Mat expanded = expand_mask(out.mask, out.expansion_px);
  const Clusters clusters = cluster_mask(expanded, config_.min_cluster_px);
  out.cluster_count = static_cast<std::uint32_t>(clusters.count);
  out.post_ms = ms_since(t);

  cv::Mat depth;
  const std::string& src = config_.depth_source;
  if ((src == "auto" || src == "depth_map") && !frame.depth_m.empty()) {
    depth = frame.depth_m;
    out.depth_used = "depth_map";
  } else if ((src == "auto" || src == "stereo") && !frame.rgb_right.empty()) {
    depth = stereo_depth(frame.rgb, frame.rgb_right, frame.intrinsics.fx_px, frame.stereo_baseline_m, config_.stereo);
    out.depth_used = "stereo";
  } else {
    out.depth_used = "water_plane";
  }

  if (!depth.empty()) {
    // The expansion grows each obstacle at its own distance.
    depth = expansion_depth(out.mask, expanded, depth_at_mask(depth, out.mask.size()), out.expansion_px,
                            config_.silhouette_jump_m);
  }

  t = std::chrono::steady_clock::now();
  const ProjectedPoints all = project_clusters(clusters.labels, frame, depth, config_.min_depth_m, config_.max_range_m);
  out.cloud = voxel_downsample(all, config_.voxel_m);
  out.project_ms = ms_since(t);
  out.total_ms = ms_since(t0);
  return out;
}

}  // namespace tandem::uav
