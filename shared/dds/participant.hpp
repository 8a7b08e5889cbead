// A DDS participant with Tandem's transport profiles, behind RAII.
//
// Default profile "loopback": UDPv4 bound to 127.0.0.1 only (whitelist,
// unicast discovery through the initial peer 127.0.0.1, no multicast at all)
// plus shared memory sized for camera frames and large point sets. Nothing
// leaves the machine. "field" opens real interfaces from an XML profile, and
// only when a user asks for it.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "shared/core/config_reader.hpp"
#include "shared/dds/qos.hpp"
#include "shared/dds/topics.hpp"

namespace tandem::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DdsConfig {
  int domain_id = 0;  // nodes: overridden by TANDEM_DOMAIN_ID, then by --domain
  // loopback:     UDP on 127.0.0.1 + shared memory (default)
  // udp_loopback: UDP on 127.0.0.1 only (tests that partition the network:
  //               shared memory ignores network namespaces)
  // lossy_udp:    tests only, inside a network namespace with nothing but
  //               loopback: UDP through Fast DDS's test transport, dropping
  //               what this participant sends (test_loss_fraction, partition)
  // lossy_udp_shm: the same plus shared memory (peers on this host that have
  //               it too bypass the loss)
  // field:        the XML profile below: real interfaces, for real vehicles
  std::string profile = "loopback";
  // DDS Security (off while security_dir is empty): the folder
  // scripts/make_test_pki.sh (or your own PKI) fills: ca.pem,
  // governance.p7s, <identity>.cert.pem, <identity>.key.pem and
  // <identity>.permissions.p7s. Authentication PKI-DH, access control by
  // the signed governance and permissions, AES-GCM encryption.
  std::string security_dir;
  std::string security_identity;    // empty: the participant's name
  double test_loss_fraction = 0.0;  // lossy_udp: each datagram sent is dropped with this probability
  std::string test_partition_file;  // lossy_udp: while this file exists, every datagram is dropped
  std::string field_profile_file = "config/dds/field_profile.xml";  // in YAML: relative to that file
  std::string field_profile_name = "tandem_field_participant";
  // Shared-memory segment per participant: room for several camera frames
  // (640x480 RGB + depth + stereo pair is ~2.1 MB) and 100k-point clouds in
  // flight. Large samples still travel as 64 KB fragments (the smallest
  // transport's message size), but through shared memory, not the network stack.
  std::uint32_t shm_segment_bytes = 32u << 20;
  // UDP socket buffers of the loopback profiles, in bytes; 0: the system's
  // default (net.core.rmem_default, 208 KiB on Debian 12; the kernel caps a
  // larger value at net.core.rmem_max). A camera frame is 33 datagrams sent
  // at once: a best-effort reader on UDP alone keeps it whole only if its
  // buffer holds them (docs/dds.md, "Camera frames over UDP").
  std::uint32_t udp_buffer_bytes = 0;
  // Participant lease (loopback profiles; the field profile sets its own in
  // its XML): a peer silent this long is dropped from discovery.
  double participant_lease_s = 20.0;
  QosSettings qos;
};

// Reads the "dds" section of a node's YAML into `config`.
void read_dds_config(core::ConfigReader& reader, DdsConfig& config);

// The domain id in TANDEM_DOMAIN_ID when set (0..232), else `fallback`.
// Throws DdsError when the variable holds anything but such a number.
int domain_id_from_environment(int fallback);

// The participant QoS of `config.profile` (the field profile read from its
// XML file). Throws DdsError when the XML or the profile cannot be loaded.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const std::string& name, const DdsConfig& config);

class Participant {
 public:
  Participant(const std::string& name, const DdsConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic for `t`, created (and its type registered) on first use.
  template <class Msg>
  eprosima::fastdds::dds::Topic* topic(const Topic<Msg>& t) {
    return find_or_create_topic(t.name, eprosima::fastdds::dds::TypeSupport(new typename PubSubTypeOf<Msg>::type()));
  }

  eprosima::fastdds::dds::DomainParticipant* native() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const DdsConfig& config() const { return config_; }
  int domain_id() const { return config_.domain_id; }

  // Pairings refused for incompatible QoS: a remote reader asking for more
  // than one of this participant's writers offers, or a remote writer
  // offering less than one of its readers asks, each counted once. A node
  // can carry it in its NodeStatus ("qos_incompatible").
  std::uint64_t incompatible_qos_count() const { return incompatible_qos_.load(std::memory_order_relaxed); }

  // Called by Writer and Reader from their listeners (the listener thread):
  // counts `count` refused pairings on `topic` and logs a warning naming the
  // topic and `policy`, at most one per topic, side and policy every 10 s.
  void report_incompatible_qos(const std::string& topic, bool on_writer, eprosima::fastdds::dds::QosPolicyId_t policy,
                               int count);

 private:
  eprosima::fastdds::dds::Topic* find_or_create_topic(const char* topic_name, eprosima::fastdds::dds::TypeSupport type);

  DdsConfig config_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::atomic<std::uint64_t> incompatible_qos_{0};
  struct QosWarning {
    std::chrono::steady_clock::time_point last;
    int suppressed = 0;
  };
  std::mutex qos_warnings_mutex_;
  std::map<std::string, QosWarning> qos_warnings_;  // by topic, side and policy
};

}  // namespace tandem::dds
