// sim_node as another process sees it: every scenario served over DDS, and
// lockstep with usv_node on simulated time, faster than real time.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

const char* kScenarios[] = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
                            "narrow_channel", "harbour",    "crossing_vessels", "random"};

std::string sim_node() { return built_executable("sim/sim_node"); }

// Each scenario: another process receives every topic sim_node publishes
// (estimated and true vessel state, UAV state, camera frames with depth,
// range scans, the clock, the scenario's goal and, switched on here, the
// ground-truth obstacle clouds).
TEST(SimNode, ServesEveryScenarioOverDds) {
  TempConfigDir config;
  config.edit("sim_node.yaml", "  enabled: false              # (source GROUND_TRUTH)",
              "  enabled: true               # (source GROUND_TRUTH)");
  for (const char* name : kScenarios) {
    SCOPED_TRACE(name);
    DomainLease domain;
    const std::string scenario = std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
    ChildProcess listener({built_executable("tests/dds_probe"), "sim-topics", "--domain", std::to_string(domain.id()),
                           "--timeout-s", "20"},
                          temp_path(std::string("sim_listener_") + name + ".log"));
    ChildProcess sim({sim_node(), "--config", config.path("sim_node.yaml"), "--scenario", scenario, "--domain",
                      std::to_string(domain.id())},
                     temp_path(std::string("sim_") + name + ".log"));
    const auto rc = listener.wait(30s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 0) << listener.output() << sim.output();
    EXPECT_EQ(sim.stop(5s), std::optional<int>(0)) << sim.output();
    EXPECT_NE(sim.output().find(std::string("scenario '") + name + "'"), std::string::npos);
  }
}

// In real time a stamp is the wall time of the moment it stands for: the
// nodes compare stamps with their own wall clocks (the USV's prediction of
// the state to now, the camera-to-thrust latency), so the simulator's
// set-up time must not show up as a lag.
TEST(SimNode, RealTimeStampsReadAsTheWallClock) {
  TempConfigDir config;
  config.edit("sim_node.yaml", "  enabled: false              # (source GROUND_TRUTH)",
              "  enabled: true               # (source GROUND_TRUTH)");
  DomainLease domain;
  ChildProcess listener({built_executable("tests/dds_probe"), "sim-topics", "--domain", std::to_string(domain.id()),
                         "--timeout-s", "20", "--max-state-age-ms", "50"},
                        temp_path("sim_stamp_listener.log"));
  ChildProcess sim({sim_node(), "--config", config.path("sim_node.yaml"), "--domain", std::to_string(domain.id())},
                   temp_path("sim_stamps.log"));
  const auto rc = listener.wait(30s);
  EXPECT_EQ(rc, std::optional<int>(0)) << listener.output() << sim.output();
  EXPECT_NE(listener.output().find("median"), std::string::npos) << listener.output();
  EXPECT_EQ(sim.stop(5s), std::optional<int>(0)) << sim.output();
}

double speedup_of(const std::string& summary) {
  std::smatch m;
  if (std::regex_search(summary, m, std::regex(R"(s wall \(([0-9.]+)x\))"))) return std::stod(m[1]);
  return 0.0;
}

