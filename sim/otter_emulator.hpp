// The simulator's emulation of the Otter's on-board system (OBS): a TCP
// server on 127.0.0.1 that speaks the OBS's NMEA-style protocol
// (shared/core/nmea.hpp, docs/bridges_and_hardware.md).
//
// Why: a hardware bridge written for the real Otter can then be pointed at
// the simulator unchanged ("OBS emulation"), which is the strongest test that
// the simulator and the real vessel are interchangeable.
//
// What it does:
//   - listens on 127.0.0.1:port (never another address; port 0 = ephemeral,
//     see port()); serves one client at a time, a new connection replaces the
//     old one (the old socket is closed);
//   - sends PMARGPS, PMARIMU, PMAROTR, PMARMOD at the telemetry rate, built
//     from the latest publish_state() (nothing is sent before the first one);
//   - parses the client's commands (checksums checked, every rejection
//     counted by reason, see stats()) and turns them into latest_command():
//       PMARMAN  -> kManual, tau_u = force_x * max_surge_force_n,
//                   tau_r = torque_z * max_yaw_moment_nm (force_y ignored:
//                   the Otter has no sway thruster);
//       PMARABT  -> kAbort, zero thrust (accepted without a checksum too,
//                   "$PMARABT" alone, as the public Otter driver sends it);
//       PMARCRS / PMARSTA -> kCourse / kStation with their targets and zero
//                   tau: the emulator does not run the OBS's autopilots (a
//                   simulator that wants them runs its own controller on the
//                   targets);
//   - drifts as the real OBS does: a manual command older than
//     command_timeout_s reads as zero thrust (timed_out = true).
// It runs one thread (poll() on the listening socket, the client and a wake
// pipe); the destructor stops it, joins it and closes every socket. Garbage
// on the socket never stops it. Plain POSIX sockets, no other libraries.
//
// Time: the command timestamps, the timeout and the PMARGPS time of day come
// from the injected core::Clock (simulation time when the simulator runs
// faster than real time; a ManualClock in tests); the telemetry period is
// wall-clock (std::chrono::steady_clock).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "shared/core/clock.hpp"
#include "shared/core/geodesy.hpp"
#include "shared/core/nmea.hpp"
#include "shared/core/otter_model.hpp"

namespace tandem::sim {

struct OtterEmulatorConfig {
  // TCP port on 127.0.0.1. The real OBS listens on 2009 (reference); 0 picks
  // a free ephemeral port (tests), read it back with OtterEmulator::port().
  std::uint16_t port = 2009;
  // PMARGPS/IMU/OTR/MOD sets per second (the public driver reads at 10 Hz).
  double telemetry_rate_hz = 10.0;
  // Geodetic origin of the local frame (x north, y east). Default: the
  // Trondheimsfjord off Trondheim (NTNU's Otter waters); any origin works.
  double origin_lat_deg = 63.4400;
  double origin_lon_deg = 10.3950;
  // Normalised manual command -> (tau_u, tau_r). Defaults: the default hull
  // (OtterParams), see manual_command_limits(): both propellers at n_max,
  // 2 * 0.01108 * 103.93^2 = 239.36 N, and the largest pure yaw moment,
  // propellers at +-|T_min|, 2 * 66.71 N * 0.395 m = 52.70 N m.
  double max_surge_force_n = 239.36;
  double max_yaw_moment_nm = 52.70;
  // A manual command older than this reads as zero thrust (drift). The
  // public driver: PMARMAN "must be repeated every 3 seconds or else the
  // otter will enter drift mode".
  double command_timeout_s = 3.0;
  // Constant telemetry fields the hull simulation does not model.
  double altitude_m = 0.0;            // PMARGPS alt
  double motor_temperature_c = 20.0;  // PMAROTR temp_port, temp_stb
  double fuel_fraction = 1.0;         // PMARMOD, [0, 1]
  int battery_count = 1;              // PMAROTR
  // Bytes of unsent output kept for a client that does not read; beyond
  // that, telemetry sets are dropped (counted) rather than buffered.
  std::size_t max_output_backlog_bytes = 65536;
};

struct ManualCommandLimits {
  double max_surge_force_n;  // both propellers at n_max
  double max_yaw_moment_nm;  // pure yaw: propellers at +T and -T, T = min(T_max, |T_min|)
};
ManualCommandLimits manual_command_limits(const core::OtterModel& model);

struct PropellerRpm {
  double port = 0.0;       // signed, rpm
  double starboard = 0.0;  // signed, rpm
};
// The propeller speeds that produce `tau` on `model` (thrust allocation, then
// n from T; no saturation: pass the applied, saturated tau).
PropellerRpm propeller_rpm_from_tau(const core::OtterModel& model, const core::HullControl& tau);

// What the simulator knows about the vessel, in the project's local frame.
struct OtterEmulatorState {
  double x_m = 0.0;      // north of the origin
  double y_m = 0.0;      // east of the origin
  double psi_rad = 0.0;  // heading, any range (wrapped for PMARIMU)
  double u_mps = 0.0;    // body-frame velocity over ground
  double v_mps = 0.0;
  double r_radps = 0.0;
  double rpm_port = 0.0;  // signed; PMAROTR sends |rpm|
  double rpm_stb = 0.0;
  double power_port_w = 0.0;
  double power_stb_w = 0.0;
  // PMARMOD mode. Empty: the emulator's own, from the latest command
  // (to_mode_name()).
  std::string mode;
};

enum class OtterCommandMode { kNone, kManual, kAbort, kCourse, kStation };
// The PMARMOD mode the emulator reports by itself: kManual "MAN", kCourse
// "CRS", kStation "STA", kNone / kAbort / a timed-out manual command "DRIFT".
// (The reference names "MAN" and "CRS"; the others are this emulator's.)
const char* to_mode_name(OtterCommandMode mode, bool timed_out);

struct OtterCommand {
  OtterCommandMode mode = OtterCommandMode::kNone;
  // Thrust to apply; zero unless mode == kManual and not timed out.
  double tau_u_n = 0.0;
  double tau_r_nm = 0.0;
  // Clock time (core::Clock::now_s) the command was accepted; 0 for kNone.
  double received_s = 0.0;
  // kManual only: older than command_timeout_s, tau is zero.
  bool timed_out = false;
  // The decoded command of the current mode (the others stay default).
  core::OtterManual manual;  // normalised, as the OBS applies it
  core::OtterCourse course;
  core::OtterStation station;
  core::LocalPoint station_local;  // station in the local frame
  // Commands accepted so far (any mode); tells a new command from an old one.
  std::uint64_t sequence = 0;
};

struct OtterEmulatorStats {
  // Rejected client input by reason: parse errors, decode errors,
  // kUnknownSentence (an id the OBS does not take, telemetry ids included),
  // and the stream splitter's drops (kTooLong for over-long lines, kNoStart
  // for bytes outside any sentence).
  core::NmeaErrorCounts rejected{};
  std::uint64_t commands_accepted = 0;
  std::uint64_t aborts_without_checksum = 0;  // "$PMARABT" with no "*hh"
  std::uint64_t clients_accepted = 0;
  std::uint64_t clients_replaced = 0;        // a new connection closed the previous one
  std::uint64_t telemetry_sets_sent = 0;     // handed to the socket (or its backlog)
  std::uint64_t telemetry_sets_dropped = 0;  // the client's backlog was full

