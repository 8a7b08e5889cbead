// The bridge's link to the Maritime Robotics Otter's on-board system (OBS):
// one TCP client that speaks the OBS's NMEA-style protocol
// (shared/core/nmea.hpp, docs/bridges_and_hardware.md).
//
// Why: otter_bridge connects Tandem's topics to the real Otter. This is its
// middleware-free core, so it can be tested against the simulator's OBS
// emulation (sim/otter_emulator.hpp) and against hostile peers without DDS.
//
// What it does:
//   - connects to host:port (an IPv4 address, no name lookup) with a
//     non-blocking connect; after a failed attempt or a dropped connection it
//     retries with exponential back-off (reconnect_initial_s, doubled after
//     each failure up to reconnect_max_s, back to the initial value once a
//     connection has delivered a valid sentence); a connection on which
//     nothing valid arrives for telemetry_timeout_s is dropped too;
//   - splits the byte stream into lines and parses them with nmea.hpp; every
//     rejected line is counted by reason (stats().rejected) and skipped;
//   - keeps the latest PMARGPS, PMARIMU, PMAROTR, PMARMOD and PMARERR with
//     their receive times, and turns them into a VesselState in the local
//     frame (x north, y east) around the configured origin;
//   - sends the latest set_command() as PMARMAN at command_rate_hz (the last
//     command repeated); a command older than command_timeout_s, or none since
//     the current connection was made, is replaced by PMARABT (abort, drift)
//     once per period, so a stalled controller or a fresh reconnect never
//     leaves the Otter running on an old command.
//
// Threading: none. The owner calls step(now_s) regularly (it never blocks)
// and may call wait(max_s) between steps to sleep until the socket has
// something to do. All methods must be called from one thread. The
// destructor closes the socket.
//
// Time: every now_s is the caller's monotonic clock in seconds (e.g.
// std::chrono::steady_clock); receive times, ages and the command timeout
// are measured on it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "shared/core/config_reader.hpp"
#include "shared/core/geodesy.hpp"
#include "shared/core/nmea.hpp"

namespace tandem::bridge {

struct OtterLinkConfig {
  // The OBS's address: an IPv4 address (no host names). The OBS listens on
  // 2009 (reference).
  std::string host = "127.0.0.1";
  std::uint16_t port = 2009;
  // Geodetic origin of the local frame; must be the mission's (and, against
  // the simulator, the emulator's) origin. Default: the emulator's.
  double origin_lat_deg = 63.4400;
  double origin_lon_deg = 10.3950;
  // ThrusterCommand (tau_u N, tau_r N m) -> normalised PMARMAN. Defaults:
  // the default hull's (sim::manual_command_limits on OtterParams).
  double max_surge_force_n = 239.36;
  double max_yaw_moment_nm = 52.70;
  // PMARMAN (or PMARABT) sentences per second.
  double command_rate_hz = 10.0;
  // No set_command() for this long: PMARABT instead of PMARMAN.
  double command_timeout_s = 0.5;
  // Reconnect back-off: the first delay, doubled after each failure, capped.
  double reconnect_initial_s = 0.5;
  double reconnect_max_s = 5.0;
  // A connect that has not completed after this long counts as failed.
  double connect_timeout_s = 2.0;
  // A connection with no valid sentence for this long is dropped; 0: never.
  double telemetry_timeout_s = 3.0;
  // Unsent output kept for a peer that does not read; beyond it, commands
  // are dropped (counted) rather than queued.
  std::size_t max_output_backlog_bytes = 4096;
};

// Throws std::invalid_argument naming the first invalid field.
void validate(const OtterLinkConfig& config);

// Reads the keys of an `otter_link` section (all optional; the names are the
// fields' names) into `config`, then validates it (a core::ConfigError for a
// key, std::invalid_argument for an inconsistent combination).
void read_otter_link_config(core::ConfigReader& section, OtterLinkConfig& config);

template <class T>
struct Received {
  T value{};
  double received_s = 0.0;  // caller's clock at the step() that read it
};

// The vessel as the link sees it, in the project's local frame.
struct VesselState {
  bool valid = false;    // a GPS and an IMU sentence have been received
  double x_m = 0.0;      // north of the origin
  double y_m = 0.0;      // east of the origin
  double psi_rad = 0.0;  // heading, IMU yaw, wrapped into (-pi, pi]
  double u_mps = 0.0;    // body-frame velocity over ground (from SOG/COG)
  double v_mps = 0.0;
  double r_radps = 0.0;   // IMU yaw rate
  double rpm_port = 0.0;  // >= 0: the Otter does not send the sign
  double rpm_stb = 0.0;
  double power_port_w = 0.0;
  double power_stb_w = 0.0;
  double power_total_w = 0.0;
  std::string mode;            // PMARMOD mode, empty until one arrived
  double fuel_fraction = 0.0;  // PMARMOD
  // now_s minus the older of the GPS and IMU receive times.
  double age_s = 0.0;
};

enum class OtterLinkState { kDisconnected, kConnecting, kConnected };
const char* to_string(OtterLinkState state);

// What the link last sent.
enum class OtterSentCommand { kNone, kManual, kAbort };

struct OtterLinkStats {
  std::uint64_t connect_attempts = 0;
  std::uint64_t connects = 0;            // connections established
  std::uint64_t connect_failures = 0;    // refused, timed out, ...
  std::uint64_t drops = 0;               // established connections lost
  std::uint64_t telemetry_timeouts = 0;  // drops for silence (in drops too)
  std::uint64_t bytes_received = 0;
  std::uint64_t sentences_accepted = 0;
  // Rejected input by reason: framing and checksum errors, decode errors,
  // kUnknownSentence (an id the link does not take, commands included), and
  // the splitter's kTooLong / kNoStart.
  core::NmeaErrorCounts rejected{};
  std::uint64_t errors_received = 0;  // PMARERR
  std::uint64_t manual_sent = 0;
  std::uint64_t aborts_sent = 0;
  std::uint64_t commands_dropped = 0;  // output backlog full

