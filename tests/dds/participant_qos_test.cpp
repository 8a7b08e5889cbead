// The participant profiles, checked on their QoS (no network needed).
#include "shared/dds/participant.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace tandem::dds {
namespace {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::IPLocator;

TEST(ParticipantQos, LoopbackProfileIsUdpOn127001PlusSharedMemoryWithoutMulticast) {
  DdsConfig config;
  const auto qos = participant_qos("p", config);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  const auto* shm = dynamic_cast<const SharedMemTransportDescriptor*>(qos.transport().user_transports[0].get());
  ASSERT_NE(shm, nullptr);
  EXPECT_GE(shm->segment_size(), 16u << 20);  // room for a 100k-point cloud and camera frames
  const auto* udp = dynamic_cast<const UDPv4TransportDescriptor*>(qos.transport().user_transports[1].get());
  ASSERT_NE(udp, nullptr);
  ASSERT_EQ(udp->interfaceWhiteList.size(), 1u);
  EXPECT_EQ(udp->interfaceWhiteList[0], "127.0.0.1");

  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(IPLocator::toIPv4string(*builtin.metatrafficUnicastLocatorList.begin()), "127.0.0.1");
  ASSERT_EQ(builtin.initialPeersList.size(), 1u);
  EXPECT_EQ(IPLocator::toIPv4string(*builtin.initialPeersList.begin()), "127.0.0.1");
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
}

TEST(ParticipantQos, LoopbackParticipantLeaseIsFastDdsDefaultUnlessConfigured) {
  DdsConfig config;
  auto discovery = participant_qos("p", config).wire_protocol().builtin.discovery_config;
  EXPECT_EQ(discovery.leaseDuration, eprosima::fastrtps::Duration_t(20, 0));
  EXPECT_EQ(discovery.leaseDuration_announcementperiod, eprosima::fastrtps::Duration_t(3, 0));

  auto reader = core::ConfigReader::from_string("participant_lease_s: 5.0\n", "dds.yaml");
  read_dds_config(reader, config);
  reader.finish();
  discovery = participant_qos("p", config).wire_protocol().builtin.discovery_config;
  EXPECT_EQ(discovery.leaseDuration, eprosima::fastrtps::Duration_t(5, 0));
  EXPECT_EQ(discovery.leaseDuration_announcementperiod, eprosima::fastrtps::Duration_t(1, 250000000));

  for (const char* bad : {"participant_lease_s: 0.05\n", "participant_lease_s: 7200\n"}) {
    auto r = core::ConfigReader::from_string(bad, "dds.yaml");
    EXPECT_THROW(read_dds_config(r, config), core::ConfigError) << bad;
  }
}

TEST(ParticipantQos, UdpLoopbackProfileHasNoSharedMemory) {
  DdsConfig config;
  config.profile = "udp_loopback";
  const auto qos = participant_qos("p", config);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  EXPECT_NE(dynamic_cast<const UDPv4TransportDescriptor*>(qos.transport().user_transports[0].get()), nullptr);
}

TEST(ParticipantQos, FieldProfileComesFromTheShippedXml) {
  DdsConfig config;
  config.profile = "field";
  config.field_profile_file = std::string(TANDEM_SOURCE_DIR) + "/config/dds/field_profile.xml";
  const auto qos = participant_qos("usv_node", config);
  EXPECT_EQ(qos.name().to_string(), "usv_node");
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);

  config.field_profile_name = "no_such_profile";
  EXPECT_THROW(participant_qos("usv_node", config), DdsError);
  config.field_profile_file = "/nonexistent/profile.xml";
  EXPECT_THROW(participant_qos("usv_node", config), DdsError);
}

TEST(ParticipantQos, DomainIdFromEnvironmentIsValidated) {
  ::setenv("TANDEM_DOMAIN_ID", "17", 1);
  EXPECT_EQ(domain_id_from_environment(3), 17);
  ::setenv("TANDEM_DOMAIN_ID", "300", 1);
  EXPECT_THROW(domain_id_from_environment(3), DdsError);
  ::setenv("TANDEM_DOMAIN_ID", "x", 1);
  EXPECT_THROW(domain_id_from_environment(3), DdsError);
  ::unsetenv("TANDEM_DOMAIN_ID");
  EXPECT_EQ(domain_id_from_environment(3), 3);
}

}  // namespace
}  // namespace tandem::dds

namespace tandem::dds {
namespace {

// The lossy test transport cannot be bound to 127.0.0.1: outside a network
// namespace that has nothing but loopback it refuses to start.
TEST(ParticipantQos, TheLossyTestProfileRefusesARealNetwork) {
  std::ifstream dev("/proc/net/dev");
  std::string line;
  bool other_than_lo = false;
  for (int n = 0; std::getline(dev, line); ++n) {
    if (n >= 2 && line.find(':') != std::string::npos &&
        line.substr(0, line.find(':')).find("lo") == std::string::npos) {
      other_than_lo = true;
    }
  }
  if (!other_than_lo) GTEST_SKIP() << "this machine has only loopback: nothing to refuse";
  DdsConfig config;
  config.profile = "lossy_udp";
  EXPECT_THROW(participant_qos("lossy", config), DdsError);
}

// With security, every file the plugins need must be there, or a clear error.
TEST(ParticipantQos, SecurityNamesTheFileItCannotRead) {
  DdsConfig config;
  config.security_dir = "/nonexistent/pki";
  try {
    participant_qos("usv_node", config);
    FAIL() << "no error";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/pki/ca.pem"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::dds