  std::uint64_t rejected_by(core::NmeaError reason) const { return rejected[static_cast<std::size_t>(reason)]; }
  std::uint64_t rejected_total() const;
};

class OtterEmulator {
 public:
  // Binds 127.0.0.1:config.port, listens and starts the server thread.
  // Throws std::invalid_argument for an invalid config (non-positive rate,
  // limits or timeout, fuel outside [0, 1], bad origin, ...) and
  // std::system_error when the socket cannot be set up (port in use, ...).
  // `clock` must outlive the emulator.
  OtterEmulator(const OtterEmulatorConfig& config, const core::Clock& clock);
  ~OtterEmulator();
  OtterEmulator(const OtterEmulator&) = delete;
  OtterEmulator& operator=(const OtterEmulator&) = delete;

  // The bound port (the ephemeral one when config.port == 0).
  std::uint16_t port() const { return port_; }
  // The bound address as text: always "127.0.0.1".
  std::string bound_address() const;

  // The vessel's latest state; telemetry uses the newest one. Thread-safe.
  void publish_state(const OtterEmulatorState& state);
  // The command to apply now (timeout applied at the time of the call).
  OtterCommand latest_command() const;
  // Queues a PMARERR for the connected client (dropped when none is).
  void send_error(const std::string& description);

  OtterEmulatorStats stats() const;
  bool client_connected() const { return client_connected_.load(); }

 private:
  void run();
  void accept_clients();
  void read_client();
  void handle_bytes(const char* data, std::size_t size);
  void handle_line(const std::string& line);
  void send_telemetry();
  void queue_pending_errors();
  void flush_output();
  void close_client();
  void wake();
  void close_fds();
  // Under mutex_: a rejection by reason.
  void count_locked(core::NmeaError reason);
  // Records an accepted command (mode + decoded fields) under mutex_.
  void accept_command(const OtterCommand& command);

  const OtterEmulatorConfig config_;
  const core::Clock& clock_;
  const core::LocalGeodeticFrame frame_;

  int listen_fd_ = -1;
  int wake_read_fd_ = -1;
  int wake_write_fd_ = -1;
  std::uint16_t port_ = 0;

  // Server thread only.
  int client_fd_ = -1;
  std::string output_;
  core::NmeaStreamSplitter splitter_;
  std::uint64_t splitter_overlong_seen_ = 0;
  std::uint64_t splitter_fragments_seen_ = 0;

  // Shared, under mutex_.
  mutable std::mutex mutex_;
  OtterEmulatorState state_;
  bool has_state_ = false;
  OtterCommand command_;
  OtterEmulatorStats stats_;
  std::vector<std::string> pending_errors_;

  std::atomic<bool> client_connected_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace tandem::sim
