#include "sim/otter_emulator.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace tandem::sim {
namespace {

using namespace std::chrono_literals;
using core::NmeaError;

constexpr double kPi = 3.14159265358979323846;
constexpr auto kWait = 3s;  // upper bound of every wait; normally a few ms

// Polls `done` every millisecond until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = kWait) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

// A TCP client on 127.0.0.1 (the bridge's side), with bounded waits.
class TestClient {
 public:
  explicit TestClient(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket()");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
      ::close(fd_);
      throw std::runtime_error("connect(127.0.0.1)");
    }
  }
  ~TestClient() { close(); }
  TestClient(const TestClient&) = delete;
  TestClient& operator=(const TestClient&) = delete;

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  void send(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      ASSERT_GT(n, 0) << "send failed";
      sent += static_cast<std::size_t>(n);
    }
  }

  // Reads until a valid sentence with `id` arrives; nullopt on timeout or EOF.
  // Every line received must be a valid sentence (counted in bad_lines()).
  std::optional<core::NmeaSentence> next(std::string_view id, std::chrono::milliseconds timeout = kWait) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      while (!pending_.empty()) {
        const std::string line = pending_.front();
        pending_.erase(pending_.begin());
        const core::NmeaParseResult r = core::parse_sentence(line);
        if (!r.ok()) {
          ++bad_lines_;
          continue;
        }
        if (r.sentence.id == id) return r.sentence;
      }
      if (!read_some(deadline)) return std::nullopt;
    }
  }

  // True when the server closes the connection within `timeout`.
  bool closed_by_peer(std::chrono::milliseconds timeout = kWait) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (read_some(deadline)) {
    }
    return eof_;
  }

  int bad_lines() const { return bad_lines_; }

 private:
  // One poll + recv; false on timeout or EOF.
  bool read_some(std::chrono::steady_clock::time_point deadline) {
    if (eof_ || fd_ < 0) return false;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    for (std::string& l : splitter_.feed(std::string_view(buffer, static_cast<std::size_t>(n)))) {
      pending_.push_back(std::move(l));
    }
    return true;
  }

  int fd_ = -1;
  bool eof_ = false;
  int bad_lines_ = 0;
  core::NmeaStreamSplitter splitter_;
  std::vector<std::string> pending_;
};

OtterEmulatorConfig test_config() {
  OtterEmulatorConfig c;
  c.port = 0;                  // ephemeral
  c.telemetry_rate_hz = 50.0;  // short waits in tests
  c.command_timeout_s = 3.0;
  return c;
}

OtterEmulatorState moving_state() {
  OtterEmulatorState s;
  s.x_m = 123.456;
  s.y_m = -78.9;
  s.psi_rad = -0.5 + 2.0 * kPi;  // unwrapped: heading 331.35 deg
  s.u_mps = 1.5;
  s.v_mps = 0.2;
  s.r_radps = 0.05;
  s.rpm_port = -640.0;  // signed in, |rpm| out
  s.rpm_stb = 700.0;
  s.power_port_w = 80.5;
  s.power_stb_w = 95.0;
  s.mode = "MAN";
  return s;
}

// Sends `line` and waits until the emulator has accepted one more command.
void send_command(OtterEmulator& emulator, TestClient& client, const std::string& line) {
  const std::uint64_t before = emulator.latest_command().sequence;
  client.send(line);
  ASSERT_TRUE(eventually([&] { return emulator.latest_command().sequence > before; }))
      << "command not accepted: " << line;
}

TEST(OtterEmulator, BindsLoopbackOnAnEphemeralPort) {
  const core::ManualClock clock;
  const OtterEmulator emulator(test_config(), clock);
  EXPECT_NE(emulator.port(), 0);
  EXPECT_EQ(emulator.bound_address(), "127.0.0.1");
  EXPECT_FALSE(emulator.client_connected());
}

