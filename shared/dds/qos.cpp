#include "shared/dds/qos.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::dds {

namespace fdds = eprosima::fastdds::dds;

const char* to_string(QosClass qos_class) {
  switch (qos_class) {
    case QosClass::kState:
      return "state";
    case QosClass::kSensor:
      return "sensor";
    case QosClass::kObstacles:
      return "obstacles";
    case QosClass::kLatched:
      return "latched";
    case QosClass::kCommand:
      return "command";
    case QosClass::kSetpoint:
      return "setpoint";
    case QosClass::kStatus:
      return "status";
    case QosClass::kPx4Out:
      return "px4_out";
    case QosClass::kPx4In:
      return "px4_in";
  }
  return "unknown";
}

namespace {

eprosima::fastrtps::Duration_t from_ns(std::int64_t ns) {
  constexpr std::int64_t kNsPerS = 1000000000;
  ns = std::max<std::int64_t>(ns, 0);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / kNsPerS), static_cast<uint32_t>(ns % kNsPerS));
}

}  // namespace

eprosima::fastrtps::Duration_t to_duration(double seconds) { return from_ns(std::llround(seconds * 1e9)); }

eprosima::fastrtps::Duration_t offered_duration(double seconds) {
  return from_ns(std::llround(seconds * 1e9) - kOfferMarginNs);
}

const char* qos_policy_name(fdds::QosPolicyId_t policy) {
  switch (policy) {
    case fdds::USERDATA_QOS_POLICY_ID:
      return "user data";
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case fdds::OWNERSHIPSTRENGTH_QOS_POLICY_ID:
      return "ownership strength";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case fdds::TIMEBASEDFILTER_QOS_POLICY_ID:
      return "time-based filter";
    case fdds::PARTITION_QOS_POLICY_ID:
      return "partition";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case fdds::HISTORY_QOS_POLICY_ID:
      return "history";
    case fdds::RESOURCELIMITS_QOS_POLICY_ID:
      return "resource limits";
    case fdds::ENTITYFACTORY_QOS_POLICY_ID:
      return "entity factory";
    case fdds::WRITERDATALIFECYCLE_QOS_POLICY_ID:
      return "writer data lifecycle";
    case fdds::READERDATALIFECYCLE_QOS_POLICY_ID:
      return "reader data lifecycle";
    case fdds::TOPICDATA_QOS_POLICY_ID:
      return "topic data";
    case fdds::GROUPDATA_QOS_POLICY_ID:
      return "group data";
    case fdds::TRANSPORTPRIORITY_QOS_POLICY_ID:
      return "transport priority";
    case fdds::LIFESPAN_QOS_POLICY_ID:
      return "lifespan";
    case fdds::DURABILITYSERVICE_QOS_POLICY_ID:
      return "durability service";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    case fdds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return "type consistency enforcement";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID:
      return "disable positive acks";
    case fdds::PARTICIPANTRESOURCELIMITS_QOS_POLICY_ID:
      return "participant resource limits";
    case fdds::PROPERTYPOLICY_QOS_POLICY_ID:
      return "property policy";
    case fdds::PUBLISHMODE_QOS_POLICY_ID:
      return "publish mode";
    case fdds::READERRESOURCELIMITS_QOS_POLICY_ID:
      return "reader resource limits";
    case fdds::RTPSENDPOINT_QOS_POLICY_ID:
      return "RTPS endpoint";
    case fdds::RTPSRELIABLEREADER_QOS_POLICY_ID:
      return "RTPS reliable reader";
    case fdds::RTPSRELIABLEWRITER_QOS_POLICY_ID:
      return "RTPS reliable writer";
    case fdds::TRANSPORTCONFIG_QOS_POLICY_ID:
      return "transport config";
    case fdds::TYPECONSISTENCY_QOS_POLICY_ID:
      return "type consistency";
    case fdds::WIREPROTOCOLCONFIG_QOS_POLICY_ID:
      return "wire protocol config";
    case fdds::WRITERRESOURCELIMITS_QOS_POLICY_ID:
      return "writer resource limits";
    case fdds::INVALID_QOS_POLICY_ID:
    case fdds::NEXT_QOS_POLICY_ID:
      break;
  }
  return "unknown policy";
}