// Lockstep: sim_node waits for usv_node's answer to every state, and the
// pair runs on simulated time faster than the wall clock. The camera is off
// here: this measures the control loop (with the camera at 10 Hz rendering
// bounds the pace, see docs/benchmarks.md).
TEST(SimNode, LockstepWithTheUsvRunsFasterThanRealTime) {
  DomainLease domain;
  TempConfigDir config;
  config.edit("sim_node.yaml", "mode: realtime", "mode: lockstep");
  config.edit("sim_node.yaml", "duration_s: 0 ", "duration_s: 20 ");
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  config.edit("usv_node.yaml", "time_source: wall", "time_source: sim");
  const std::string d = std::to_string(domain.id());
  ChildProcess usv({built_executable("usv_node/usv_node"), "--config", config.path("usv_node.yaml"), "--domain", d},
                   temp_path("lockstep_usv.log"));
  // Let the USV's reader exist first, so the simulator waits for it from the start.
  std::this_thread::sleep_for(1s);
  ChildProcess sim({sim_node(), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("lockstep_sim.log"));
  const auto rc = sim.wait(60s);
  ASSERT_TRUE(rc.has_value()) << sim.output();
  EXPECT_EQ(*rc, 0) << sim.output();
  // A late joiner gets the last plan's initial and optimised trajectory
  // (transient-local, depth 2).
  ChildProcess plans({built_executable("tests/dds_probe"), "receive-plan-pair", "--domain", d, "--timeout-s", "10"},
                     temp_path("lockstep_plans.log"));
  const auto plans_rc = plans.wait(20s);
  EXPECT_EQ(plans_rc, std::optional<int>(0)) << plans.output();
  EXPECT_EQ(usv.stop(5s), std::optional<int>(0)) << usv.output();
  const std::string out = sim.output();
  EXPECT_NE(out.find("simulated 20.0 s"), std::string::npos) << out;
  EXPECT_GT(speedup_of(out), 3.0) << out;
  // The USV answered (nearly) every one of the 200 states.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(received ([0-9]+) ThrusterCommand)"))) << out;
  EXPECT_GE(std::stoi(m[1]), 190) << out;
  EXPECT_NE(usv.output().find("state: tracking"), std::string::npos) << usv.output();
}

}  // namespace
}  // namespace tandem::testing

// The Otter's own interface, served by sim_node on 127.0.0.1: a TCP client
// gets telemetry, drives the simulated hull with manual commands, and a
// sentence with a bad checksum is rejected without breaking the link.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "shared/core/nmea.hpp"

namespace tandem::testing {
namespace {

class TcpClient {
 public:
  explicit TcpClient(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~TcpClient() { ::close(fd_); }
  bool connected() const { return connected_; }
  void send(const std::string& line) { [[maybe_unused]] auto n = ::write(fd_, line.data(), line.size()); }
  // Lines received within `timeout`.
  std::vector<std::string> read_for(std::chrono::milliseconds timeout) {
    std::vector<std::string> lines;
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fd_, buffer, sizeof buffer);
      if (n <= 0) break;
      for (auto& l : splitter_.feed(std::string_view(buffer, static_cast<std::size_t>(n)))) {
        lines.push_back(l);
      }
    }
    return lines;
  }

 private:
  int fd_;
  bool connected_ = false;
  core::NmeaStreamSplitter splitter_;
};

std::optional<core::OtterGps> last_gps(const std::vector<std::string>& lines) {
  std::optional<core::OtterGps> gps;
  for (const auto& l : lines) {
    const auto parsed = core::parse_sentence(l);
    core::OtterGps g;
    if (parsed.ok() && core::decode(parsed.sentence, g) == core::NmeaError::kOk) gps = g;
  }
  return gps;
}

TEST(SimNode, ServesTheOttersOwnInterfaceOnLoopback) {
  DomainLease domain;
  TempConfigDir config;
  config.enable_otter_emulator();
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  ChildProcess sim({built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain",
                    std::to_string(domain.id())},
                   temp_path("sim_otter.log"));
  const auto port = emulated_otter_port(sim, 15s);
  ASSERT_TRUE(port) << sim.output();
  TcpClient client(std::stoi(*port));
  ASSERT_TRUE(client.connected());

  const auto at_rest = last_gps(client.read_for(1s));
  ASSERT_TRUE(at_rest) << "no PMARGPS telemetry";
  EXPECT_LT(at_rest->sog_knots, 0.2);

  client.send("$PMARMAN,0.600,0.000,0.000*00\r\n");  // bad checksum: ignored
  for (int i = 0; i < 8; ++i) {
    client.send(core::encode(core::OtterManual{0.6, 0.0, 0.0}));
    client.read_for(500ms);
  }
  const auto moving = last_gps(client.read_for(500ms));
  ASSERT_TRUE(moving);
  // 0.6 of the full surge force drives the Otter at well over 1 knot.
  EXPECT_GT(moving->sog_knots, 1.5);
  EXPECT_EQ(sim.stop(5s), std::optional<int>(0)) << sim.output();
  EXPECT_NE(sim.output().find("1 sentences rejected"), std::string::npos) << sim.output();
}

}  // namespace
}  // namespace tandem::testing