TEST(OtterEmulator, RejectsInvalidConfig) {
  const core::ManualClock clock;
  OtterEmulatorConfig c = test_config();
  c.telemetry_rate_hz = 0.0;
  EXPECT_THROW(OtterEmulator(c, clock), std::invalid_argument);
  c = test_config();
  c.max_yaw_moment_nm = -1.0;
  EXPECT_THROW(OtterEmulator(c, clock), std::invalid_argument);
  c = test_config();
  c.origin_lat_deg = 95.0;
  EXPECT_THROW(OtterEmulator(c, clock), std::invalid_argument);
  c = test_config();
  c.fuel_fraction = std::nan("");
  EXPECT_THROW(OtterEmulator(c, clock), std::invalid_argument);
}

TEST(OtterEmulator, PortInUseIsASystemError) {
  const core::ManualClock clock;
  const OtterEmulator first(test_config(), clock);
  OtterEmulatorConfig c = test_config();
  c.port = first.port();
  EXPECT_THROW(OtterEmulator(c, clock), std::system_error);
}

TEST(OtterEmulator, DefaultLimitsAreTheDefaultHulls) {
  const core::OtterModel model;
  const ManualCommandLimits limits = manual_command_limits(model);
  const OtterEmulatorConfig c;
  EXPECT_NEAR(limits.max_surge_force_n, 2.0 * model.max_thrust_n(), 1e-9);
  EXPECT_NEAR(c.max_surge_force_n, limits.max_surge_force_n, 0.01);
  EXPECT_NEAR(c.max_yaw_moment_nm, limits.max_yaw_moment_nm, 0.01);
  // The pure yaw moment is what the reverse thrust allows.
  EXPECT_NEAR(limits.max_yaw_moment_nm, -2.0 * model.min_thrust_n() * model.params().lever_arm_m, 1e-9);
  // rpm: full forward thrust on both is n_max.
  const PropellerRpm rpm = propeller_rpm_from_tau(model, core::HullControl(limits.max_surge_force_n, 0.0));
  EXPECT_NEAR(rpm.port, model.params().n_max_radps * 60.0 / (2.0 * kPi), 1e-6);
  EXPECT_NEAR(rpm.starboard, rpm.port, 1e-9);
  // A pure turn to starboard: port ahead, starboard astern.
  const PropellerRpm turn = propeller_rpm_from_tau(model, core::HullControl(0.0, 20.0));
  EXPECT_GT(turn.port, 0.0);
  EXPECT_LT(turn.starboard, 0.0);
}

