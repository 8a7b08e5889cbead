// The QoS of every topic, written once. A topic names a QosClass (topics.hpp);
// these functions turn the class into the writer's and the reader's QoS.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "shared/dds/topics.hpp"

namespace tandem::dds {

// The few QoS numbers a deployment may want to tune; the rest is fixed by class.
struct QosSettings {
  double liveliness_lease_s = 1.0;  // kStatus: a node silent this long is reported lost
  double command_deadline_s = 0.3;  // kCommand: expected period of thruster commands, at most
  int obstacles_depth = 4;          // kObstacles: point sets kept for a slow reader
  int latched_depth = 2;            // kLatched: samples a late joiner receives (initial + optimised plan)
};

// Seconds as a DDS duration (whole seconds and nanoseconds).
eprosima::fastrtps::Duration_t to_duration(double seconds);

eprosima::fastdds::dds::DataWriterQos writer_qos(QosClass qos_class, const QosSettings& settings);
eprosima::fastdds::dds::DataReaderQos reader_qos(QosClass qos_class, const QosSettings& settings);

}  // namespace tandem::dds
