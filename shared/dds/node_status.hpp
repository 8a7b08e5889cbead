// Heartbeats and the peers that send them.
//
// Every node publishes one NodeStatus instance (keyed by its name) on
// tandem/status, reliable and transient-local with a liveliness lease. A
// PeerMonitor reads them all: a peer is "up" from its first status, and
// "lost" when its liveliness lapses (the process died or the network parted)
// or when it disposes of its instance on a clean exit.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "shared/core/clock.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"

namespace tandem::dds {

// Fills the common header of any message.
template <class Msg>
void stamp(Msg& message, const core::Clock& clock, const std::string& frame_id, const std::string& vehicle_id) {
  message.header().stamp_ns(static_cast<std::uint64_t>(clock.now_ns()));
  message.header().frame_id(frame_id);
  message.header().vehicle_id(vehicle_id);
}

class Heartbeat {
 public:
  Heartbeat(Participant& participant, const std::string& node_name, const std::string& vehicle_id,
            const core::Clock& clock);
  // Disposes of the node's instance, so peers learn of a clean exit at once.
  ~Heartbeat();

  void set_state(const std::string& state, msg::Health health = msg::HEALTH_OK, const std::string& detail = "");
  // Sets (or adds) one named counter or gauge.
  void set_value(const std::string& key, double value);
  // Publishes the status, with the participant's count of peers refused for
  // incompatible QoS ("qos_incompatible") among the values.
  void publish();

  const std::string& state() const { return status_.state(); }

 private:
  Participant& participant_;
  const core::Clock& clock_;
  Writer<msg::NodeStatus> writer_;
  msg::NodeStatus status_;
  std::chrono::steady_clock::time_point started_;  // uptime_s is wall time, whatever the clock
  std::mutex mutex_;
  std::chrono::duration<double> assert_period_;
  std::mutex assert_mutex_;
  std::condition_variable assert_wake_;
  bool stop_asserting_ = false;
  std::thread asserter_;  // last: starts once the rest exists
};

class PeerMonitor {
 public:
  // Called on the listener thread when a peer comes up (alive = true) or is lost.
  using Callback = std::function<void(const std::string& node_name, bool alive)>;

  PeerMonitor(Participant& participant, std::string self_name, Callback callback = {});

  std::vector<std::string> alive_peers() const;
  // The peers alive now, for a node's summary line: "a, b", or "none".
  std::string alive_summary() const;
  bool is_alive(const std::string& node_name) const;
  std::optional<msg::NodeStatus> last_status(const std::string& node_name) const;

 private:
  struct Peer {
    msg::NodeStatus last;
    bool alive = false;
  };
  void on_status(const msg::NodeStatus& status, const eprosima::fastdds::dds::SampleInfo& info);
  void on_liveliness(const eprosima::fastdds::dds::LivelinessChangedStatus& status);
  void on_instance_state(const eprosima::fastdds::dds::SampleInfo& info);
  void mark_lost(const std::string& name);

  std::string self_name_;
  Callback callback_;
  mutable std::mutex mutex_;
  std::map<std::string, Peer> peers_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, std::string> writer_names_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, std::string> instance_names_;
  Reader<msg::NodeStatus> reader_;  // last: it starts calling back as soon as it exists
};

}  // namespace tandem::dds
