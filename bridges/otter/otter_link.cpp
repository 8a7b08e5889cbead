// OtterLink: see otter_link.hpp.
#include "bridges/otter/otter_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace tandem::bridge {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMpsPerKnot = 1852.0 / 3600.0;  // 1 kn = 1852 m/h
constexpr std::size_t kReadChunkBytes = 4096;
// Reads per step(): bounds the time one step() spends on a flooding peer.
constexpr int kMaxReadsPerStep = 16;

double wrap_pi(double angle) {
  double a = std::remainder(angle, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::string errno_text(int error) { return std::strerror(error); }

std::string format_s(double s) {
  std::ostringstream out;
  out.precision(2);
  out << std::fixed << s << " s";
  return out.str();
}

}  // namespace

const char* to_string(OtterLinkState state) {
  switch (state) {
    case OtterLinkState::kDisconnected:
      return "disconnected";
    case OtterLinkState::kConnecting:
      return "connecting";
    case OtterLinkState::kConnected:
      return "connected";
  }
  return "unknown";
}

std::uint64_t OtterLinkStats::rejected_total() const {
  std::uint64_t total = 0;
  for (const auto n : rejected) total += n;
  return total;
}

void validate(const OtterLinkConfig& c) {
  in_addr address{};
  if (::inet_pton(AF_INET, c.host.c_str(), &address) != 1) {
    throw std::invalid_argument("OtterLink: host '" + c.host +
                                "' is not an IPv4 address (host names are not looked up)");
  }
  if (c.port == 0) throw std::invalid_argument("OtterLink: port must be in [1, 65535]");
  if (!std::isfinite(c.origin_lat_deg) ||
      std::abs(c.origin_lat_deg) > core::LocalGeodeticFrame::kMaxOriginAbsLatitudeDeg ||
      !std::isfinite(c.origin_lon_deg) || std::abs(c.origin_lon_deg) > 180.0) {
    throw std::invalid_argument("OtterLink: origin_lat_deg must be in [-89, 89] and origin_lon_deg in [-180, 180]");
  }
  if (!finite_positive(c.max_surge_force_n) || !finite_positive(c.max_yaw_moment_nm)) {
    throw std::invalid_argument("OtterLink: max_surge_force_n and max_yaw_moment_nm must be positive");
  }
  if (!finite_positive(c.command_rate_hz) || c.command_rate_hz > 100.0) {
    throw std::invalid_argument("OtterLink: command_rate_hz must be in (0, 100]");
  }
  if (!finite_positive(c.command_timeout_s)) {
    throw std::invalid_argument("OtterLink: command_timeout_s must be positive");
  }
  if (!finite_positive(c.reconnect_initial_s) || !finite_positive(c.reconnect_max_s) ||
      c.reconnect_max_s < c.reconnect_initial_s) {
    throw std::invalid_argument(
        "OtterLink: reconnect_initial_s must be positive and reconnect_max_s >= "
        "reconnect_initial_s");
  }
  if (!finite_positive(c.connect_timeout_s)) {
    throw std::invalid_argument("OtterLink: connect_timeout_s must be positive");
  }
  if (!std::isfinite(c.telemetry_timeout_s) || c.telemetry_timeout_s < 0.0) {
    throw std::invalid_argument("OtterLink: telemetry_timeout_s must be >= 0 (0: never)");
  }
  if (c.max_output_backlog_bytes < 64) {
    throw std::invalid_argument("OtterLink: max_output_backlog_bytes must be at least 64");
  }
}

void read_otter_link_config(core::ConfigReader& r, OtterLinkConfig& c) {
  r.read("host", c.host, core::not_empty());
  int port = c.port;
  r.read("port", port, core::in_range(1, 65535));
  c.port = static_cast<std::uint16_t>(port);
  r.read("origin_lat_deg", c.origin_lat_deg, core::in_range(-89.0, 89.0));
  r.read("origin_lon_deg", c.origin_lon_deg, core::in_range(-180.0, 180.0));
  r.read("max_surge_force_n", c.max_surge_force_n, core::positive<double>());
  r.read("max_yaw_moment_nm", c.max_yaw_moment_nm, core::positive<double>());
  r.read("command_rate_hz", c.command_rate_hz, core::in_range(0.1, 100.0));
  r.read("command_timeout_s", c.command_timeout_s, core::in_range(0.05, 10.0));
  r.read("reconnect_initial_s", c.reconnect_initial_s, core::in_range(0.01, 60.0));
  r.read("reconnect_max_s", c.reconnect_max_s, core::in_range(0.01, 600.0));
  r.read("connect_timeout_s", c.connect_timeout_s, core::in_range(0.01, 60.0));
  r.read("telemetry_timeout_s", c.telemetry_timeout_s, core::in_range(0.0, 600.0));
  int backlog = static_cast<int>(c.max_output_backlog_bytes);
  r.read("max_output_backlog_bytes", backlog, core::in_range(64, 1 << 20));
  c.max_output_backlog_bytes = static_cast<std::size_t>(backlog);
  if (c.reconnect_max_s < c.reconnect_initial_s) {
    r.fail("reconnect_max_s", "a number >= reconnect_initial_s (" + std::to_string(c.reconnect_initial_s) + ")");
  }
  {
    in_addr address{};
    if (::inet_pton(AF_INET, c.host.c_str(), &address) != 1) {
      r.fail("host", "an IPv4 address such as 192.168.1.10 (host names are not looked up)");
    }
  }
  validate(c);
}

OtterLink::OtterLink(const OtterLinkConfig& config)
    : config_((validate(config), config)),
      frame_(config.origin_lat_deg, config.origin_lon_deg),
      command_period_s_(1.0 / config.command_rate_hz),
      backoff_s_(config.reconnect_initial_s) {}

OtterLink::~OtterLink() { close_fd(fd_); }

void OtterLink::count(core::NmeaError reason) { ++stats_.rejected[static_cast<std::size_t>(reason)]; }

// --- connection -------------------------------------------------------------

void OtterLink::start_connect(double now_s) {
  ++stats_.connect_attempts;
  connect_started_s_ = now_s;
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    disconnect(now_s, false, "socket(): " + errno_text(errno));
    return;
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(config_.port);
  ::inet_pton(AF_INET, config_.host.c_str(), &address.sin_addr);  // validated
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) {
    on_connected(now_s);
  } else if (errno == EINPROGRESS) {
    state_ = OtterLinkState::kConnecting;
  } else {
    disconnect(now_s, false, "connect(): " + errno_text(errno));
  }
}