  std::uint64_t rejected_by(core::NmeaError reason) const { return rejected[static_cast<std::size_t>(reason)]; }
  std::uint64_t rejected_total() const;
};

class OtterLink {
 public:
  // Throws std::invalid_argument for an invalid config. Connects on the
  // first step().
  explicit OtterLink(const OtterLinkConfig& config);
  ~OtterLink();
  OtterLink(const OtterLink&) = delete;
  OtterLink& operator=(const OtterLink&) = delete;

  // Does everything that is due at now_s: connects or reconnects, reads and
  // parses what arrived, sends the command of the period. Never blocks.
  void step(double now_s);
  // Sleeps until the socket is readable (or, while connecting, writable) or
  // max_s has passed; returns at once when max_s <= 0.
  void wait(double max_s) const;

  // Tandem's ThrusterCommand: surge force N, yaw moment N m (bow to
  // starboard positive). Non-finite values send zero thrust.
  void set_command(double tau_u_n, double tau_r_nm, double now_s);

  bool connected() const { return state_ == OtterLinkState::kConnected; }
  // One line for NodeStatus: link state, peer, command state, last error.
  std::string status(double now_s) const;

  VesselState vessel_state(double now_s) const;
  const std::optional<Received<core::OtterGps>>& gps() const { return gps_; }
  const std::optional<Received<core::OtterImu>>& imu() const { return imu_; }
  const std::optional<Received<core::OtterMotors>>& motors() const { return motors_; }
  const std::optional<Received<core::OtterMode>>& mode() const { return mode_; }
  const std::optional<Received<core::OtterError>>& last_error() const { return error_; }

  // The manual command that the next PMARMAN carries (normalised).
  core::OtterManual manual_command() const;
  OtterSentCommand last_sent() const { return last_sent_; }
  // True while the link sends PMARABT instead of the command.
  bool aborting(double now_s) const;
  // The delay before the next reconnect attempt (the current back-off).
  double reconnect_delay_s() const { return backoff_s_; }

  const OtterLinkStats& stats() const { return stats_; }
  const OtterLinkConfig& config() const { return config_; }

 private:
  void start_connect(double now_s);
  void finish_connect(double now_s);
  void on_connected(double now_s);
  void disconnect(double now_s, bool was_established, const std::string& why);
  void read_available(double now_s);
  void handle_line(const std::string& line, double now_s);
  void send_command_if_due(double now_s);
  void flush_output(double now_s);
  void count(core::NmeaError reason);

  const OtterLinkConfig config_;
  const core::LocalGeodeticFrame frame_;
  const double command_period_s_;

  int fd_ = -1;
  OtterLinkState state_ = OtterLinkState::kDisconnected;
  double next_attempt_s_ = 0.0;  // 0: at the first step
  bool first_step_ = true;
  double connect_started_s_ = 0.0;
  double last_valid_rx_s_ = 0.0;
  bool valid_since_connect_ = false;
  double backoff_s_;
  std::string last_failure_;

  core::NmeaStreamSplitter splitter_;
  std::uint64_t splitter_overlong_seen_ = 0;
  std::uint64_t splitter_fragments_seen_ = 0;
  std::string output_;

  std::optional<Received<core::OtterGps>> gps_;
  std::optional<Received<core::OtterImu>> imu_;
  std::optional<Received<core::OtterMotors>> motors_;
  std::optional<Received<core::OtterMode>> mode_;
  std::optional<Received<core::OtterError>> error_;

  double tau_u_n_ = 0.0;
  double tau_r_nm_ = 0.0;
  bool has_command_ = false;
  double command_set_s_ = 0.0;
  bool command_since_connect_ = false;
  double next_command_s_ = 0.0;
  OtterSentCommand last_sent_ = OtterSentCommand::kNone;

  OtterLinkStats stats_;
};

}  // namespace tandem::bridge