TEST(OtterEmulator, TelemetryReproducesThePublishedState) {
  // Day 11574 of the Unix epoch (2001-09-08), 12:34:56.78 UTC.
  core::ManualClock clock(core::seconds_to_ns(11574.0 * 86400.0 + 45296.78));
  OtterEmulator emulator(test_config(), clock);
  const OtterEmulatorState state = moving_state();
  emulator.publish_state(state);
  TestClient client(emulator.port());

  const std::optional<core::NmeaSentence> gps_s = client.next(core::kPmarGps);
  const std::optional<core::NmeaSentence> imu_s = client.next(core::kPmarImu);
  const std::optional<core::NmeaSentence> otr_s = client.next(core::kPmarOtr);
  const std::optional<core::NmeaSentence> mod_s = client.next(core::kPmarMod);
  ASSERT_TRUE(gps_s && imu_s && otr_s && mod_s);
  EXPECT_EQ(client.bad_lines(), 0);

  core::OtterGps gps;
  core::OtterImu imu;
  core::OtterMotors motors;
  core::OtterMode mode;
  ASSERT_EQ(core::decode(*gps_s, gps), NmeaError::kOk);
  ASSERT_EQ(core::decode(*imu_s, imu), NmeaError::kOk);
  ASSERT_EQ(core::decode(*otr_s, motors), NmeaError::kOk);
  ASSERT_EQ(core::decode(*mod_s, mode), NmeaError::kOk);

  // Position: back through the same origin, within 5 cm (in fact ~2 mm, the
  // 1e-6 minute resolution).
  const OtterEmulatorConfig c = test_config();
  const core::LocalGeodeticFrame frame(c.origin_lat_deg, c.origin_lon_deg);
  const core::LocalPoint p = frame.to_local(core::GeodeticPoint{gps.lat_deg, gps.lon_deg});
  EXPECT_NEAR(p.north_m, state.x_m, 0.05);
  EXPECT_NEAR(p.east_m, state.y_m, 0.05);
  EXPECT_NEAR(std::hypot(p.north_m - state.x_m, p.east_m - state.y_m), 0.0, 0.005);
  EXPECT_NEAR(gps.utc_time_s, 45296.78, 1e-6);
  // Speed and course over ground from the body velocity.
  const double v_north = state.u_mps * std::cos(state.psi_rad) - state.v_mps * std::sin(state.psi_rad);
  const double v_east = state.u_mps * std::sin(state.psi_rad) + state.v_mps * std::cos(state.psi_rad);
  EXPECT_NEAR(gps.sog_knots, std::hypot(1.5, 0.2) * 3600.0 / 1852.0, 1e-3);
  double cog = std::atan2(v_east, v_north) * 180.0 / kPi;
  if (cog < 0.0) cog += 360.0;
  EXPECT_NEAR(gps.cog_deg, cog, 0.01);

  // Heading in degrees [0, 360), rate in deg/s.
  EXPECT_NEAR(imu.yaw_deg, 360.0 - 0.5 * 180.0 / kPi, 1e-3);
  EXPECT_NEAR(imu.yaw_rate_dps, 0.05 * 180.0 / kPi, 1e-3);
  EXPECT_EQ(imu.roll_deg, 0.0);
  EXPECT_EQ(imu.pitch_deg, 0.0);

  EXPECT_DOUBLE_EQ(motors.rpm_port, 640.0);
  EXPECT_DOUBLE_EQ(motors.rpm_stb, 700.0);
  EXPECT_DOUBLE_EQ(motors.power_port_w, 80.5);
  EXPECT_DOUBLE_EQ(motors.power_stb_w, 95.0);
  EXPECT_DOUBLE_EQ(motors.power_total_w, 175.5);
  EXPECT_EQ(motors.battery_count, c.battery_count);

  EXPECT_EQ(mode.mode, "MAN");
  EXPECT_DOUBLE_EQ(mode.fuel_fraction, c.fuel_fraction);

  // The newest state wins.
  OtterEmulatorState moved = state;
  moved.x_m = -50.0;
  moved.psi_rad = 0.25;
  emulator.publish_state(moved);
  ASSERT_TRUE(eventually([&] {
    const auto s = client.next(core::kPmarImu);
    core::OtterImu i;
    return s && core::decode(*s, i) == NmeaError::kOk && std::abs(i.yaw_deg - 14.324) < 1e-3;
  }));
  EXPECT_GT(emulator.stats().telemetry_sets_sent, 1u);
}

TEST(OtterEmulator, NothingIsSentBeforeTheFirstState) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  TestClient client(emulator.port());
  ASSERT_TRUE(eventually([&] { return emulator.client_connected(); }));
  EXPECT_FALSE(client.next(core::kPmarGps, 100ms).has_value());  // 5 telemetry periods
  emulator.publish_state(OtterEmulatorState{});
  EXPECT_TRUE(client.next(core::kPmarGps).has_value());
}