void OtterLink::finish_connect(double now_s) {
  pollfd p{fd_, POLLOUT, 0};
  if (::poll(&p, 1, 0) <= 0) {
    if (now_s - connect_started_s_ > config_.connect_timeout_s) {
      disconnect(now_s, false, "connect(): timed out");
    }
    return;
  }
  int error = 0;
  socklen_t length = sizeof error;
  if (::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length) != 0) error = errno;
  if (error != 0) {
    disconnect(now_s, false, "connect(): " + errno_text(error));
    return;
  }
  on_connected(now_s);
}

void OtterLink::on_connected(double now_s) {
  // A connect to a local port that nobody listens on can, rarely, connect the
  // socket to itself (TCP simultaneous open): that is no OBS.
  sockaddr_in local{};
  sockaddr_in peer{};
  socklen_t local_length = sizeof local;
  socklen_t peer_length = sizeof peer;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &local_length) == 0 &&
      ::getpeername(fd_, reinterpret_cast<sockaddr*>(&peer), &peer_length) == 0 && local.sin_port == peer.sin_port &&
      local.sin_addr.s_addr == peer.sin_addr.s_addr) {
    disconnect(now_s, false, "connect(): connected to itself");
    return;
  }
  state_ = OtterLinkState::kConnected;
  ++stats_.connects;
  last_valid_rx_s_ = now_s;
  valid_since_connect_ = false;
  command_since_connect_ = false;  // abort until a fresh command arrives
  next_command_s_ = now_s;         // and say so at once
  splitter_.reset();
  output_.clear();
  last_failure_.clear();
}

void OtterLink::disconnect(double now_s, bool was_established, const std::string& why) {
  close_fd(fd_);
  if (was_established) {
    ++stats_.drops;
  } else {
    ++stats_.connect_failures;
  }
  // A connection that delivered a valid sentence has reset the back-off
  // (handle_line); any other failure (refused, silent, closed at once)
  // doubles it for the attempt after the next.
  next_attempt_s_ = now_s + backoff_s_;
  if (!(was_established && valid_since_connect_)) {
    backoff_s_ = std::min(2.0 * backoff_s_, config_.reconnect_max_s);
  }
  state_ = OtterLinkState::kDisconnected;
  output_.clear();
  splitter_.reset();
  last_failure_ = why;
}

// --- the loop ---------------------------------------------------------------

