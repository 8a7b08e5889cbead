// DDS between separate processes, on the default loopback profile: discovery
// and a large point set, late joiners, domain isolation, liveliness loss, and
// the sockets the participants open.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "shared/core/clock.hpp"
#include "shared/dds/node_status.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;
constexpr int kProbeOk = 0, kProbeTimeout = 2;

std::vector<std::string> probe(const std::string& mode, int domain, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{built_executable("tests/dds_probe"), mode, "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// (a) A uav_node-side writer and a usv_node-side reader in two processes
// find each other and a 20,000-point ObstacleCloud arrives intact.
TEST(DdsDiscovery, LargeObstacleCloudArrivesIntactBetweenProcesses) {
  DomainLease domain;
  ChildProcess reader(probe("receive-cloud", domain.id(), {"--points", "20000", "--timeout-s", "20"}),
                      temp_path("cloud_reader.log"));
  ChildProcess writer(probe("publish-cloud", domain.id(), {"--points", "20000", "--wait-reader-s", "20"}),
                      temp_path("cloud_writer.log"));
  const auto reader_rc = reader.wait(30s);
  const auto writer_rc = writer.wait(30s);
  ASSERT_TRUE(reader_rc.has_value()) << reader.output();
  EXPECT_EQ(*reader_rc, kProbeOk) << reader.output();
  ASSERT_TRUE(writer_rc.has_value()) << writer.output();
  EXPECT_EQ(*writer_rc, kProbeOk) << writer.output();
  EXPECT_NE(reader.output().find("received a cloud of 20000 points: intact"), std::string::npos) << reader.output();
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

// (b) A reader that joins after the plan was written still receives it
// (reliable, transient-local).
TEST(DdsDiscovery, LateJoinerReceivesLastTransientLocalTrajectory) {
  DomainLease domain;
  ChildProcess writer(probe("publish-plan", domain.id(), {"--plan-id", "42"}), temp_path("plan_writer.log"));
  // Let the writer publish with nobody listening.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (writer.output().find("plan 42 written") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_NE(writer.output().find("plan 42 written"), std::string::npos) << writer.output();
  std::this_thread::sleep_for(500ms);

  ChildProcess reader(probe("receive-plan", domain.id(), {"--plan-id", "42", "--timeout-s", "15"}),
                      temp_path("plan_reader.log"));
  const auto rc = reader.wait(20s);
  ASSERT_TRUE(rc.has_value()) << reader.output();
  EXPECT_EQ(*rc, kProbeOk) << reader.output();
  EXPECT_NE(reader.output().find("received plan 42: intact"), std::string::npos);
  EXPECT_EQ(writer.stop(), std::optional<int>(0)) << writer.output();
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

// (c) Participants on different domain ids never see each other, while a
// reader on the writer's own domain does (so the silence is meaningful).
TEST(DdsDiscovery, DifferentDomainsNeverSeeEachOther) {
  DomainLease domain_a;
  DomainLease domain_b;
  ASSERT_NE(domain_a.id(), domain_b.id());
  ChildProcess writer(probe("publish-cloud", domain_a.id(),
                            {"--points", "100", "--wait-reader-s", "0", "--period-s", "0.05", "--for-s", "6"}),
                      temp_path("domain_writer.log"));
  ChildProcess other_domain(probe("receive-cloud", domain_b.id(), {"--points", "100", "--timeout-s", "4"}),
                            temp_path("domain_other.log"));
  ChildProcess same_domain(probe("receive-cloud", domain_a.id(), {"--points", "100", "--timeout-s", "4"}),
                           temp_path("domain_same.log"));
  const auto other_rc = other_domain.wait(10s);
  const auto same_rc = same_domain.wait(10s);
  ASSERT_TRUE(other_rc.has_value());
  ASSERT_TRUE(same_rc.has_value());
  EXPECT_EQ(*other_rc, kProbeTimeout) << other_domain.output();
  EXPECT_NE(other_domain.output().find("(0 writers matched)"), std::string::npos) << other_domain.output();
  EXPECT_EQ(*same_rc, kProbeOk) << same_domain.output();
  EXPECT_EQ(writer.wait(15s), std::optional<int>(0)) << writer.output();
}

// (d) When the publishing process is killed (SIGKILL: no goodbye), the
// reader is told the liveliness was lost within the configured lease.
// The lease here is 1.0 s, the default of the status topic (dds.liveliness_lease_s).
TEST(DdsDiscovery, KilledWriterLosesLivelinessWithinTheLease) {
  constexpr double kLeaseS = 1.0;
  // Scheduling slack on a loaded 2-core machine: the loss is detected by a
  // timer that fires at the end of the lease.
  constexpr double kSlackS = 0.3;
  DomainLease domain;
  // The writer runs UDP-only, so SIGKILL leaves no shared-memory files behind.
  ChildProcess writer(
      probe("heartbeat", domain.id(), {"--profile", "udp_loopback", "--lease-s", std::to_string(kLeaseS)}),
      temp_path("liveliness_writer.log"));

  auto config = test_dds_config(domain.id());
  config.qos.liveliness_lease_s = kLeaseS;
  std::atomic<int> alive{0};
  std::atomic<int> not_alive_changes{0};
  std::atomic<std::int64_t> lost_at_ns{0};
  const core::SystemClock clock;
  {
    dds::Participant participant("liveliness_reader", config);
    dds::Reader<msg::NodeStatus> reader(
        participant, dds::topics::kStatus, [](const msg::NodeStatus&, const auto&) {},
        dds::ReaderEvents{[&](const eprosima::fastdds::dds::LivelinessChangedStatus& s) {
                            alive = s.alive_count;
                            if (s.not_alive_count_change > 0) {
                              ++not_alive_changes;
                              lost_at_ns = clock.now_ns();
                            }
                          },
                          {}});
    const auto until = std::chrono::steady_clock::now() + 15s;
    while (alive.load() == 0 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(alive.load(), 1) << writer.output();
    ASSERT_EQ(not_alive_changes.load(), 0);

    const std::int64_t killed_at_ns = clock.now_ns();
    writer.signal(SIGKILL);
    ASSERT_TRUE(writer.wait(5s).has_value());
    const auto wait_until = std::chrono::steady_clock::now() + 5s;
    while (not_alive_changes.load() == 0 && std::chrono::steady_clock::now() < wait_until) {
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_EQ(not_alive_changes.load(), 1) << "liveliness loss never reported";
    const double delay_s = double(lost_at_ns.load() - killed_at_ns) * 1e-9;
    std::printf("liveliness lost %.3f s after SIGKILL (lease %.1f s)\n", delay_s, kLeaseS);
    EXPECT_GT(delay_s, 0.0);
    EXPECT_LE(delay_s, kLeaseS + kSlackS);
    EXPECT_EQ(alive.load(), 0);
  }
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

// (e) The same through PeerMonitor, as the nodes see their peers, from a
// participant that, like every node, publishes a heartbeat of its own: a
// peer killed with SIGKILL is reported lost within
// the lease, by name. (With AUTOMATIC liveliness Fast DDS 2.9 would keep the
// dead peer alive for as long as the local heartbeat writer lives.)
TEST(DdsDiscovery, PeerMonitorReportsAKilledPeerLostWithinTheLease) {
  DomainLease domain;
  // UDP only, as in (d): SIGKILL leaves no shared-memory files behind.
  ChildProcess writer(probe("heartbeat", domain.id(), {"--profile", "udp_loopback", "--lease-s", "1.0"}),
                      temp_path("peer_writer.log"));
  const core::SystemClock clock;
  std::atomic<int> ups{0}, losses{0};
  std::atomic<std::int64_t> lost_at_ns{0};
  {
    dds::Participant participant("peer_reader", test_dds_config(domain.id()));
    dds::Heartbeat own(participant, "peer_reader", "test", clock);
    std::atomic<bool> stop_beating{false};
    std::thread beating([&] {
      while (!stop_beating) {
        own.publish();
        std::this_thread::sleep_for(500ms);
      }
    });
    dds::PeerMonitor peers(participant, "peer_reader", [&](const std::string& name, bool up) {
      if (name != "probe_heartbeat") return;
      if (up) {
        ++ups;
      } else {
        ++losses;
        lost_at_ns = clock.now_ns();
      }
    });
    const auto until = std::chrono::steady_clock::now() + 15s;
    while (ups.load() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
    ASSERT_EQ(ups.load(), 1) << writer.output();
    std::this_thread::sleep_for(2s);  // a while, with the local heartbeat going
    const std::int64_t killed_at_ns = clock.now_ns();
    writer.signal(SIGKILL);
    ASSERT_TRUE(writer.wait(5s).has_value());
    const auto wait_until = std::chrono::steady_clock::now() + 5s;
    while (losses.load() == 0 && std::chrono::steady_clock::now() < wait_until) std::this_thread::sleep_for(5ms);
    ASSERT_EQ(losses.load(), 1) << "the killed peer was never reported lost";
    const double delay_s = double(lost_at_ns.load() - killed_at_ns) * 1e-9;
    std::printf("peer lost %.3f s after SIGKILL (lease 1.0 s)\n", delay_s);
    EXPECT_LE(delay_s, 1.0 + 0.3);
    EXPECT_FALSE(peers.is_alive("probe_heartbeat"));
    stop_beating = true;
    beating.join();
  }
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

}  // namespace
}  // namespace tandem::testing
