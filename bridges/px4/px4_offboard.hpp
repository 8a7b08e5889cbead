// The PX4 bridge's core, without middleware: PX4's messages to and from
// Tandem's frames and clock, and the supervisor that decides when the bridge
// streams offboard setpoints and when it asks PX4 for offboard mode.
//
// Frames. PX4's local frame is NED around its EKF origin, the body frame FRD,
// attitude as a quaternion w, x, y, z from body to local: Tandem's UavState
// and UavSetpoint use the same conventions around Tandem's world origin, so
// the only difference is a translation, `px4_origin_in_world_m` (where PX4's
// local origin lies in Tandem's world NED). Both frames point north: an
// odometry whose pose frame is FRD (no heading reference) is refused.
//
// Clock. PX4 stamps in microseconds on its own clock (time since boot, or
// the agent's clock once uXRCE-DDS synchronised them). The bridge maps it onto
// its own clock by the smallest (arrival - stamp) over a sliding window: the
// sample that travelled fastest tells the offset best, and a reboot of PX4
// (its clock jumping back) starts the window again.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "OffboardControlMode.h"
#include "TrajectorySetpoint.h"
#include "VehicleCommand.h"
#include "VehicleOdometry.h"
#include "VehicleStatus.h"

namespace tandem::bridge {

namespace px4 = px4_msgs::msg::dds_;

// The constants of PX4's messages that the bridge uses.
inline constexpr std::uint8_t kPx4PoseFrameNed = 1;
inline constexpr std::uint8_t kPx4VelocityFrameNed = 1;
inline constexpr std::uint8_t kPx4VelocityFrameBodyFrd = 3;
inline constexpr std::uint8_t kPx4ArmingStateArmed = 2;
inline constexpr std::uint8_t kPx4NavStatePosition = 2;
inline constexpr std::uint8_t kPx4NavStateLoiter = 4;
inline constexpr std::uint8_t kPx4NavStateOffboard = 14;
inline constexpr std::uint32_t kPx4CommandSetMode = 176;    // param1 1 (custom), param2 main mode
inline constexpr std::uint32_t kPx4CommandArmDisarm = 400;  // param1 1 arm, 0 disarm
inline constexpr float kPx4CustomMainModeOffboard = 6.0f;

// PX4's clock on the bridge's (both in ns here: PX4's microseconds x 1000).
class Px4TimeMap {
 public:
  explicit Px4TimeMap(double window_s = 5.0);
  // A PX4 stamp and the bridge's time at its arrival.
  void observe(std::uint64_t px4_us, std::int64_t local_ns);
  bool valid() const { return !window_.empty(); }
  // The bridge's time of a PX4 stamp, and PX4's stamp of a bridge time
  // (valid() first).
  std::int64_t to_local_ns(std::uint64_t px4_us) const;
  std::uint64_t to_px4_us(std::int64_t local_ns) const;
  // local - PX4 (ns), as estimated now.
  std::int64_t offset_ns() const;
  // Times PX4's clock jumped back (a reboot), restarting the estimate.
  std::uint64_t restarts() const { return restarts_; }

