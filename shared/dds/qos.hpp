// The QoS of every topic, written once. A topic names a QosClass (topics.hpp);
// these functions turn the class into the writer's and the reader's QoS.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <cstdint>

#include "shared/dds/topics.hpp"

namespace tandem::dds {

// The few QoS numbers a deployment may want to tune; the rest is fixed by class.
struct QosSettings {
  double liveliness_lease_s = 1.0;  // kStatus: a node silent this long is reported lost
  double command_deadline_s = 0.3;  // kCommand: expected period of thruster commands, at most
  int obstacles_depth = 4;          // kObstacles: point sets kept for a slow reader
  int latched_depth = 2;            // kLatched: samples a late joiner receives (initial + optimised plan)
};

// Seconds as a DDS duration (whole seconds and nanoseconds), rounded to the
// nearest nanosecond: to_duration(0.3) is 0 s 300,000,000 ns. (Fast DDS's own
// Duration_t(0.3) truncates: 0 s 299,999,999 ns.)
eprosima::fastrtps::Duration_t to_duration(double seconds);

// What a writer offers for a documented deadline or liveliness lease: the
// documented value less kOfferMarginNs. An offered period must be at most the
// requested one, so a reader that asks for the documented value matches
// whichever way its own conversion rounded it (docs/dds.md, "Durations").
// Readers request the documented value itself (to_duration).
inline constexpr std::int64_t kOfferMarginNs = 1000;  // 1 us
eprosima::fastrtps::Duration_t offered_duration(double seconds);

// A QoS policy's name as the warnings print it ("deadline", "reliability").
const char* qos_policy_name(eprosima::fastdds::dds::QosPolicyId_t policy);

eprosima::fastdds::dds::DataWriterQos writer_qos(QosClass qos_class, const QosSettings& settings);
eprosima::fastdds::dds::DataReaderQos reader_qos(QosClass qos_class, const QosSettings& settings);

}  // namespace tandem::dds
