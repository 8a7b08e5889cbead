// Domain types of the simulator -> Tandem's messages (sim_node's adapter).
#pragma once

#include <cstdint>
#include <string>

#include "CameraFrame.h"
#include "RangeScan.h"
#include "UavState.h"
#include "VesselState.h"
#include "sim/camera_renderer.hpp"
#include "sim/hull_plant.hpp"
#include "sim/range_sensor.hpp"
#include "sim/uav_plant.hpp"

namespace tandem::sim {

void fill_vessel_state(const core::HullState& x, const HullPlant& plant, msg::VesselState& out);
void fill_uav_state(const UavPlant& uav, msg::UavState& out);
void fill_range_scan(const RangeScanData& scan, msg::RangeScan& out);
// Fills image, depth (when `with_depth`), the stereo image, intrinsics and pose.
void fill_camera_frame(const RenderedFrame& frame, const CameraRendererConfig& config,
                       const Eigen::Isometry3d& T_world_camera, bool with_depth,
                       msg::CameraFrame& out);

}  // namespace tandem::sim
