#include "shared/dds/node_status.hpp"

#include <unistd.h>

namespace tandem::dds {

namespace fdds = eprosima::fastdds::dds;

Heartbeat::Heartbeat(Participant& participant, const std::string& node_name, const std::string& vehicle_id,
                     const core::Clock& clock)
    : participant_(participant),
      clock_(clock),
      writer_(participant, topics::kStatus),
      started_(std::chrono::steady_clock::now()),
      assert_period_(std::chrono::duration<double>(participant.config().qos.liveliness_lease_s / 4.0)) {
  status_.node_name(node_name);
  status_.header().vehicle_id(vehicle_id);
  status_.header().frame_id("none");
  status_.state("starting");
  status_.health(msg::HEALTH_OK);
  status_.pid(static_cast<std::uint64_t>(::getpid()));
  // The liveliness, four times a lease, whatever the node's loop is doing:
  // only a dead (or frozen) process stops it.
  asserter_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(assert_mutex_);
    while (!stop_asserting_) {
      writer_.native()->assert_liveliness();
      assert_wake_.wait_for(lock, assert_period_, [this] { return stop_asserting_; });
    }
  });
}

Heartbeat::~Heartbeat() {
  {
    std::lock_guard<std::mutex> lock(assert_mutex_);
    stop_asserting_ = true;
  }
  assert_wake_.notify_all();
  asserter_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  writer_.native()->dispose(&status_, fdds::HANDLE_NIL);
  // A moment for the peers to hear it before the participant goes.
  writer_.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500'000'000));
}

void Heartbeat::set_state(const std::string& state, msg::Health health, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_.state(state);
  status_.health(health);
  status_.detail(detail);
}

void Heartbeat::set_value(const std::string& key, double value) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& v : status_.values()) {
    if (v.key() == key) {
      v.value(value);
      return;
    }
  }
  msg::StatusValue entry;
  entry.key(key);
  entry.value(value);
  status_.values().push_back(entry);
}

void Heartbeat::publish() {
  set_value("qos_incompatible", static_cast<double>(participant_.incompatible_qos_count()));
  std::lock_guard<std::mutex> lock(mutex_);
  status_.header().stamp_ns(static_cast<std::uint64_t>(clock_.now_ns()));
  status_.uptime_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  writer_.write(status_);
}

PeerMonitor::PeerMonitor(Participant& participant, std::string self_name, Callback callback)
    : self_name_(std::move(self_name)),
      callback_(std::move(callback)),
      reader_(
          participant, topics::kStatus,
          [this](const msg::NodeStatus& s, const fdds::SampleInfo& i) { on_status(s, i); },
          ReaderEvents{[this](const fdds::LivelinessChangedStatus& s) { on_liveliness(s); },
                       [this](const fdds::SampleInfo& i) { on_instance_state(i); }}) {}

void PeerMonitor::on_status(const msg::NodeStatus& status, const fdds::SampleInfo& info) {
  if (status.node_name() == self_name_) return;
  bool came_up = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_names_[info.publication_handle] = status.node_name();
    instance_names_[info.instance_handle] = status.node_name();
    Peer& peer = peers_[status.node_name()];
    came_up = !peer.alive;
    peer.alive = true;
    peer.last = status;
  }
  if (came_up && callback_) callback_(status.node_name(), true);
}

void PeerMonitor::on_liveliness(const fdds::LivelinessChangedStatus& status) {
  // Lost: its liveliness lapsed, or its writer went away (a clean exit
  // whose goodbye did not arrive first).
  const bool lapsed = status.not_alive_count_change > 0;
  const bool removed = status.alive_count_change < 0 && status.not_alive_count_change == 0;
  if (!lapsed && !removed) return;
  std::string name;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writer_names_.find(status.last_publication_handle);
    if (it == writer_names_.end()) return;
    name = it->second;
  }
  mark_lost(name);
}

void PeerMonitor::on_instance_state(const fdds::SampleInfo& info) {
  if (info.instance_state == fdds::ALIVE_INSTANCE_STATE) return;
  std::string name;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = instance_names_.find(info.instance_handle);
    if (it == instance_names_.end()) return;
    name = it->second;
  }
  mark_lost(name);
}

void PeerMonitor::mark_lost(const std::string& name) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Peer& peer = peers_[name];
    if (!peer.alive) return;
    peer.alive = false;
  }
  if (callback_) callback_(name, false);
}

std::vector<std::string> PeerMonitor::alive_peers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, peer] : peers_) {
    if (peer.alive) names.push_back(name);
  }
  return names;
}

std::string PeerMonitor::alive_summary() const {
  std::string names;
  for (const auto& name : alive_peers()) names += (names.empty() ? "" : ", ") + name;
  return names.empty() ? "none" : names;
}

bool PeerMonitor::is_alive(const std::string& node_name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = peers_.find(node_name);
  return it != peers_.end() && it->second.alive;
}

std::optional<msg::NodeStatus> PeerMonitor::last_status(const std::string& node_name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = peers_.find(node_name);
  if (it == peers_.end()) return std::nullopt;
  return it->second.last;
}

}  // namespace tandem::dds