void OtterLink::step(double now_s) {
  if (state_ == OtterLinkState::kDisconnected) {
    if (first_step_ || now_s >= next_attempt_s_) start_connect(now_s);
    first_step_ = false;
  }
  if (state_ == OtterLinkState::kConnecting) finish_connect(now_s);
  if (state_ != OtterLinkState::kConnected) return;

  read_available(now_s);
  if (state_ != OtterLinkState::kConnected) return;
  if (config_.telemetry_timeout_s > 0.0 && now_s - last_valid_rx_s_ > config_.telemetry_timeout_s) {
    ++stats_.telemetry_timeouts;
    disconnect(now_s, true, "no valid sentence for " + format_s(now_s - last_valid_rx_s_));
    return;
  }
  send_command_if_due(now_s);
  if (state_ == OtterLinkState::kConnected) flush_output(now_s);
}

void OtterLink::wait(double max_s) const {
  if (!(max_s > 0.0)) return;
  const int timeout_ms = static_cast<int>(std::ceil(std::min(max_s, 10.0) * 1000.0));
  if (fd_ < 0) {
    ::poll(nullptr, 0, timeout_ms);
    return;
  }
  short events = POLLIN;
  if (state_ == OtterLinkState::kConnecting || !output_.empty()) events |= POLLOUT;
  pollfd p{fd_, events, 0};
  ::poll(&p, 1, timeout_ms);
}

void OtterLink::read_available(double now_s) {
  char buffer[kReadChunkBytes];
  for (int i = 0; i < kMaxReadsPerStep; ++i) {
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n > 0) {
      stats_.bytes_received += static_cast<std::uint64_t>(n);
      for (const auto& line : splitter_.feed(std::string_view(buffer, static_cast<std::size_t>(n)))) {
        handle_line(line, now_s);
      }
      // The splitter's own drops, by reason.
      while (splitter_overlong_seen_ < splitter_.overlong()) {
        ++splitter_overlong_seen_;
        count(core::NmeaError::kTooLong);
      }
      while (splitter_fragments_seen_ < splitter_.fragments()) {
        ++splitter_fragments_seen_;
        count(core::NmeaError::kNoStart);
      }
      continue;
    }
    if (n == 0) {
      disconnect(now_s, true, "the OBS closed the connection");
      return;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return;
    disconnect(now_s, true, "recv(): " + errno_text(errno));
    return;
  }
}

void OtterLink::handle_line(const std::string& line, double now_s) {
  const core::NmeaParseResult parsed = core::parse_sentence(line);
  if (!parsed.ok()) {
    count(parsed.error);
    return;
  }
  const core::NmeaSentence& s = parsed.sentence;
  core::NmeaError error = core::NmeaError::kUnknownSentence;
  if (s.id == core::kPmarGps) {
    core::OtterGps v;
    error = core::decode(s, v);
    if (error == core::NmeaError::kOk) gps_ = Received<core::OtterGps>{v, now_s};
  } else if (s.id == core::kPmarImu) {
    core::OtterImu v;
    error = core::decode(s, v);
    if (error == core::NmeaError::kOk) imu_ = Received<core::OtterImu>{v, now_s};
  } else if (s.id == core::kPmarOtr) {
    core::OtterMotors v;
    error = core::decode(s, v);
    if (error == core::NmeaError::kOk) motors_ = Received<core::OtterMotors>{v, now_s};
  } else if (s.id == core::kPmarMod) {
    core::OtterMode v;
    error = core::decode(s, v);
    if (error == core::NmeaError::kOk) mode_ = Received<core::OtterMode>{v, now_s};
  } else if (s.id == core::kPmarErr) {
    core::OtterError v;
    error = core::decode(s, v);
    if (error == core::NmeaError::kOk) {
      error_ = Received<core::OtterError>{v, now_s};
      ++stats_.errors_received;
    }
  }
  if (error != core::NmeaError::kOk) {
    count(error);
    return;
  }
  ++stats_.sentences_accepted;
  last_valid_rx_s_ = now_s;
  if (!valid_since_connect_) backoff_s_ = config_.reconnect_initial_s;  // a working OBS
  valid_since_connect_ = true;
}

// --- commands ---------------------------------------------------------------

void OtterLink::set_command(double tau_u_n, double tau_r_nm, double now_s) {
  const bool finite = std::isfinite(tau_u_n) && std::isfinite(tau_r_nm);
  tau_u_n_ = finite ? tau_u_n : 0.0;
  tau_r_nm_ = finite ? tau_r_nm : 0.0;
  has_command_ = true;
  command_set_s_ = now_s;
  command_since_connect_ = true;
}