TEST(OtterEmulator, ManualCommandIsScaledToTau) {
  core::ManualClock clock(core::seconds_to_ns(1000.0));
  OtterEmulator emulator(test_config(), clock);
  TestClient client(emulator.port());
  const OtterEmulatorConfig c = test_config();

  EXPECT_EQ(emulator.latest_command().mode, OtterCommandMode::kNone);
  send_command(emulator, client, core::encode(core::OtterManual{0.5, 0.0, -0.2}));
  OtterCommand cmd = emulator.latest_command();
  EXPECT_EQ(cmd.mode, OtterCommandMode::kManual);
  EXPECT_FALSE(cmd.timed_out);
  EXPECT_NEAR(cmd.tau_u_n, 0.5 * c.max_surge_force_n, 1e-9);
  EXPECT_NEAR(cmd.tau_r_nm, -0.2 * c.max_yaw_moment_nm, 1e-9);
  EXPECT_DOUBLE_EQ(cmd.received_s, 1000.0);
  EXPECT_EQ(cmd.sequence, 1u);

  // A vector longer than 1 (hand-written, as a careless bridge might send
  // it) is scaled down to norm 1, as the OBS does; force_y is ignored.
  send_command(emulator, client, core::encode_sentence("PMARMAN", {"0.8", "0.1", "0.8"}));
  cmd = emulator.latest_command();
  const double norm = std::sqrt(0.8 * 0.8 + 0.1 * 0.1 + 0.8 * 0.8);
  EXPECT_NEAR(cmd.tau_u_n, 0.8 / norm * c.max_surge_force_n, 1e-9);
  EXPECT_NEAR(cmd.tau_r_nm, 0.8 / norm * c.max_yaw_moment_nm, 1e-9);
  EXPECT_EQ(emulator.stats().commands_accepted, 2u);
  EXPECT_EQ(emulator.stats().rejected_total(), 0u);

  // The mode the OBS reports follows the command when the simulator leaves it empty.
  emulator.publish_state(OtterEmulatorState{});
  const auto mod = client.next(core::kPmarMod);
  core::OtterMode mode;
  ASSERT_TRUE(mod && core::decode(*mod, mode) == NmeaError::kOk);
  EXPECT_EQ(mode.mode, "MAN");
}

TEST(OtterEmulator, BadInputIsRejectedAndCountedWhileTheConnectionStaysUsable) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  emulator.publish_state(moving_state());
  TestClient client(emulator.port());
  const OtterEmulatorConfig c = test_config();

  client.send("$PMARMAN,1.0000,0.0000,0.0000*00\r\n");                   // checksum mismatch
  client.send("\x01\x02 line noise\r\n");                                // not a sentence
  client.send(core::encode_sentence("PMARMAN", {"0.5", "0.0"}));         // missing field
  client.send(core::encode_sentence("PMARMAN", {"nan", "0.0", "0.0"}));  // NaN
  client.send(core::encode_sentence("PMARMAN", {"1.5", "0.0", "0.0"}));  // out of range
  client.send(core::encode_sentence("PMARXYZ", {"1"}));                  // unknown id
  client.send(core::encode(core::OtterGps{}));                           // telemetry, not a command
  client.send("$PMARMAN," + std::string(1000, '9') + "\r\n");            // over-long
  // ... and the connection still works: a good command after all of it.
  send_command(emulator, client, core::encode(core::OtterManual{0.3, 0.0, 0.0}));

  const OtterCommand cmd = emulator.latest_command();
  EXPECT_NEAR(cmd.tau_u_n, 0.3 * c.max_surge_force_n, 1e-9);  // none of the bad ones applied
  EXPECT_EQ(cmd.sequence, 1u);
  const OtterEmulatorStats stats = emulator.stats();
  EXPECT_EQ(stats.rejected_by(NmeaError::kChecksumMismatch), 1u);
  EXPECT_EQ(stats.rejected_by(NmeaError::kNoStart), 1u);
  EXPECT_EQ(stats.rejected_by(NmeaError::kFieldCount), 1u);
  EXPECT_EQ(stats.rejected_by(NmeaError::kNotFinite), 1u);
  EXPECT_EQ(stats.rejected_by(NmeaError::kOutOfRange), 1u);
  EXPECT_EQ(stats.rejected_by(NmeaError::kUnknownSentence), 2u);
  EXPECT_EQ(stats.rejected_by(NmeaError::kTooLong), 1u);
  EXPECT_EQ(stats.rejected_total(), 8u);
  EXPECT_EQ(stats.commands_accepted, 1u);
  EXPECT_TRUE(emulator.client_connected());
  EXPECT_TRUE(client.next(core::kPmarGps).has_value());  // telemetry still flows
  EXPECT_EQ(stats.clients_accepted, 1u);
}

