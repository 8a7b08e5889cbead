#include "shared/dds/participant.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <random>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>
#include <memory>
#include "shared/core/network_namespace.hpp"

namespace tandem::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// The largest domain id whose well-known UDP ports still fit in 16 bits.
constexpr int kMaxDomainId = 232;
// Participants per domain reachable through the initial peer: enough for the
// three nodes, bridges, a recorder and test probes on one machine.
constexpr std::uint32_t kInitialPeersRange = 16;

rtps::Locator_t loopback_udp_locator() {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(locator, 127, 0, 0, 1);
  locator.port = 0;  // 0: the well-known port of this domain and participant id
  return locator;
}

// The lossy test transport: UDP through Fast DDS's test transport, every
// datagram this participant sends dropped with probability
// test_loss_fraction, and all of them while test_partition_file exists. It
// cannot be restricted to 127.0.0.1, so it runs only inside a network
// namespace that has nothing but loopback (the tests make one).
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> lossy_udp_transport(const DdsConfig& config) {
  if (!core::only_loopback_in_this_network_namespace()) {
    throw DdsError(
        "the lossy_udp profile runs only in a network namespace with nothing but loopback "
        "(unshare -n), never on a real network");
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = kInitialPeersRange;
  const double loss = config.test_loss_fraction;
  const std::string partition_file = config.test_partition_file;
  auto rng = std::make_shared<std::mt19937_64>(std::random_device{}());
  auto rng_mutex = std::make_shared<std::mutex>();
  udp->messages_filter_ = [loss, partition_file, rng, rng_mutex](eprosima::fastrtps::rtps::CDRMessage_t&) {
    if (!partition_file.empty() && ::access(partition_file.c_str(), F_OK) == 0) return true;
    if (loss <= 0.0) return false;
    std::lock_guard<std::mutex> lock(*rng_mutex);
    return std::uniform_real_distribution<double>(0.0, 1.0)(*rng) < loss;
  };
  return udp;
}

fdds::DomainParticipantQos loopback_qos(const std::string& name, const DdsConfig& config, bool with_shm) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  qos.transport().use_builtin_transports = false;

  if (with_shm) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(config.shm_segment_bytes);
    qos.transport().user_transports.push_back(shm);
  }
  // UDP is always there for discovery; with the whitelist it binds 127.0.0.1 only.
  if (config.profile == "lossy_udp" || config.profile == "lossy_udp_shm") {
    qos.transport().user_transports.push_back(lossy_udp_transport(config));
  } else {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    udp->maxInitialPeersRange = kInitialPeersRange;
    if (config.udp_buffer_bytes > 0) {
      udp->receiveBufferSize = config.udp_buffer_bytes;
      udp->sendBufferSize = config.udp_buffer_bytes;
    }
    qos.transport().user_transports.push_back(udp);
  }

  // Unicast discovery only: with metatraffic unicast set, no multicast
  // locator is added, so no socket joins 239.255.0.1.
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback_udp_locator());
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopback_udp_locator());
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.discovery_config.leaseDuration = to_duration(config.participant_lease_s);
  builtin.discovery_config.leaseDuration_announcementperiod =
      to_duration(std::min(3.0, config.participant_lease_s / 4.0));

  // User data: with no explicit list each transport offers its default
  // locator: shared memory (preferred between processes of one host) and UDP
  // on the whitelisted 127.0.0.1.
  return qos;
}

}  // namespace

void read_dds_config(core::ConfigReader& reader, DdsConfig& config) {
  reader.read("domain_id", config.domain_id, core::in_range(0, kMaxDomainId));
  reader.read("profile", config.profile,
              core::one_of({"loopback", "udp_loopback", "lossy_udp", "lossy_udp_shm", "field"}));
  if (reader.has("field_profile_file")) {
    reader.read("field_profile_file", config.field_profile_file, core::not_empty());
    config.field_profile_file = reader.resolve_path(config.field_profile_file);
  }
  reader.read("field_profile_name", config.field_profile_name, core::not_empty());
  double shm_mib = config.shm_segment_bytes / double(1u << 20);
  reader.read("participant_lease_s", config.participant_lease_s, core::in_range(0.2, 3600.0));
  reader.read("shm_segment_mib", shm_mib, core::in_range(0.5, 1024.0));
  config.shm_segment_bytes = static_cast<std::uint32_t>(shm_mib * double(1u << 20));
  auto security = reader.section("security");
  if (security.has("dir")) {
    security.read("dir", config.security_dir, core::not_empty());
    config.security_dir = security.resolve_path(config.security_dir);
  }
  security.read("identity", config.security_identity);
  reader.read("test_loss_fraction", config.test_loss_fraction, core::in_range(0.0, 1.0));
  reader.read("test_partition_file", config.test_partition_file);
  reader.read("liveliness_lease_s", config.qos.liveliness_lease_s, core::in_range(0.05, 60.0));
  reader.read("command_deadline_s", config.qos.command_deadline_s, core::in_range(0.01, 10.0));
  reader.read("obstacles_depth", config.qos.obstacles_depth, core::in_range(1, 100));
  reader.read("latched_depth", config.qos.latched_depth, core::in_range(1, 100));
}

