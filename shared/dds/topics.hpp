// Every topic of the mission, in one place: its name, its message type and
// the QoS class that governs it (see qos.hpp, and the table in docs/dds.md).
#pragma once

#include "CameraFramePubSubTypes.h"
#include "ClockPubSubTypes.h"
#include "MissionGoalPubSubTypes.h"
#include "NodeStatusPubSubTypes.h"
#include "ObstacleCloudPubSubTypes.h"
#include "ObstacleTracksPubSubTypes.h"
#include "RangeScanPubSubTypes.h"
#include "ThrusterCommandPubSubTypes.h"
#include "TrajectoryPubSubTypes.h"
#include "UavSetpointPubSubTypes.h"
#include "UavStatePubSubTypes.h"
#include "VesselStatePubSubTypes.h"

namespace tandem::dds {

// How a topic's samples must travel. Each class maps to one writer and one
// reader QoS in qos.cpp; every topic names exactly one class.
enum class QosClass {
  kState,      // best-effort, volatile, keep-last 1: only the newest matters
  kSensor,     // written reliable, read best-effort; volatile, keep-last 1; large samples (camera, scan)
  kObstacles,  // reliable, volatile, keep-last 4: no point set is silently lost
  kLatched,    // reliable, transient-local, keep-last 2: a late joiner gets the last ones
  kCommand,    // reliable, volatile, keep-last 1, with a deadline the vessel side watches
  kSetpoint,   // reliable, volatile, keep-last 1
  kStatus,     // reliable, transient-local, keep-last 1 per node, liveliness lease
  // PX4's own topics (px4_topics.hpp), with the QoS of its uXRCE-DDS bridge:
  kPx4Out,  // fmu/out: best-effort; PX4 writes transient-local keep-last 1, Tandem reads volatile
  kPx4In,   // fmu/in: reliable, volatile, keep-last 10 (PX4's readers are best-effort)
};

const char* to_string(QosClass qos_class);

// Binds a topic name to its message type at compile time, so a writer of the
// wrong type for a topic does not compile.
template <class Msg>
struct Topic {
  const char* name;
  QosClass qos;
};

// The generated PubSubType of each message.
template <class Msg>
struct PubSubTypeOf;
#define TANDEM_PUBSUB_TYPE(Msg)        \
  template <>                          \
  struct PubSubTypeOf<msg::Msg> {      \
    using type = msg::Msg##PubSubType; \
  };
TANDEM_PUBSUB_TYPE(VesselState)
TANDEM_PUBSUB_TYPE(UavState)
TANDEM_PUBSUB_TYPE(CameraFrame)
TANDEM_PUBSUB_TYPE(ObstacleCloud)
TANDEM_PUBSUB_TYPE(ObstacleTracks)
TANDEM_PUBSUB_TYPE(RangeScan)
TANDEM_PUBSUB_TYPE(MissionGoal)
TANDEM_PUBSUB_TYPE(Trajectory)
TANDEM_PUBSUB_TYPE(ThrusterCommand)
TANDEM_PUBSUB_TYPE(UavSetpoint)
TANDEM_PUBSUB_TYPE(NodeStatus)
TANDEM_PUBSUB_TYPE(Clock)
#undef TANDEM_PUBSUB_TYPE

namespace topics {
// name                                       from -> to
inline constexpr Topic<msg::VesselState> kVesselState{
    "tandem/usv/state", QosClass::kState};  // sim / otter bridge -> usv, uav (the navigation estimate)
inline constexpr Topic<msg::VesselState> kVesselStateTrue{
    "tandem/sim/usv_state_true", QosClass::kState};  // sim -> loggers, evaluation (ground truth)
inline constexpr Topic<msg::UavState> kUavState{"tandem/uav/state", QosClass::kState};     // sim / px4 bridge -> uav
inline constexpr Topic<msg::CameraFrame> kCamera{"tandem/uav/camera", QosClass::kSensor};  // sim / camera -> uav
inline constexpr Topic<msg::ObstacleCloud> kObstacles{"tandem/uav/obstacles", QosClass::kObstacles};  // uav -> usv
inline constexpr Topic<msg::ObstacleTracks> kTracks{"tandem/usv/tracks", QosClass::kObstacles};       // usv -> loggers
inline constexpr Topic<msg::ObstacleTracks> kTracksTrue{
    "tandem/sim/tracks_true", QosClass::kObstacles};  // sim -> loggers, evaluation (ground truth)
inline constexpr Topic<msg::RangeScan> kRangeScan{"tandem/usv/scan", QosClass::kSensor};  // sim -> usv
inline constexpr Topic<msg::MissionGoal> kGoal{"tandem/usv/goal", QosClass::kLatched};    // operator -> usv
inline constexpr Topic<msg::Trajectory> kPlan{"tandem/usv/plan", QosClass::kLatched};     // usv -> uav, loggers
inline constexpr Topic<msg::ThrusterCommand> kThrust{"tandem/usv/thrust",
                                                     QosClass::kCommand};  // usv -> sim / otter bridge
inline constexpr Topic<msg::UavSetpoint> kUavSetpoint{"tandem/uav/setpoint",
                                                      QosClass::kSetpoint};           // uav -> sim / px4 bridge
inline constexpr Topic<msg::NodeStatus> kStatus{"tandem/status", QosClass::kStatus};  // every node -> every node
inline constexpr Topic<msg::Clock> kClock{"tandem/clock", QosClass::kState};          // sim -> every node
}  // namespace topics

}  // namespace tandem::dds
