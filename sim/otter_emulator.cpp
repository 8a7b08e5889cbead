#include "sim/otter_emulator.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace tandem::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kFullTurnDeg = 360.0;
constexpr double kSecondsPerMinute = 60.0;
constexpr double kPropellers = 2.0;               // the Otter's two fixed propellers
constexpr double kKnotsPerMps = 3600.0 / 1852.0;  // 1 kn = 1852 m/h
// Below this speed over ground the course over ground is meaningless (a
// GNSS reports noise); the emulator reports the heading instead.
constexpr double kMinSpeedForCourseMps = 0.05;
// Upper bound on the telemetry rate: beyond it the poll loop would do
// nothing else.
constexpr double kMaxTelemetryRateHz = 1000.0;

constexpr int kListenBacklog = 4;
constexpr std::size_t kReadChunkBytes = 4096;
// Reads per poll wake-up before telemetry gets its turn again (a client that
// floods the socket cannot starve the telemetry).
constexpr int kMaxReadsPerWake = 16;
constexpr std::size_t kWakeDrainBytes = 64;
constexpr std::string_view kAbortWithoutChecksum = "$PMARABT";

std::system_error socket_error(const char* what) {
  return std::system_error(errno, std::generic_category(), std::string("OtterEmulator: ") + what);
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

double wrap_deg_360(double deg) {
  double w = std::fmod(deg, kFullTurnDeg);
  if (w < 0.0) w += kFullTurnDeg;
  if (w >= kFullTurnDeg) w -= kFullTurnDeg;
  return w;
}

double radps_to_rpm(double n_radps) { return n_radps * kSecondsPerMinute / (2.0 * kPi); }

const OtterEmulatorConfig& validated(const OtterEmulatorConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(c.telemetry_rate_hz) || c.telemetry_rate_hz > kMaxTelemetryRateHz) {
    throw std::invalid_argument("OtterEmulator: telemetry_rate_hz must be in (0, 1000]");
  }
  if (!positive(c.max_surge_force_n) || !positive(c.max_yaw_moment_nm)) {
    throw std::invalid_argument("OtterEmulator: max_surge_force_n and max_yaw_moment_nm must be positive");
  }
  if (!positive(c.command_timeout_s)) {
    throw std::invalid_argument("OtterEmulator: command_timeout_s must be positive");
  }
  if (!std::isfinite(c.altitude_m) || !std::isfinite(c.motor_temperature_c)) {
    throw std::invalid_argument("OtterEmulator: altitude_m and motor_temperature_c must be finite");
  }
  if (!(c.fuel_fraction >= 0.0 && c.fuel_fraction <= 1.0)) {
    throw std::invalid_argument("OtterEmulator: fuel_fraction must be in [0, 1]");
  }
  if (c.battery_count < 0) {
    throw std::invalid_argument("OtterEmulator: battery_count must be >= 0");
  }
  if (c.max_output_backlog_bytes == 0) {
    throw std::invalid_argument("OtterEmulator: max_output_backlog_bytes must be positive");
  }
  return c;
}

}  // namespace

ManualCommandLimits manual_command_limits(const core::OtterModel& model) {
  const double lever_arm_m = model.params().lever_arm_m;
  const double pure_yaw_thrust_n = std::min(model.max_thrust_n(), -model.min_thrust_n());
  return ManualCommandLimits{kPropellers * model.max_thrust_n(), kPropellers * pure_yaw_thrust_n * lever_arm_m};
}

PropellerRpm propeller_rpm_from_tau(const core::OtterModel& model, const core::HullControl& tau) {
  const core::PropellerThrusts t = model.thrusts_from_tau(tau);
  return PropellerRpm{radps_to_rpm(model.propeller_speed_from_thrust(t.port_n)),
                      radps_to_rpm(model.propeller_speed_from_thrust(t.starboard_n))};
}

const char* to_mode_name(OtterCommandMode mode, bool timed_out) {
  switch (mode) {
    case OtterCommandMode::kManual:
      return timed_out ? "DRIFT" : "MAN";
    case OtterCommandMode::kCourse:
      return "CRS";
    case OtterCommandMode::kStation:
      return "STA";
    case OtterCommandMode::kNone:
    case OtterCommandMode::kAbort:
      return "DRIFT";
  }
  return "DRIFT";
}

