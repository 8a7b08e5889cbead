// OtterLink against the simulator's OBS emulation (sim::OtterEmulator) and
// against a raw TCP peer that sends garbage, all on 127.0.0.1 with ephemeral
// ports. Every wait is a bounded loop (step + wait), never a long sleep.
#include "bridges/otter/otter_link.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "shared/core/clock.hpp"
#include "sim/otter_emulator.hpp"

namespace tandem::bridge {
namespace {

using core::NmeaError;
using sim::OtterCommandMode;

constexpr double kPi = 3.14159265358979323846;
constexpr double kWaitS = 3.0;  // upper bound of every wait; normally a few ms

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Steps the link (and calls `each` first, e.g. to refresh the command) until
// `done` holds or `timeout_s` passes.
bool pump_until(OtterLink& link, const std::function<bool()>& done, double timeout_s = kWaitS,
                const std::function<void(double)>& each = {}) {
  const double deadline = now_s() + timeout_s;
  while (true) {
    const double t = now_s();
    if (each) each(t);
    link.step(t);
    if (done()) return true;
    if (t > deadline) return false;
    link.wait(0.005);
  }
}

// Steps the link for `duration_s` (for "nothing must happen" checks).
void pump_for(OtterLink& link, double duration_s, const std::function<void(double)>& each = {}) {
  pump_until(
      link, [] { return false; }, duration_s, each);
}

OtterLinkConfig link_config(std::uint16_t port) {
  OtterLinkConfig c;
  c.port = port;
  c.reconnect_initial_s = 0.05;
  c.reconnect_max_s = 0.2;
  return c;
}

sim::OtterEmulatorConfig emulator_config(std::uint16_t port = 0) {
  sim::OtterEmulatorConfig c;
  c.port = port;
  c.telemetry_rate_hz = 50.0;
  return c;
}

sim::OtterEmulatorState moving_state() {
  sim::OtterEmulatorState s;
  s.x_m = 12.34;
  s.y_m = -45.67;
  s.psi_rad = -2.5;  // the emulator sends yaw in [0, 360): the link wraps it back
  s.u_mps = 1.5;
  s.v_mps = 0.2;
  s.r_radps = 0.1;
  s.rpm_port = 800.0;
  s.rpm_stb = -750.0;  // PMAROTR carries |rpm|
  s.power_port_w = 50.0;
  s.power_stb_w = 45.0;
  return s;
}

TEST(OtterLink, TelemetryBecomesTheVesselState) {
  core::SystemClock clock;
  sim::OtterEmulator emulator(emulator_config(), clock);
  const sim::OtterEmulatorState truth = moving_state();
  emulator.publish_state(truth);
  OtterLink link(link_config(emulator.port()));

  ASSERT_TRUE(pump_until(link, [&] { return link.vessel_state(now_s()).valid && link.motors() && link.mode(); }));
  EXPECT_TRUE(link.connected());
  const VesselState s = link.vessel_state(now_s());
  EXPECT_NEAR(s.x_m, truth.x_m, 0.03);
  EXPECT_NEAR(s.y_m, truth.y_m, 0.03);
  EXPECT_NEAR(s.psi_rad, truth.psi_rad, 1.0 * kPi / 180.0);
  EXPECT_NEAR(s.u_mps, truth.u_mps, 0.01);
  EXPECT_NEAR(s.v_mps, truth.v_mps, 0.01);
  EXPECT_NEAR(s.r_radps, truth.r_radps, 1e-3);
  EXPECT_NEAR(s.rpm_port, 800.0, 0.1);
  EXPECT_NEAR(s.rpm_stb, 750.0, 0.1);
  EXPECT_NEAR(s.power_total_w, 95.0, 0.1);
  EXPECT_EQ(s.mode, "DRIFT");  // no command yet
  EXPECT_GE(s.age_s, 0.0);
  EXPECT_LT(s.age_s, 1.0);
  EXPECT_EQ(link.stats().rejected_total(), 0u);
  EXPECT_EQ(link.stats().connects, 1u);
  EXPECT_NE(link.status(now_s()).find("connected"), std::string::npos);
}

TEST(OtterLink, CommandsArriveAsTheSameTauAndAreNormLimited) {
  core::SystemClock clock;
  sim::OtterEmulator emulator(emulator_config(), clock);
  emulator.publish_state(moving_state());
  OtterLink link(link_config(emulator.port()));
  const double tolerance_u = 0.6e-4 * link.config().max_surge_force_n;  // 4 decimals
  const double tolerance_r = 0.6e-4 * link.config().max_yaw_moment_nm;

  double tau_u = 100.0;
  double tau_r = -10.0;
  const auto refresh = [&](double t) { link.set_command(tau_u, tau_r, t); };
  ASSERT_TRUE(pump_until(
      link,
      [&] {
        const sim::OtterCommand c = emulator.latest_command();
        return c.mode == OtterCommandMode::kManual && std::abs(c.tau_u_n - tau_u) < tolerance_u;
      },
      kWaitS, refresh));
  sim::OtterCommand c = emulator.latest_command();
  EXPECT_NEAR(c.tau_u_n, 100.0, tolerance_u);
  EXPECT_NEAR(c.tau_r_nm, -10.0, tolerance_r);
  EXPECT_EQ(link.last_sent(), OtterSentCommand::kManual);

  // Far beyond the limits: clamped, then scaled to norm 1 (normalise_manual).
  tau_u = 1000.0;
  tau_r = 200.0;
  const core::OtterManual expected =
      core::normalise_manual({tau_u / link.config().max_surge_force_n, 0.0, tau_r / link.config().max_yaw_moment_nm});
  ASSERT_TRUE(pump_until(
      link,
      [&] {
        const sim::OtterCommand k = emulator.latest_command();
        return k.mode == OtterCommandMode::kManual &&
               std::abs(k.tau_u_n - expected.force_x * link.config().max_surge_force_n) < tolerance_u;
      },
      kWaitS, refresh));
  c = emulator.latest_command();
  EXPECT_NEAR(c.manual.force_x, expected.force_x, 1e-4);
  EXPECT_NEAR(c.manual.torque_z, expected.torque_z, 1e-4);
  EXPECT_LE(std::hypot(c.manual.force_x, c.manual.torque_z), 1.0 + 1e-4);
  EXPECT_NEAR(c.tau_r_nm, expected.torque_z * link.config().max_yaw_moment_nm, tolerance_r);
}

TEST(OtterLink, StaleCommandBecomesAnAbort) {
  core::SystemClock clock;
  sim::OtterEmulator emulator(emulator_config(), clock);
  emulator.publish_state(moving_state());
  OtterLinkConfig config = link_config(emulator.port());
  config.command_timeout_s = 0.3;
  config.command_rate_hz = 10.0;
  OtterLink link(config);

  ASSERT_TRUE(pump_until(
      link, [&] { return emulator.latest_command().mode == OtterCommandMode::kManual; }, kWaitS,
      [&](double t) { link.set_command(50.0, 5.0, t); }));
  const double last_command_s = now_s();
  link.set_command(50.0, 5.0, last_command_s);
  const std::uint64_t aborts_before = link.stats().aborts_sent;

  // No more set_command: an abort within the timeout plus one period.
  ASSERT_TRUE(pump_until(link, [&] { return emulator.latest_command().mode == OtterCommandMode::kAbort; }));
  const double elapsed_s = now_s() - last_command_s;
  EXPECT_LE(elapsed_s, config.command_timeout_s + 1.0 / config.command_rate_hz + 0.1);
  EXPECT_GE(elapsed_s, config.command_timeout_s);
  EXPECT_EQ(emulator.latest_command().tau_u_n, 0.0);
  EXPECT_TRUE(link.aborting(now_s()));
  EXPECT_EQ(link.last_sent(), OtterSentCommand::kAbort);
  EXPECT_GT(link.stats().aborts_sent, aborts_before);
  EXPECT_NE(link.status(now_s()).find("abort"), std::string::npos);

  // Once per period, not more: about 3 in 0.3 s at 10 Hz.
  const std::uint64_t aborts_then = link.stats().aborts_sent;
  pump_for(link, 0.3);
  EXPECT_GE(link.stats().aborts_sent - aborts_then, 2u);
  EXPECT_LE(link.stats().aborts_sent - aborts_then, 4u);
  // Every sentence sent is accepted or counted as dropped. The emulator reads
  // on its own thread: the last one may still be in flight, so it gets up to
  // a second to take it (the link is not stepped meanwhile).
  const std::uint64_t sent = link.stats().manual_sent + link.stats().aborts_sent;
  const double until = now_s() + 1.0;
  while (emulator.stats().commands_accepted + link.stats().commands_dropped < sent && now_s() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(sent, emulator.stats().commands_accepted + link.stats().commands_dropped);
}

TEST(OtterLink, ReconnectsWithBackOffAndAbortsUntilAFreshCommand) {
  core::SystemClock clock;
  auto emulator = std::make_unique<sim::OtterEmulator>(emulator_config(), clock);
  const std::uint16_t port = emulator->port();
  emulator->publish_state(moving_state());
  OtterLinkConfig config = link_config(port);
  config.command_timeout_s = 10.0;  // the abort below is the reconnect's, not the timeout's
  OtterLink link(config);

  ASSERT_TRUE(pump_until(
      link, [&] { return link.gps().has_value() && emulator->latest_command().mode == OtterCommandMode::kManual; },
      kWaitS, [&](double t) { link.set_command(80.0, 0.0, t); }));
  link.set_command(80.0, 0.0, now_s());  // the last command before the drop

  emulator.reset();  // the OBS goes away
  ASSERT_TRUE(pump_until(link, [&] { return link.stats().drops == 1; }));
  EXPECT_FALSE(link.connected());
  // Refused attempts double the delay up to reconnect_max_s.
  ASSERT_TRUE(pump_until(link, [&] { return link.stats().connect_failures >= 3; }));
  EXPECT_DOUBLE_EQ(link.reconnect_delay_s(), config.reconnect_max_s);
  EXPECT_NE(link.status(now_s()).find("retry"), std::string::npos);

  const double restart_s = now_s();
  emulator = std::make_unique<sim::OtterEmulator>(emulator_config(port), clock);
  emulator->publish_state(moving_state());
  ASSERT_TRUE(pump_until(link, [&] { return link.connected() && link.gps() && link.gps()->received_s > restart_s; }));
  EXPECT_LE(now_s() - restart_s, config.reconnect_max_s + 1.0);
  EXPECT_EQ(link.stats().connects, 2u);
  EXPECT_EQ(link.stats().drops, 1u);
  EXPECT_DOUBLE_EQ(link.reconnect_delay_s(), config.reconnect_initial_s);  // telemetry flowed

  // The old command is not fresh: the new connection gets aborts only.
  ASSERT_TRUE(pump_until(link, [&] { return emulator->latest_command().mode == OtterCommandMode::kAbort; }));
  pump_for(link, 0.25);
  EXPECT_EQ(emulator->latest_command().mode, OtterCommandMode::kAbort);
  EXPECT_TRUE(link.aborting(now_s()));

  ASSERT_TRUE(pump_until(
      link, [&] { return emulator->latest_command().mode == OtterCommandMode::kManual; }, kWaitS,
      [&](double t) { link.set_command(80.0, 0.0, t); }));
}

// A raw TCP peer on 127.0.0.1 that the test writes to directly.
class RawPeer {
 public:
  RawPeer() {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw std::runtime_error("socket()");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = 0;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
        ::listen(listen_fd_, 4) != 0 ||
        ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      ::close(listen_fd_);
      throw std::runtime_error("bind/listen 127.0.0.1");
    }
    port_ = ntohs(address.sin_port);
  }
  ~RawPeer() {
    if (client_fd_ >= 0) ::close(client_fd_);
    ::close(listen_fd_);
  }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;

  std::uint16_t port() const { return port_; }
  // Non-blocking: true once a client has been accepted.
  bool accept_client() {
    if (client_fd_ < 0) client_fd_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    return client_fd_ >= 0;
  }
  void send_text(const std::string& text) {
    std::size_t sent = 0;
    while (sent < text.size()) {
      const ssize_t n = ::send(client_fd_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) throw std::runtime_error("send()");
      sent += static_cast<std::size_t>(n);
    }
  }

 private:
  int listen_fd_ = -1;
  int client_fd_ = -1;
  std::uint16_t port_ = 0;
};

TEST(OtterLink, GarbageIsCountedByReasonAndGoodSentencesStillCount) {
  RawPeer peer;
  OtterLink link(link_config(peer.port()));
  ASSERT_TRUE(pump_until(link, [&] { return peer.accept_client() && link.connected(); }));

  const core::LocalGeodeticFrame frame(link.config().origin_lat_deg, link.config().origin_lon_deg);
  const core::GeodeticPoint where = frame.to_geodetic({100.0, -20.0});
  core::OtterGps gps;
  gps.utc_time_s = 3600.0;
  gps.lat_deg = where.lat_deg;
  gps.lon_deg = where.lon_deg;
  gps.sog_knots = 2.0;
  gps.cog_deg = 90.0;
  core::OtterImu imu;
  imu.yaw_deg = 90.0;
  imu.yaw_rate_dps = -5.0;
  std::string bad_checksum = core::encode(imu);
  bad_checksum[bad_checksum.size() - 3] = bad_checksum[bad_checksum.size() - 3] == '0' ? '1' : '0';
  const std::string unknown = core::encode_sentence("PMARXYZ", {"1", "2"});
  const std::string wrong_fields = core::encode_sentence("PMARIMU", {"1", "2"});
  const std::string not_a_number = core::encode_sentence("PMARMOD", {"MAN", "lots"});
  const std::string a_command = core::encode(core::OtterAbort{});  // not telemetry
  const std::string no_checksum = "$PMARMOD,MAN,0.5\r\n";
  const std::string overlong = "$PMARERR," + std::string(600, 'x') + "*00\r\n";
  const std::string binary = std::string("\x01\x02\xff noise", 10) + "\r\n";

  peer.send_text(binary + core::encode(gps) + bad_checksum + unknown + wrong_fields + not_a_number + a_command +
                 no_checksum + overlong + core::encode(imu) + core::encode(core::OtterError{"battery low"}) +
                 core::encode(core::OtterMode{"MAN", 0.5}));

  ASSERT_TRUE(pump_until(link, [&] { return link.mode().has_value(); }));
  const OtterLinkStats& s = link.stats();
  EXPECT_EQ(s.rejected_by(NmeaError::kChecksumMismatch), 1u);
  EXPECT_EQ(s.rejected_by(NmeaError::kUnknownSentence), 2u);  // PMARXYZ, PMARABT
  EXPECT_EQ(s.rejected_by(NmeaError::kFieldCount), 1u);
  EXPECT_EQ(s.rejected_by(NmeaError::kBadNumber), 1u);
  EXPECT_EQ(s.rejected_by(NmeaError::kNoChecksum), 1u);
  EXPECT_EQ(s.rejected_by(NmeaError::kTooLong), 1u);
  EXPECT_GE(s.rejected_by(NmeaError::kNoStart), 1u);  // the binary noise
  EXPECT_EQ(s.sentences_accepted, 4u);
  EXPECT_EQ(s.errors_received, 1u);
  ASSERT_TRUE(link.last_error());
  EXPECT_EQ(link.last_error()->value.description, "battery low");
  EXPECT_NE(link.status(now_s()).find("battery low"), std::string::npos);

  const VesselState v = link.vessel_state(now_s());
  ASSERT_TRUE(v.valid);
  EXPECT_NEAR(v.x_m, 100.0, 0.01);
  EXPECT_NEAR(v.y_m, -20.0, 0.01);
  EXPECT_NEAR(v.psi_rad, kPi / 2.0, 1e-4);
  EXPECT_NEAR(v.u_mps, 2.0 * 1852.0 / 3600.0, 1e-3);  // moving east, heading east
  EXPECT_NEAR(v.v_mps, 0.0, 1e-3);
  EXPECT_NEAR(v.r_radps, -5.0 * kPi / 180.0, 1e-4);
  EXPECT_EQ(v.mode, "MAN");
  EXPECT_TRUE(link.connected());
  EXPECT_EQ(s.drops, 0u);
}

TEST(OtterLink, ASilentPeerIsDropped) {
  RawPeer peer;  // accepts, never sends
  OtterLinkConfig config = link_config(peer.port());
  config.telemetry_timeout_s = 0.2;
  OtterLink link(config);
  ASSERT_TRUE(pump_until(link, [&] { return peer.accept_client() && link.connected(); }));
  const double connected_s = now_s();
  ASSERT_TRUE(pump_until(link, [&] { return link.stats().drops == 1; }));
  EXPECT_GE(now_s() - connected_s, config.telemetry_timeout_s);
  EXPECT_EQ(link.stats().telemetry_timeouts, 1u);
  EXPECT_FALSE(link.vessel_state(now_s()).valid);
  // No telemetry ever came: the back-off grows.
  EXPECT_GT(link.reconnect_delay_s(), config.reconnect_initial_s);
  EXPECT_NE(link.status(now_s()).find("no valid sentence"), std::string::npos);
}

std::size_t open_fds() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

TEST(OtterLink, LeavesNoSocketBehind) {
  const std::size_t before = open_fds();
  {
    core::SystemClock clock;
    auto emulator = std::make_unique<sim::OtterEmulator>(emulator_config(), clock);
    emulator->publish_state(moving_state());
    OtterLink link(link_config(emulator->port()));
    ASSERT_TRUE(pump_until(link, [&] { return link.gps().has_value(); }));
    emulator.reset();
    ASSERT_TRUE(pump_until(link, [&] { return link.stats().connect_failures >= 1; }));
  }
  EXPECT_EQ(open_fds(), before);
}

TEST(OtterLinkConfig, ReadsYamlAndRejectsBadValues) {
  auto reader = core::ConfigReader::from_string(
      "otter_link:\n  host: 192.168.1.10\n  port: 2009\n  command_rate_hz: 5\n"
      "  command_timeout_s: 1.0\n  reconnect_initial_s: 0.25\n",
      "test.yaml");
  OtterLinkConfig c;
  auto section = reader.section("otter_link");
  read_otter_link_config(section, c);
  reader.finish();
  EXPECT_EQ(c.host, "192.168.1.10");
  EXPECT_EQ(c.port, 2009);
  EXPECT_DOUBLE_EQ(c.command_rate_hz, 5.0);
  EXPECT_DOUBLE_EQ(c.command_timeout_s, 1.0);
  EXPECT_DOUBLE_EQ(c.reconnect_initial_s, 0.25);
  EXPECT_DOUBLE_EQ(c.reconnect_max_s, 5.0);

  const auto fails = [](const std::string& yaml) {
    auto r = core::ConfigReader::from_string(yaml, "bad.yaml");
    OtterLinkConfig k;
    read_otter_link_config(r, k);
    r.finish();
  };
  EXPECT_THROW(fails("host: otter.local\n"), core::ConfigError);
  EXPECT_THROW(fails("port: 0\n"), core::ConfigError);
  EXPECT_THROW(fails("command_timeout_s: -1\n"), core::ConfigError);
  EXPECT_THROW(fails("reconnect_initial_s: 2\nreconnect_max_s: 1\n"), core::ConfigError);
  EXPECT_THROW(fails("comand_rate_hz: 10\n"), core::ConfigError);  // typo: unknown key

  OtterLinkConfig bad;
  bad.max_surge_force_n = 0.0;
  EXPECT_THROW(OtterLink{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace tandem::bridge
