// otter_bridge: Tandem's vessel topics on one side, the Maritime Robotics
// Otter's on-board system (OBS, NMEA over TCP) on the other, so that
// usv_node and uav_node sail the real vessel (or the simulator's emulation of
// its OBS) exactly as they sail sim_node's.
//   - the OBS's telemetry (GPS, IMU, motors) becomes VesselState on
//     tandem/usv/state, in the local plane around the configured origin;
//   - ThrusterCommands become the OBS's normalised manual command at the
//     link's rate; when they stop for longer than link.command_timeout_s
//     the OBS gets the abort (drift) command instead;
//   - a dropped TCP link is reconnected with back-off; NodeStatus says
//     "connected", "aborting" or "disconnected", with the link's counters
//     (connects, drops, sentences accepted and rejected, commands sent).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>

#include "bridges/otter/otter_bridge_config.hpp"
#include "bridges/otter/otter_link.hpp"
#include "shared/core/clock.hpp"
#include "shared/core/otter_model.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/topics.hpp"
#include "shared/dds/writer.hpp"

namespace tandem {
namespace {

using Steady = std::chrono::steady_clock;

int run(const bridge::OtterBridgeConfig& config, double run_for_s) {
  const std::string& vehicle = config.basics.vehicle_id;
  bridge::OtterLink link(config.link);
  dds::Participant participant(config.basics.node_name, config.basics.dds);
  const core::SystemClock clock;
  dds::Heartbeat heartbeat(participant, config.basics.node_name, vehicle, clock);
  dds::Writer<msg::VesselState> state_writer(participant, dds::topics::kVesselState);

  struct Inbox {
    std::mutex mutex;
    std::optional<core::HullControl> tau;
    std::uint64_t received = 0;
  } in;
  dds::Reader<msg::ThrusterCommand> thrust_reader(
      participant, dds::topics::kThrust, [&](const msg::ThrusterCommand& c, const auto&) {
        if (c.header().vehicle_id() != vehicle) return;
        std::lock_guard<std::mutex> lock(in.mutex);
        in.tau = core::HullControl(c.tau_u_n(), c.tau_r_nm());
        ++in.received;
      });
  spdlog::info("otter_bridge: OBS at {}:{}, local origin ({:.6f}, {:.6f}) deg", config.link.host,
               config.link.port, config.link.origin_lat_deg, config.link.origin_lon_deg);

  const auto start = Steady::now();
  const auto seconds = [&] { return std::chrono::duration<double>(Steady::now() - start).count(); };
  double last_gps_s = -1.0, last_imu_s = -1.0, last_state_s = -1.0, energy_j = 0.0, next_heartbeat_s = 0.0;
  std::uint64_t published = 0;
  bool was_connected = false;
  msg::VesselState state_msg;
  while (!core::Shutdown::requested()) {
    const double now = seconds();
    if (run_for_s > 0.0 && now >= run_for_s) break;
    link.step(now);
    {
      std::lock_guard<std::mutex> lock(in.mutex);
      if (in.tau) {
        link.set_command((*in.tau)(0), (*in.tau)(1), now);
        in.tau.reset();
      }
    }
    if (link.connected() != was_connected) {
      was_connected = link.connected();
      spdlog::info("OBS link {}", link.status(now));
    }
    // A new state on each new GPS or IMU sentence.
    const double gps_s = link.gps() ? link.gps()->received_s : -1.0;
    const double imu_s = link.imu() ? link.imu()->received_s : -1.0;
    if (gps_s != last_gps_s || imu_s != last_imu_s) {
      last_gps_s = gps_s;
      last_imu_s = imu_s;
      const bridge::VesselState s = link.vessel_state(now);
      if (s.valid && s.age_s <= config.max_state_age_s) {
        if (last_state_s >= 0.0) energy_j += s.power_total_w * (now - last_state_s);
        last_state_s = now;
        constexpr double kRadpsPerRpm = 2.0 * M_PI / 60.0;
        dds::stamp(state_msg, clock, "world", vehicle);
        state_msg.x_m(s.x_m);
        state_msg.y_m(s.y_m);
        state_msg.psi_rad(s.psi_rad);
        state_msg.u_mps(s.u_mps);
        state_msg.v_mps(s.v_mps);
        state_msg.r_radps(s.r_radps);
        state_msg.n_port_radps(s.rpm_port * kRadpsPerRpm);  // unsigned: the OBS does not send the sign
        state_msg.n_starboard_radps(s.rpm_stb * kRadpsPerRpm);
        state_msg.energy_j(energy_j);
        state_writer.write(state_msg);
        ++published;
      }
    }
    if (now >= next_heartbeat_s) {
      const auto& st = link.stats();
      const bool aborting = link.aborting(now);
      const std::string node_state = !link.connected() ? "disconnected" : aborting ? "aborting" : "connected";
      if (node_state != heartbeat.state()) spdlog::info("status: {} ({})", node_state, link.status(now));
      heartbeat.set_state(node_state,
                          !link.connected() ? msg::HEALTH_ERROR : aborting ? msg::HEALTH_WARN : msg::HEALTH_OK,
                          link.status(now));
      heartbeat.set_value("obs_connects", static_cast<double>(st.connects));
      heartbeat.set_value("obs_drops", static_cast<double>(st.drops));
      heartbeat.set_value("obs_sentences_accepted", static_cast<double>(st.sentences_accepted));
      heartbeat.set_value("obs_sentences_rejected", static_cast<double>(st.rejected_total()));
      heartbeat.set_value("obs_manual_sent", static_cast<double>(st.manual_sent));
      heartbeat.set_value("obs_aborts_sent", static_cast<double>(st.aborts_sent));
      heartbeat.set_value("vessel_states_published", static_cast<double>(published));
      heartbeat.publish();
      next_heartbeat_s = now + config.basics.heartbeat_period_s;
    }
    link.wait(config.loop_period_s);
  }
  const auto& st = link.stats();
  std::uint64_t commands = 0;
  {
    std::lock_guard<std::mutex> lock(in.mutex);
    commands = in.received;
  }
  spdlog::info("summary: {} connects, {} drops, {} sentences accepted, {} rejected; received {} "
               "ThrusterCommand, sent {} manual and {} abort commands; published {} VesselState",
               st.connects, st.drops, st.sentences_accepted, st.rejected_total(), commands, st.manual_sent,
               st.aborts_sent, published);
  return dds::kExitOk;
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  CLI::App app{"otter_bridge: Tandem's vessel topics <-> the Otter's on-board system over TCP"};
  tandem::dds::CommandLine cli;
  tandem::dds::add_common_options(app, cli, "config/otter_bridge.yaml");
  int port = -1;
  app.add_option("--port", port, "the OBS's TCP port (default: the config's)")->check(CLI::Range(1, 65535));
  CLI11_PARSE(app, argc, argv);
  return tandem::dds::run_guarded("otter_bridge", [&] {
    auto config = tandem::bridge::load_otter_bridge_config(cli.config_path);
    if (port > 0) config.link.port = static_cast<std::uint16_t>(port);
    tandem::dds::apply_command_line(cli, config.basics);
    tandem::dds::setup_logging(config.basics.node_name, cli.log_level);
    tandem::core::Shutdown::install();
    return tandem::run(config, cli.run_for_s);
  });
}