std::uint64_t OtterEmulatorStats::rejected_total() const {
  return std::accumulate(rejected.begin(), rejected.end(), std::uint64_t{0});
}

OtterEmulator::OtterEmulator(const OtterEmulatorConfig& config, const core::Clock& clock)
    : config_(validated(config)), clock_(clock), frame_(config.origin_lat_deg, config.origin_lon_deg) {
  try {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw socket_error("socket()");
    const int one = 1;
    // A restarted simulator can rebind while old connections sit in TIME_WAIT.
    if (::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) {
      throw socket_error("setsockopt(SO_REUSEADDR)");
    }
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(config_.port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // 127.0.0.1 only, by design
    if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
      throw socket_error("bind(127.0.0.1)");
    }
    if (::listen(listen_fd_, kListenBacklog) != 0) throw socket_error("listen()");
    sockaddr_in bound{};
    socklen_t length = sizeof bound;
    if (::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &length) != 0) {
      throw socket_error("getsockname()");
    }
    port_ = ntohs(bound.sin_port);
    int pipe_fds[2];
    if (::pipe2(pipe_fds, O_NONBLOCK | O_CLOEXEC) != 0) throw socket_error("pipe2()");
    wake_read_fd_ = pipe_fds[0];
    wake_write_fd_ = pipe_fds[1];
    thread_ = std::thread([this] { run(); });
  } catch (...) {
    close_fds();
    throw;
  }
}

OtterEmulator::~OtterEmulator() {
  stop_.store(true);
  wake();
  if (thread_.joinable()) thread_.join();
  close_fds();
}

void OtterEmulator::close_fds() {
  close_fd(client_fd_);
  close_fd(listen_fd_);
  close_fd(wake_read_fd_);
  close_fd(wake_write_fd_);
  client_connected_.store(false);
}

std::string OtterEmulator::bound_address() const {
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  if (::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &length) != 0) return {};
  char text[INET_ADDRSTRLEN] = {};
  if (::inet_ntop(AF_INET, &bound.sin_addr, text, sizeof text) == nullptr) return {};
  return text;
}

void OtterEmulator::wake() {
  if (wake_write_fd_ < 0) return;
  const char byte = 1;
  // A full pipe already holds a wake-up; nothing else can go wrong here.
  [[maybe_unused]] const ssize_t n = ::write(wake_write_fd_, &byte, 1);
}

void OtterEmulator::publish_state(const OtterEmulatorState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = state;
  has_state_ = true;
}

OtterCommand OtterEmulator::latest_command() const {
  const double now_s = clock_.now_s();
  std::lock_guard<std::mutex> lock(mutex_);
  OtterCommand command = command_;
  if (command.mode == OtterCommandMode::kManual && now_s - command.received_s > config_.command_timeout_s) {
    command.timed_out = true;
    command.tau_u_n = 0.0;
    command.tau_r_nm = 0.0;
  }
  return command;
}

void OtterEmulator::send_error(const std::string& description) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_errors_.push_back(core::encode(core::OtterError{description}));
  }
  wake();
}

OtterEmulatorStats OtterEmulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void OtterEmulator::count_locked(core::NmeaError reason) { ++stats_.rejected[static_cast<std::size_t>(reason)]; }

void OtterEmulator::accept_command(const OtterCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t sequence = command_.sequence + 1;
  command_ = command;
  command_.received_s = clock_.now_s();
  command_.sequence = sequence;
  ++stats_.commands_accepted;
}

// --- the server thread ---------------------------------------------------------