 private:
  struct Entry {
    std::int64_t local_ns;
    std::int64_t offset_ns;
  };
  std::int64_t window_ns_;
  std::deque<Entry> window_;  // offsets increasing from the front: the front is the minimum
  std::uint64_t last_px4_us_ = 0;
  std::uint64_t restarts_ = 0;
};

// An odometry sample in Tandem's world.
struct UavOdometry {
  std::uint64_t sample_us = 0;                             // PX4's timestamp_sample
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // world NED
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // world NED
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_rate_radps = Eigen::Vector3d::Zero();  // body FRD
};

// Converts PX4's odometry into `out`. Returns nullptr when accepted, else
// why it was refused: "pose_frame" (not NED), "velocity_frame" (unknown),
// "not_finite" (a NaN or infinite position, attitude, velocity or rate).
const char* odometry_to_world(const px4::VehicleOdometry_& odometry, const Eigen::Vector3d& px4_origin_in_world_m,
                              UavOdometry& out);

// Tandem's setpoint (world NED) as PX4's trajectory setpoint in its local
// frame, stamped `px4_us`: position and feed-forward velocity controlled,
// acceleration and jerk left to PX4 (NaN), yaw held, yaw rate free.
px4::TrajectorySetpoint_ trajectory_setpoint(const Eigen::Vector3d& position_world_m,
                                             const Eigen::Vector3d& velocity_ff_mps, double yaw_rad,
                                             const Eigen::Vector3d& px4_origin_in_world_m, std::uint64_t px4_us);

// The offboard heartbeat for position control (PX4 follows the setpoint's
// position, with its velocity as feed-forward).
px4::OffboardControlMode_ offboard_heartbeat(std::uint64_t px4_us);

// MAVLink addresses of the commands the bridge sends.
struct Px4Addresses {
  int target_system = 1;
  int target_component = 1;
  int source_system = 1;
  int source_component = 1;
};
px4::VehicleCommand_ vehicle_command(std::uint32_t command, float param1, float param2, std::uint64_t px4_us,
                                     const Px4Addresses& addresses);

// What PX4 last said about itself.
struct Px4Status {
  bool armed = false;
  std::uint8_t nav_state = 0;
  std::int64_t received_ns = 0;  // on the bridge's clock
};

struct OffboardConfig {
  double setpoint_timeout_s = 0.5;     // Tandem's setpoint older than this: the stream stops
  double odometry_timeout_s = 1.0;     // PX4 silent this long: no PX4
  double status_timeout_s = 2.0;       // its status older than this is not believed
  int heartbeats_before_request = 10;  // PX4 accepts offboard only once the stream runs
  bool request_offboard = false;       // ask PX4 for offboard mode (else the pilot switches)
  bool request_arm = false;            // and to arm (the simulator; a real drone is armed by its pilot)
  double request_retry_s = 1.0;
};

enum class OffboardState {
  kNoPx4,                // no odometry from PX4
  kWaitingForSetpoints,  // PX4 is there, Tandem sends no setpoints (nothing streamed)
  kStreaming,            // heartbeat and setpoints streamed, PX4 not (yet) in offboard
  kOffboard,             // PX4 flies Tandem's setpoints
  kSetpointsStale,       // Tandem's setpoints stopped: the stream stopped, PX4 falls back to its failsafe
  kOverridden,           // PX4 left offboard while the stream ran (the pilot or a failsafe): no more
                         // requests until PX4 is in offboard again
};
const char* to_string(OffboardState state);

// What the bridge does this period.
struct OffboardActions {
  bool stream = false;        // write the heartbeat and the setpoint
  bool request_mode = false;  // write VehicleCommand set mode offboard
  bool request_arm = false;   // write VehicleCommand arm
};

// Decides, once per stream period, from the age of Tandem's setpoint, PX4's
// odometry and status. It asks for offboard mode only when configured to,
// only after the stream has run for a while, and never again once PX4 has
// left offboard while the stream was fine: a pilot's takeover stands until
// the pilot selects offboard again.
class OffboardSupervisor {
 public:
  explicit OffboardSupervisor(const OffboardConfig& config) : config_(config) {}

  OffboardActions step(std::int64_t now_ns, std::optional<std::int64_t> last_setpoint_ns,
                       std::optional<std::int64_t> last_odometry_ns, const std::optional<Px4Status>& status);

  OffboardState state() const { return state_; }
  std::uint64_t mode_requests() const { return mode_requests_; }
  std::uint64_t arm_requests() const { return arm_requests_; }
  std::uint64_t offboard_entries() const { return offboard_entries_; }

 private:
  OffboardConfig config_;
  OffboardState state_ = OffboardState::kNoPx4;
  bool overridden_ = false;  // PX4 left offboard under a running stream
  int stream_run_ = 0;       // heartbeats since the stream last started
  std::int64_t next_request_ns_ = 0;
  std::uint64_t mode_requests_ = 0, arm_requests_ = 0, offboard_entries_ = 0;
};

}  // namespace tandem::bridge