TEST(OtterEmulator, SurvivesRandomBytes) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  emulator.publish_state(moving_state());
  TestClient client(emulator.port());
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::string noise(256 * 1024, '\0');
  for (char& ch : noise) ch = static_cast<char>(byte(rng));
  client.send(noise);
  // A terminator ends whatever partial line the noise left, then a command.
  send_command(emulator, client, "\r\n" + core::encode(core::OtterAbort{}));
  EXPECT_EQ(emulator.latest_command().mode, OtterCommandMode::kAbort);
  EXPECT_GT(emulator.stats().rejected_total(), 0u);
  EXPECT_TRUE(client.next(core::kPmarImu).has_value());
}

TEST(OtterEmulator, AbortGivesZeroThrust) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  TestClient client(emulator.port());

  send_command(emulator, client, core::encode(core::OtterManual{0.8, 0.0, 0.3}));
  EXPECT_GT(emulator.latest_command().tau_u_n, 0.0);
  send_command(emulator, client, core::encode(core::OtterAbort{}));
  OtterCommand cmd = emulator.latest_command();
  EXPECT_EQ(cmd.mode, OtterCommandMode::kAbort);
  EXPECT_EQ(cmd.tau_u_n, 0.0);
  EXPECT_EQ(cmd.tau_r_nm, 0.0);

  // The public driver sends "$PMARABT" with no checksum: honoured, counted.
  send_command(emulator, client, core::encode(core::OtterManual{0.8, 0.0, 0.3}));
  send_command(emulator, client, "$PMARABT\r\n");
  cmd = emulator.latest_command();
  EXPECT_EQ(cmd.mode, OtterCommandMode::kAbort);
  EXPECT_EQ(cmd.tau_u_n, 0.0);
  EXPECT_EQ(emulator.stats().aborts_without_checksum, 1u);
  EXPECT_EQ(emulator.stats().rejected_total(), 0u);

  emulator.publish_state(OtterEmulatorState{});
  const auto mod = client.next(core::kPmarMod);
  core::OtterMode mode;
  ASSERT_TRUE(mod && core::decode(*mod, mode) == NmeaError::kOk);
  EXPECT_EQ(mode.mode, "DRIFT");
}

TEST(OtterEmulator, CommandTimeoutDrifts) {
  core::ManualClock clock(core::seconds_to_ns(500.0));
  OtterEmulatorConfig c = test_config();
  c.command_timeout_s = 3.0;
  OtterEmulator emulator(c, clock);
  TestClient client(emulator.port());

  send_command(emulator, client, core::encode(core::OtterManual{0.5, 0.0, 0.5}));
  clock.set_ns(core::seconds_to_ns(502.9));
  OtterCommand cmd = emulator.latest_command();
  EXPECT_FALSE(cmd.timed_out);
  EXPECT_GT(cmd.tau_u_n, 0.0);
  EXPECT_GT(cmd.tau_r_nm, 0.0);

  clock.set_ns(core::seconds_to_ns(503.1));
  cmd = emulator.latest_command();
  EXPECT_TRUE(cmd.timed_out);
  EXPECT_EQ(cmd.mode, OtterCommandMode::kManual);
  EXPECT_EQ(cmd.tau_u_n, 0.0);
  EXPECT_EQ(cmd.tau_r_nm, 0.0);
  EXPECT_EQ(std::string(to_mode_name(cmd.mode, cmd.timed_out)), "DRIFT");

  // A fresh command restores thrust.
  send_command(emulator, client, core::encode(core::OtterManual{0.5, 0.0, 0.5}));
  cmd = emulator.latest_command();
  EXPECT_FALSE(cmd.timed_out);
  EXPECT_GT(cmd.tau_u_n, 0.0);
  EXPECT_DOUBLE_EQ(cmd.received_s, 503.1);
}