void OtterEmulator::run() {
  using SteadyClock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(1.0 / config_.telemetry_rate_hz));
  auto next_tick = SteadyClock::now() + period;

  while (!stop_.load()) {
    const auto until_tick = next_tick - SteadyClock::now();
    const auto wait_ms = std::chrono::ceil<std::chrono::milliseconds>(until_tick).count();
    const int timeout_ms = static_cast<int>(std::max<decltype(until_tick.count())>(0, wait_ms));

    // Slots: the wake pipe, the listening socket, the client (when there is one).
    enum Slot : nfds_t { kWakeSlot, kListenSlot, kClientSlot, kSlots };
    pollfd fds[kSlots] = {};
    fds[kWakeSlot] = {wake_read_fd_, POLLIN, 0};
    fds[kListenSlot] = {listen_fd_, POLLIN, 0};
    nfds_t count = kClientSlot;
    if (client_fd_ >= 0) {
      const short events = static_cast<short>(POLLIN | (output_.empty() ? 0 : POLLOUT));
      fds[kClientSlot] = {client_fd_, events, 0};
      count = kSlots;
    }
    const int ready = ::poll(fds, count, timeout_ms);
    if (ready < 0 && errno != EINTR) break;  // only with broken fds: nothing to serve
    if (ready > 0) {
      if (fds[kWakeSlot].revents & POLLIN) {
        char drain[kWakeDrainBytes];
        while (::read(wake_read_fd_, drain, sizeof drain) > 0) {
        }
      }
      if (stop_.load()) break;
      const short client_events = count == kSlots ? fds[kClientSlot].revents : 0;
      if (client_events & (POLLIN | POLLHUP | POLLERR)) read_client();
      if (client_fd_ >= 0 && (client_events & POLLOUT)) flush_output();
      // After the old client's last bytes, so a replacing client sees them applied.
      if (fds[kListenSlot].revents & POLLIN) accept_clients();
    }
    queue_pending_errors();
    const auto now = SteadyClock::now();
    if (now >= next_tick) {
      send_telemetry();
      next_tick += period;
      if (next_tick < now) next_tick = now + period;  // after a stall: no burst
    }
  }
}

void OtterEmulator::accept_clients() {
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR) continue;
      return;  // EAGAIN: none left; anything else: the client gave up
    }
    const int one = 1;
    // Small sentences, sent at once: no Nagle delay. Best effort.
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    bool replaced = false;
    if (client_fd_ >= 0) {
      close_client();
      replaced = true;
    }
    client_fd_ = fd;
    client_connected_.store(true);
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.clients_accepted;
    if (replaced) ++stats_.clients_replaced;
  }
}

void OtterEmulator::close_client() {
  close_fd(client_fd_);
  client_connected_.store(false);
  output_.clear();
  splitter_.reset();
}