namespace {

// The parts shared by writers and readers, applied to either QoS type.
template <class EntityQos>
void apply_common(QosClass qos_class, const QosSettings& s, EntityQos& qos) {
  auto& reliability = qos.reliability().kind;
  auto& durability = qos.durability().kind;
  auto& history = qos.history();
  history.kind = fdds::KEEP_LAST_HISTORY_QOS;
  history.depth = 1;
  durability = fdds::VOLATILE_DURABILITY_QOS;
  switch (qos_class) {
    case QosClass::kState:
    case QosClass::kSensor:
      reliability = fdds::BEST_EFFORT_RELIABILITY_QOS;
      break;
    case QosClass::kObstacles:
      reliability = fdds::RELIABLE_RELIABILITY_QOS;
      history.depth = s.obstacles_depth;
      break;
    case QosClass::kLatched:
      reliability = fdds::RELIABLE_RELIABILITY_QOS;
      durability = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      history.depth = s.latched_depth;
      break;
    case QosClass::kCommand:
      reliability = fdds::RELIABLE_RELIABILITY_QOS;
      qos.deadline().period = to_duration(s.command_deadline_s);
      break;
    case QosClass::kSetpoint:
      reliability = fdds::RELIABLE_RELIABILITY_QOS;
      break;
    case QosClass::kStatus:
      reliability = fdds::RELIABLE_RELIABILITY_QOS;
      durability = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      // Per writer, asserted by the Heartbeat's own thread (node_status.hpp).
      // Not AUTOMATIC: in Fast DDS 2.9 any alive AUTOMATIC writer of a
      // participant keeps every remote AUTOMATIC writer its readers match
      // alive too (fixed upstream in 2.10+), so a node, having a status
      // writer of its own, would never see a killed peer's lease expire.
      qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      qos.liveliness().lease_duration = to_duration(s.liveliness_lease_s);
      qos.liveliness().announcement_period = to_duration(s.liveliness_lease_s / 4.0);
      break;
    case QosClass::kPx4Out:
      // A best-effort reader matches PX4's writers whatever their durability.
      reliability = fdds::BEST_EFFORT_RELIABILITY_QOS;
      break;
    case QosClass::kPx4In:
      reliability = fdds::RELIABLE_RELIABILITY_QOS;
      history.depth = 10;
      break;
  }
  // Data sharing needs bounded types; the mission's types are not. Keep the
  // choice explicit rather than automatic.
  qos.data_sharing().off();
}

}  // namespace

fdds::DataWriterQos writer_qos(QosClass qos_class, const QosSettings& settings) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(qos_class, settings, qos);
  // PX4 writes what it publishes transient-local (the emulation does the same).
  if (qos_class == QosClass::kPx4Out) qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  // A deadline or lease is offered a hair under its documented value, which
  // readers request: offered <= requested holds however a client rounds.
  if (qos_class == QosClass::kCommand) qos.deadline().period = offered_duration(settings.command_deadline_s);
  if (qos_class == QosClass::kStatus) qos.liveliness().lease_duration = offered_duration(settings.liveliness_lease_s);
  // Sensor samples (camera frames, scans) are written reliable, keep-last 1:
  // Tandem's readers are best-effort (through shared memory nothing is lost,
  // and nothing is repaired or acknowledged), while a client on UDP alone can
  // ask for reliable and have the fragments it lost sent again instead of
  // losing the frame (measured in docs/dds.md). Keep-last 1: a frame not
  // whole when the next is written is given up, never waited for.
  if (qos_class == QosClass::kSensor) qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // Samples of a few MiB (camera frames, large point sets) are written from
  // the caller's thread; the memory policy grows the pools when needed.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

fdds::DataReaderQos reader_qos(QosClass qos_class, const QosSettings& settings) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(qos_class, settings, qos);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

}  // namespace tandem::dds