int domain_id_from_environment(int fallback) {
  const char* text = std::getenv("TANDEM_DOMAIN_ID");
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > kMaxDomainId) {
    throw DdsError(std::string("TANDEM_DOMAIN_ID='") + text + "': expected an integer in [0, " +
                   std::to_string(kMaxDomainId) + "]");
  }
  return static_cast<int>(value);
}

// The DDS Security plugins and their files, on top of a transport profile.
void add_security(fdds::DomainParticipantQos& qos, const std::string& name, const DdsConfig& config) {
  if (config.security_dir.empty()) return;
  const std::string dir = "file://" + config.security_dir + "/";
  const std::string id = config.security_identity.empty() ? name : config.security_identity;
  for (const std::string& file : {std::string("ca.pem"), std::string("governance.p7s"), id + ".cert.pem",
                                  id + ".key.pem", id + ".permissions.p7s"}) {
    if (::access((config.security_dir + "/" + file).c_str(), R_OK) != 0) {
      throw DdsError("DDS Security: cannot read " + config.security_dir + "/" + file +
                     " (scripts/make_test_pki.sh makes a test set)");
    }
  }
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", dir + "ca.pem");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", dir + id + ".cert.pem");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", dir + id + ".key.pem");
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", dir + "ca.pem");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", dir + "governance.p7s");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", dir + id + ".permissions.p7s");
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

fdds::DomainParticipantQos participant_qos(const std::string& name, const DdsConfig& config) {
  if (config.profile != "field") {
    auto qos = loopback_qos(name, config, config.profile == "loopback" || config.profile == "lossy_udp_shm");
    add_security(qos, name, config);
    return qos;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(config.field_profile_file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load the DDS field profile file '" + config.field_profile_file + "'");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(config.field_profile_name, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile '" + config.field_profile_name + "' in '" + config.field_profile_file + "'");
  }
  qos.name(name);
  add_security(qos, name, config);
  return qos;
}

Participant::Participant(const std::string& name, const DdsConfig& config) : config_(config) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(config.domain_id, participant_qos(name, config));
  if (participant_ == nullptr) {
    throw DdsError("cannot create the DDS participant '" + name + "' on domain " + std::to_string(config.domain_id) +
                   " with profile '" + config.profile + "'");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create the publisher and subscriber of '" + name + "'");
  }
}

Participant::~Participant() {
  // Writers and readers (RAII wrappers) are gone by now; this removes the
  // topics, publisher and subscriber, then the participant and its
  // shared-memory segments.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

void Participant::report_incompatible_qos(const std::string& topic, bool on_writer, fdds::QosPolicyId_t policy,
                                          int count) {
  count = std::max(count, 1);
  incompatible_qos_.fetch_add(static_cast<std::uint64_t>(count), std::memory_order_relaxed);
  const char* name = qos_policy_name(policy);
  const auto now = std::chrono::steady_clock::now();
  int suppressed = 0;
  {
    std::lock_guard<std::mutex> lock(qos_warnings_mutex_);
    auto [it, first] = qos_warnings_.try_emplace(topic + (on_writer ? "|w|" : "|r|") + name);
    if (!first && now - it->second.last < std::chrono::seconds(10)) {
      it->second.suppressed += count;
      return;
    }
    it->second.last = now;
    suppressed = it->second.suppressed;
    it->second.suppressed = 0;
  }
  const std::string more = suppressed > 0 ? " (" + std::to_string(suppressed) + " more since the last warning)" : "";
  if (on_writer) {
    spdlog::warn("{}: a reader asks for QoS this writer does not offer ({}); it is not matched{}", topic, name, more);
  } else {
    spdlog::warn("{}: a writer offers QoS this reader does not accept ({}); it is not matched{}", topic, name, more);
  }
}

fdds::Topic* Participant::find_or_create_topic(const char* topic_name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(topic_name);
  if (it != topics_.end()) return it->second;
  if (participant_->register_type(type) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("cannot register type ") + type.get_type_name());
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw DdsError(std::string("cannot create topic ") + topic_name);
  }
  topics_.emplace(topic_name, topic);
  return topic;
}

}  // namespace tandem::dds