void OtterEmulator::read_client() {
  char buffer[kReadChunkBytes];
  for (int i = 0; i < kMaxReadsPerWake && client_fd_ >= 0; ++i) {
    const ssize_t n = ::recv(client_fd_, buffer, sizeof buffer, 0);
    if (n > 0) {
      handle_bytes(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    close_client();  // 0: the client closed; < 0: the connection failed
    return;
  }
}

void OtterEmulator::handle_bytes(const char* data, std::size_t size) {
  const std::vector<std::string> lines = splitter_.feed(std::string_view(data, size));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.rejected[static_cast<std::size_t>(core::NmeaError::kTooLong)] +=
        splitter_.overlong() - splitter_overlong_seen_;
    stats_.rejected[static_cast<std::size_t>(core::NmeaError::kNoStart)] +=
        splitter_.fragments() - splitter_fragments_seen_;
  }
  splitter_overlong_seen_ = splitter_.overlong();
  splitter_fragments_seen_ = splitter_.fragments();
  for (const std::string& line : lines) handle_line(line);
}

void OtterEmulator::handle_line(const std::string& line) {
  const core::NmeaParseResult parsed = core::parse_sentence(line);
  OtterCommand command;
  core::NmeaError error = parsed.error;
  if (!parsed.ok()) {
    if (error == core::NmeaError::kNoChecksum && line == kAbortWithoutChecksum) {
      command.mode = OtterCommandMode::kAbort;
      accept_command(command);
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.aborts_without_checksum;
      return;
    }
  } else {
    const core::NmeaSentence& s = parsed.sentence;
    if (s.id == core::kPmarMan) {
      error = core::decode(s, command.manual);
      command.mode = OtterCommandMode::kManual;
      command.tau_u_n = command.manual.force_x * config_.max_surge_force_n;
      command.tau_r_nm = command.manual.torque_z * config_.max_yaw_moment_nm;
    } else if (s.id == core::kPmarAbt) {
      core::OtterAbort abort;
      error = core::decode(s, abort);
      command.mode = OtterCommandMode::kAbort;
    } else if (s.id == core::kPmarCrs) {
      error = core::decode(s, command.course);
      command.mode = OtterCommandMode::kCourse;
    } else if (s.id == core::kPmarSta) {
      error = core::decode(s, command.station);
      command.mode = OtterCommandMode::kStation;
      command.station_local = frame_.to_local(core::GeodeticPoint{command.station.lat_deg, command.station.lon_deg});
    } else {
      error = core::NmeaError::kUnknownSentence;
    }
    if (error == core::NmeaError::kOk) {
      accept_command(command);
      return;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  count_locked(error);
}

void OtterEmulator::queue_pending_errors() {
  std::vector<std::string> errors;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    errors.swap(pending_errors_);
  }
  if (client_fd_ < 0 || errors.empty()) return;
  for (const std::string& e : errors) {
    if (output_.size() + e.size() <= config_.max_output_backlog_bytes) output_ += e;
  }
  flush_output();
}

void OtterEmulator::send_telemetry() {
  if (client_fd_ < 0) return;
  OtterEmulatorState s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!has_state_) return;
    s = state_;
  }
  const OtterCommand command = latest_command();  // timeout applied
  const double now_s = clock_.now_s();

  const core::GeodeticPoint position = frame_.to_geodetic(core::LocalPoint{s.x_m, s.y_m});
  const double cos_psi = std::cos(s.psi_rad);
  const double sin_psi = std::sin(s.psi_rad);
  const double v_north = s.u_mps * cos_psi - s.v_mps * sin_psi;
  const double v_east = s.u_mps * sin_psi + s.v_mps * cos_psi;
  const double speed_mps = std::hypot(v_north, v_east);
  const double heading_deg = wrap_deg_360(s.psi_rad * kRadToDeg);
  const double course_deg =
      speed_mps >= kMinSpeedForCourseMps ? wrap_deg_360(std::atan2(v_east, v_north) * kRadToDeg) : heading_deg;

  core::OtterGps gps;
  gps.utc_time_s = now_s;
  gps.lat_deg = position.lat_deg;
  gps.lon_deg = position.lon_deg;
  gps.alt_m = config_.altitude_m;
  gps.sog_knots = speed_mps * kKnotsPerMps;
  gps.cog_deg = course_deg;

  core::OtterImu imu;  // a 3-DOF hull: no roll or pitch
  imu.yaw_deg = heading_deg;
  imu.yaw_rate_dps = s.r_radps * kRadToDeg;

  core::OtterMotors motors;
  motors.rpm_port = std::abs(s.rpm_port);
  motors.rpm_stb = std::abs(s.rpm_stb);
  motors.temp_port_c = config_.motor_temperature_c;
  motors.temp_stb_c = config_.motor_temperature_c;
  motors.power_port_w = s.power_port_w;
  motors.power_stb_w = s.power_stb_w;
  motors.power_total_w = s.power_port_w + s.power_stb_w;
  motors.battery_count = config_.battery_count;

  core::OtterMode mode_sentence;
  mode_sentence.mode = s.mode.empty() ? to_mode_name(command.mode, command.timed_out) : s.mode;
  mode_sentence.fuel_fraction = config_.fuel_fraction;

  std::string set = core::encode(gps);
  set += core::encode(imu);
  set += core::encode(motors);
  set += core::encode(mode_sentence);
  if (output_.size() + set.size() > config_.max_output_backlog_bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.telemetry_sets_dropped;
    return;
  }
  output_ += set;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.telemetry_sets_sent;
  }
  flush_output();
}

void OtterEmulator::flush_output() {
  std::size_t sent = 0;
  while (client_fd_ >= 0 && sent < output_.size()) {
    const ssize_t n = ::send(client_fd_, output_.data() + sent, output_.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    close_client();  // EPIPE, ECONNRESET, ...: the client is gone
    return;
  }
  output_.erase(0, sent);
}

}  // namespace tandem::sim
