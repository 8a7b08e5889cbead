#include "shared/dds/qos.hpp"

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

eprosima::fastrtps::Duration_t to_duration(double seconds) {
  const double whole = std::floor(seconds);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(whole), static_cast<uint32_t>((seconds - whole) * 1e9));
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
