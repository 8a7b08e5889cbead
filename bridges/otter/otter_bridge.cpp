// OtterBridge: see otter_bridge.hpp.
#include "bridges/otter/otter_bridge.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "shared/core/stamp_check.hpp"
#include "shared/dds/node_runtime.hpp"

namespace tandem::bridge {
namespace {

constexpr double kRadpsPerRpm = 2.0 * M_PI / 60.0;

}  // namespace

OtterBridge::OtterBridge(const OtterBridgeConfig& config)
    : config_(config),
      link_(config_.link),
      participant_(config_.basics.node_name, config_.basics.dds),
      heartbeat_(participant_, config_.basics.node_name, config_.basics.vehicle_id, clock_),
      state_writer_(participant_, dds::topics::kVesselState),
      heartbeat_due_(config_.basics.heartbeat_period_s),
      thrust_reader_(participant_, dds::topics::kThrust,
                     [this](const msg::ThrusterCommand& command, const auto&) { on_thrust_command(command); }) {
  spdlog::info("otter_bridge: OBS at {}:{}, local origin ({:.6f}, {:.6f}) deg", config_.link.host, config_.link.port,
               config_.link.origin_lat_deg, config_.link.origin_lon_deg);
}

int OtterBridge::run(double run_for_s) {
  const core::Stopwatch since_start;
  const core::Deadline deadline(run_for_s);
  while (!core::Shutdown::requested() && !deadline.passed()) {
    step(since_start.elapsed_s());
    link_.wait(config_.loop_period_s);
  }
  log_summary();
  return dds::kExitOk;
}

void OtterBridge::on_thrust_command(const msg::ThrusterCommand& command) {
  if (command.header().vehicle_id() != config_.basics.vehicle_id) return;
  // A command older than its own validity is dead already.
  const std::int64_t now_ns = clock_.now_ns();
  const char* refused =
      core::check_stamp(command.header().stamp_ns(), now_ns, command.valid_for_s(), config_.max_command_future_s);
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (refused) {
    if (commands_refused_.count(refused)) {
      spdlog::warn("refused ThrusterCommand: {} (stamped {:.3f} s from now; refused so far: {})", refused,
                   1e-9 * (static_cast<double>(command.header().stamp_ns()) - static_cast<double>(now_ns)),
                   commands_refused_.summary());
    }
    return;
  }
  pending_tau_ = core::HullControl(command.tau_u_n(), command.tau_r_nm());
  ++thrust_commands_received_;
}

void OtterBridge::step(double now_s) {
  link_.step(now_s);
  forward_thrust_command(now_s);
  log_link_change(now_s);
  publish_on_new_telemetry(now_s);
  if (heartbeat_due_.due(now_s)) publish_heartbeat(now_s);
}

void OtterBridge::forward_thrust_command(double now_s) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (!pending_tau_) return;
  link_.set_command((*pending_tau_)(0), (*pending_tau_)(1), now_s);
  pending_tau_.reset();
}

void OtterBridge::log_link_change(double now_s) {
  if (link_.connected() == was_connected_) return;
  was_connected_ = link_.connected();
  spdlog::info("OBS link {}", link_.status(now_s));
}

void OtterBridge::publish_on_new_telemetry(double now_s) {
  const double gps_received_s = link_.gps() ? link_.gps()->received_s : -1.0;
  const double imu_received_s = link_.imu() ? link_.imu()->received_s : -1.0;
  if (gps_received_s == last_gps_received_s_ && imu_received_s == last_imu_received_s_) return;
  last_gps_received_s_ = gps_received_s;
  last_imu_received_s_ = imu_received_s;
  const VesselState state = link_.vessel_state(now_s);
  if (state.valid && state.age_s <= config_.max_state_age_s) publish_vessel_state(state, now_s);
}

void OtterBridge::publish_vessel_state(const VesselState& state, double now_s) {
  if (last_state_s_ >= 0.0) energy_j_ += state.power_total_w * (now_s - last_state_s_);
  last_state_s_ = now_s;
  dds::stamp(state_msg_, clock_, "world", config_.basics.vehicle_id);
  state_msg_.x_m(state.x_m);
  state_msg_.y_m(state.y_m);
  state_msg_.psi_rad(state.psi_rad);
  state_msg_.u_mps(state.u_mps);
  state_msg_.v_mps(state.v_mps);
  state_msg_.r_radps(state.r_radps);
  state_msg_.n_port_radps(state.rpm_port * kRadpsPerRpm);  // unsigned: the OBS does not send the sign
  state_msg_.n_starboard_radps(state.rpm_stb * kRadpsPerRpm);
  state_msg_.energy_j(energy_j_);
  state_writer_.write(state_msg_);
  ++states_published_;
}

void OtterBridge::publish_heartbeat(double now_s) {
  const OtterLinkStats& stats = link_.stats();
  const bool connected = link_.connected();
  const bool aborting = link_.aborting(now_s);
  const std::string node_state = !connected ? "disconnected" : aborting ? "aborting" : "connected";
  if (node_state != heartbeat_.state()) spdlog::info("status: {} ({})", node_state, link_.status(now_s));
  heartbeat_.set_state(node_state,
                       !connected ? msg::HEALTH_ERROR
                       : aborting ? msg::HEALTH_WARN
                                  : msg::HEALTH_OK,
                       link_.status(now_s));
  heartbeat_.set_value("obs_connects", static_cast<double>(stats.connects));
  heartbeat_.set_value("obs_connect_attempts", static_cast<double>(stats.connect_attempts));
  heartbeat_.set_value("obs_drops", static_cast<double>(stats.drops));
  heartbeat_.set_value("obs_bytes_received", static_cast<double>(stats.bytes_received));
  heartbeat_.set_value("obs_sentences_accepted", static_cast<double>(stats.sentences_accepted));
  heartbeat_.set_value("obs_sentences_rejected", static_cast<double>(stats.rejected_total()));
  heartbeat_.set_value("obs_manual_sent", static_cast<double>(stats.manual_sent));
  heartbeat_.set_value("obs_aborts_sent", static_cast<double>(stats.aborts_sent));
  heartbeat_.set_value("vessel_states_published", static_cast<double>(states_published_));
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    heartbeat_.set_value("commands_refused", static_cast<double>(commands_refused_.total()));
    for (const auto& [why, n] : commands_refused_.counts()) {
      heartbeat_.set_value("commands_refused_" + why, static_cast<double>(n));
    }
  }
  heartbeat_.publish();
}

void OtterBridge::log_summary() {
  const OtterLinkStats& stats = link_.stats();
  std::uint64_t commands_received = 0;
  std::string refused;
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    commands_received = thrust_commands_received_;
    refused = commands_refused_.summary();
  }
  spdlog::info(
      "summary: {} connects, {} drops, {} sentences accepted, {} rejected; received {} "
      "ThrusterCommand, sent {} manual and {} abort commands; published {} VesselState; refused ThrusterCommand: {}",
      stats.connects, stats.drops, stats.sentences_accepted, stats.rejected_total(), commands_received,
      stats.manual_sent, stats.aborts_sent, states_published_, refused);
}

}  // namespace tandem::bridge
