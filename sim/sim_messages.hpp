// Domain types of the simulator -> Tandem's messages (sim_node's adapter).
#pragma once

#include <cstdint>
#include <string>

#include "CameraFrame.h"
#include "MissionGoal.h"
#include "ObstacleCloud.h"
#include "ObstacleTracks.h"
#include "RangeScan.h"
#include "UavState.h"
#include "VesselState.h"
#include "sim/camera_renderer.hpp"
#include "sim/hull_plant.hpp"
#include "sim/obstacle_oracle.hpp"
#include "sim/range_sensor.hpp"
#include "sim/scenario.hpp"
#include "sim/uav_plant.hpp"

namespace tandem::sim {

void fill_vessel_state(const core::HullState& x, const HullPlant& plant, msg::VesselState& out);
void fill_uav_state(const UavPlant& uav, msg::UavState& out);
void fill_range_scan(const RangeScanData& scan, msg::RangeScan& out);
// A scenario's goal as the operator's MissionGoal (header left to the caller).
void fill_mission_goal(const ScenarioGoal& goal, std::uint32_t goal_id, msg::MissionGoal& out);
// The scenario's area as the goal's operating area (usv_node sizes its map by it).
void fill_operating_area(const Area& area, msg::MissionGoal& out);
// The true obstacles in view, as a ground-truth ObstacleCloud seen from `sensor_ned_m`.
void fill_oracle_cloud(const OracleCloud& cloud, const Eigen::Vector3d& sensor_ned_m, double spacing_m,
                       msg::ObstacleCloud& out);
// The moving obstacles of `world` as they are in `snapshot`, as true tracks
// (tandem/sim/tracks_true): id = the obstacle's index in the scenario, its
// name, centroid, velocity, course and extent along and across it.
void fill_true_tracks(const World& world, const WorldSnapshot& snapshot, msg::ObstacleTracks& out);
// Fills image, depth (when `with_depth`), the stereo image, intrinsics and pose.
void fill_camera_frame(const RenderedFrame& frame, const CameraRendererConfig& config,
                       const Eigen::Isometry3d& T_world_camera, bool with_depth, msg::CameraFrame& out);

}  // namespace tandem::sim