TEST(OtterEmulator, CourseAndStationCommandsCarryTheirTargets) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  TestClient client(emulator.port());
  const OtterEmulatorConfig c = test_config();

  send_command(emulator, client, core::encode(core::OtterCourse{45.0, 1.2}));
  OtterCommand cmd = emulator.latest_command();
  EXPECT_EQ(cmd.mode, OtterCommandMode::kCourse);
  EXPECT_DOUBLE_EQ(cmd.course.course_deg, 45.0);
  EXPECT_DOUBLE_EQ(cmd.course.speed_mps, 1.2);
  EXPECT_EQ(cmd.tau_u_n, 0.0);  // no autopilot in the emulator

  const core::LocalGeodeticFrame frame(c.origin_lat_deg, c.origin_lon_deg);
  const core::GeodeticPoint target = frame.to_geodetic(core::LocalPoint{150.0, 60.0});
  send_command(emulator, client, core::encode(core::OtterStation{target.lat_deg, target.lon_deg, 0.5}));
  cmd = emulator.latest_command();
  EXPECT_EQ(cmd.mode, OtterCommandMode::kStation);
  EXPECT_NEAR(cmd.station_local.north_m, 150.0, 0.01);
  EXPECT_NEAR(cmd.station_local.east_m, 60.0, 0.01);
  EXPECT_DOUBLE_EQ(cmd.station.speed_mps, 0.5);
  EXPECT_EQ(cmd.tau_r_nm, 0.0);
}

TEST(OtterEmulator, ReconnectingClientWorks) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  emulator.publish_state(moving_state());
  {
    TestClient first(emulator.port());
    ASSERT_TRUE(first.next(core::kPmarGps).has_value());
  }  // closed by the client
  ASSERT_TRUE(eventually([&] { return !emulator.client_connected(); }));

  TestClient second(emulator.port());
  ASSERT_TRUE(second.next(core::kPmarGps).has_value());
  send_command(emulator, second, core::encode(core::OtterManual{0.4, 0.0, 0.0}));
  EXPECT_EQ(emulator.latest_command().mode, OtterCommandMode::kManual);

  // A new connection replaces the current one: the old one is closed.
  TestClient third(emulator.port());
  EXPECT_TRUE(second.closed_by_peer());
  ASSERT_TRUE(third.next(core::kPmarGps).has_value());
  send_command(emulator, third, core::encode(core::OtterAbort{}));
  const OtterEmulatorStats stats = emulator.stats();
  EXPECT_EQ(stats.clients_accepted, 3u);
  EXPECT_EQ(stats.clients_replaced, 1u);
}

TEST(OtterEmulator, ErrorsReachTheClient) {
  const core::ManualClock clock;
  OtterEmulator emulator(test_config(), clock);
  TestClient client(emulator.port());
  ASSERT_TRUE(eventually([&] { return emulator.client_connected(); }));
  emulator.send_error("thruster 2 fault");
  const auto err = client.next(core::kPmarErr);
  core::OtterError e;
  ASSERT_TRUE(err && core::decode(*err, e) == NmeaError::kOk);
  EXPECT_EQ(e.description, "thruster 2 fault");
}

TEST(OtterEmulator, DestructorClosesTheClientAndFreesThePort) {
  const core::ManualClock clock;
  std::uint16_t port = 0;
  std::optional<TestClient> client;
  {
    OtterEmulator emulator(test_config(), clock);
    port = emulator.port();
    emulator.publish_state(moving_state());
    client.emplace(port);
    ASSERT_TRUE(client->next(core::kPmarGps).has_value());
  }  // joined and closed here
  EXPECT_TRUE(client->closed_by_peer());
  // The port can be bound again at once.
  OtterEmulatorConfig c = test_config();
  c.port = port;
  EXPECT_NO_THROW(OtterEmulator(c, clock));
}

}  // namespace
}  // namespace tandem::sim