core::OtterManual OtterLink::manual_command() const {
  core::OtterManual m;
  m.force_x = tau_u_n_ / config_.max_surge_force_n;
  m.force_y = 0.0;  // the Otter has no sway thruster
  m.torque_z = tau_r_nm_ / config_.max_yaw_moment_nm;
  return core::normalise_manual(m);
}

bool OtterLink::aborting(double now_s) const {
  return !has_command_ || !command_since_connect_ || now_s - command_set_s_ > config_.command_timeout_s;
}

void OtterLink::send_command_if_due(double now_s) {
  if (now_s < next_command_s_) return;
  // Keep the rate without drifting; after a stall, start again from now.
  next_command_s_ += command_period_s_;
  if (next_command_s_ <= now_s) next_command_s_ = now_s + command_period_s_;

  const bool abort = aborting(now_s);
  const std::string sentence = abort ? core::encode(core::OtterAbort{}) : core::encode(manual_command());
  if (output_.size() + sentence.size() > config_.max_output_backlog_bytes) {
    ++stats_.commands_dropped;
    return;
  }
  output_ += sentence;
  if (abort) {
    ++stats_.aborts_sent;
    last_sent_ = OtterSentCommand::kAbort;
  } else {
    ++stats_.manual_sent;
    last_sent_ = OtterSentCommand::kManual;
  }
}

void OtterLink::flush_output(double now_s) {
  std::size_t sent = 0;
  while (sent < output_.size()) {
    const ssize_t n = ::send(fd_, output_.data() + sent, output_.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    disconnect(now_s, true, "send(): " + errno_text(errno));
    return;
  }
  output_.erase(0, sent);
}

// --- what the link knows ----------------------------------------------------

VesselState OtterLink::vessel_state(double now_s) const {
  VesselState s;
  if (motors_) {
    s.rpm_port = motors_->value.rpm_port;
    s.rpm_stb = motors_->value.rpm_stb;
    s.power_port_w = motors_->value.power_port_w;
    s.power_stb_w = motors_->value.power_stb_w;
    s.power_total_w = motors_->value.power_total_w;
  }
  if (mode_) {
    s.mode = mode_->value.mode;
    s.fuel_fraction = mode_->value.fuel_fraction;
  }
  if (!gps_ || !imu_) return s;
  s.valid = true;
  const core::LocalPoint p = frame_.to_local(core::GeodeticPoint{gps_->value.lat_deg, gps_->value.lon_deg});
  s.x_m = p.north_m;
  s.y_m = p.east_m;
  s.psi_rad = wrap_pi(imu_->value.yaw_deg * kDegToRad);
  s.r_radps = imu_->value.yaw_rate_dps * kDegToRad;
  // Ground velocity (north, east) rotated into the body frame by psi.
  const double speed_mps = gps_->value.sog_knots * kMpsPerKnot;
  const double cog_rad = gps_->value.cog_deg * kDegToRad;
  const double v_north = speed_mps * std::cos(cog_rad);
  const double v_east = speed_mps * std::sin(cog_rad);
  const double c = std::cos(s.psi_rad);
  const double sn = std::sin(s.psi_rad);
  s.u_mps = c * v_north + sn * v_east;
  s.v_mps = -sn * v_north + c * v_east;
  s.age_s = now_s - std::min(gps_->received_s, imu_->received_s);
  return s;
}

std::string OtterLink::status(double now_s) const {
  std::ostringstream out;
  out << to_string(state_) << " " << config_.host << ":" << config_.port;
  if (state_ == OtterLinkState::kDisconnected && !first_step_) {
    out << ", retry in " << format_s(std::max(0.0, next_attempt_s_ - now_s));
  }
  if (state_ == OtterLinkState::kConnected) {
    if (!aborting(now_s)) {
      out << ", manual";
    } else if (!has_command_ || !command_since_connect_) {
      out << ", abort (no command since connect)";
    } else {
      out << ", abort (no command for " << format_s(now_s - command_set_s_) << ")";
    }
    const VesselState v = vessel_state(now_s);
    if (v.valid) {
      out << ", state age " << format_s(v.age_s);
    } else {
      out << ", no state yet";
    }
    if (mode_) out << ", mode " << mode_->value.mode;
  }
  out << "; connects " << stats_.connects << ", drops " << stats_.drops << ", rejected " << stats_.rejected_total();
  if (!last_failure_.empty()) out << "; last failure: " << last_failure_;
  if (error_) out << "; OBS error: " << error_->value.description;
  return out.str();
}

}  // namespace tandem::bridge
