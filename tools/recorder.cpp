// recorder: the mission's record from its DDS topics (tools/mission_log.hpp).
//   recorder --out DIR [--domain N] [--usv usv1] [--uav uav1] [--run-for S]
// Subscribes to the true vessel state, the thruster commands, the UAV state,
// the USV's trajectories (initial and optimised), the UAV camera's obstacle
// clouds (thinned to one point per 0.25 m cell: what the UAV mapped), the
// nodes' status (state changes) and the simulator's clock; writes the record
// when stopped (SIGINT / SIGTERM or --run-for), once it has left the domain.
// Loopback profile, like the nodes.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <mutex>

#include "shared/core/shutdown.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/topics.hpp"
#include "tools/mission_log.hpp"

namespace tandem {

int record(int argc, char** argv) {
  std::string out;
  int domain = -1;
  std::string usv = "usv1";
  std::string uav = "uav1";
  double run_for_s = 0.0;
  CLI::App app{"recorder: writes a mission's record from its DDS topics"};
  app.add_option("--out", out, "the record's folder")->required();
  app.add_option("--domain", domain, "DDS domain (default: TANDEM_DOMAIN_ID, else 0)");
  app.add_option("--usv", usv, "the vessel's vehicle id");
  app.add_option("--uav", uav, "the UAV's vehicle id");
  app.add_option("--run-for", run_for_s, "stop after this many seconds (0: at SIGINT / SIGTERM)");
  CLI11_PARSE(app, argc, argv);
  core::Shutdown::install();
  dds::DdsConfig config;
  // The nodes' precedence: --domain, then TANDEM_DOMAIN_ID, then 0.
  config.domain_id = domain >= 0 ? domain : dds::domain_id_from_environment(0);
  try {
    std::mutex mutex;
    report::MissionLogBuilder log;
    report::MissionLog recorded;
    {
      dds::Participant participant("recorder", config);
      auto seconds = [](std::uint64_t ns) { return static_cast<double>(ns) * 1e-9; };
      using Info = eprosima::fastdds::dds::SampleInfo;

      dds::Reader<msg::VesselState> vessel(participant, dds::topics::kVesselStateTrue,
                                           [&](const msg::VesselState& s, const Info&) {
                                             if (s.header().vehicle_id() != usv) return;
                                             std::lock_guard<std::mutex> lock(mutex);
                                             log.vessel({seconds(s.header().stamp_ns()), s.x_m(), s.y_m(), s.psi_rad(),
                                                         s.u_mps(), s.v_mps(), s.r_radps(), s.energy_j()});
                                           });
      dds::Reader<msg::ThrusterCommand> thrust(participant, dds::topics::kThrust,
                                               [&](const msg::ThrusterCommand& c, const Info&) {
                                                 if (c.header().vehicle_id() != usv) return;
                                                 std::lock_guard<std::mutex> lock(mutex);
                                                 log.command({seconds(c.header().stamp_ns()), c.tau_u_n(), c.tau_r_nm(),
                                                              c.compute_time_s(), c.plan_id()});
                                               });
      dds::Reader<msg::UavState> uav_state(participant, dds::topics::kUavState,
                                           [&](const msg::UavState& s, const Info&) {
                                             if (s.header().vehicle_id() != uav) return;
                                             std::lock_guard<std::mutex> lock(mutex);
                                             log.uav({seconds(s.header().stamp_ns()), s.position_m()[0],
                                                      s.position_m()[1], s.position_m()[2]});
                                           });
      dds::Reader<msg::Trajectory> plans(participant, dds::topics::kPlan, [&](const msg::Trajectory& t, const Info&) {
        if (t.header().vehicle_id() != usv) return;
        report::PlanRecord p;
        p.plan_id = t.plan_id();
        p.optimised = t.kind() == msg::TRAJECTORY_KIND_OPTIMISED;
        p.start_s = seconds(t.header().stamp_ns());
        p.trigger = t.trigger();
        p.map_stamp_s = seconds(t.map_stamp_ns());
        for (const auto& q : t.points()) {
          p.points.push_back({q.t_s(), q.x_m(), q.y_m(), q.psi_rad(), q.u_mps(), q.v_mps(), q.r_radps(), q.tau_u_n(),
                              q.tau_r_nm()});
        }
        std::lock_guard<std::mutex> lock(mutex);
        log.plan(std::move(p));
      });
      dds::Reader<msg::ObstacleCloud> clouds(participant, dds::topics::kObstacles,
                                             [&](const msg::ObstacleCloud& c, const Info&) {
                                               if (c.source() != msg::OBSTACLE_SOURCE_UAV_CAMERA) return;
                                               const double t = seconds(c.header().stamp_ns());
                                               std::lock_guard<std::mutex> lock(mutex);
                                               const auto& p = c.points_xyz_m();
                                               for (std::size_t i = 0; i + 2 < p.size(); i += 3) {
                                                 log.mapped(t, p[i], p[i + 1]);
                                               }
                                             });
      dds::Reader<msg::NodeStatus> status(participant, dds::topics::kStatus,
                                          [&](const msg::NodeStatus& s, const Info&) {
                                            std::lock_guard<std::mutex> lock(mutex);
                                            log.state(seconds(s.header().stamp_ns()), s.node_name(), s.state());
                                          });
      dds::Reader<msg::Clock> clock(participant, dds::topics::kClock, [&](const msg::Clock& c, const Info&) {
        std::lock_guard<std::mutex> lock(mutex);
        log.world_time_offset(seconds(c.header().stamp_ns()) - seconds(c.sim_time_ns()));
      });
      spdlog::info("recorder: recording domain {} into {}", config.domain_id, out);
      const auto start = std::chrono::steady_clock::now();
      while (!core::Shutdown::wait_for(std::chrono::milliseconds(100))) {
        if (run_for_s > 0.0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(run_for_s)) {
          break;
        }
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        recorded = log.log();
      }
    }  // The readers and the participant leave the domain here, before the
       // disk is touched: Fast DDS's threads never wait on the file writes.
    report::write_mission_log(recorded, out);
    const auto& l = recorded;
    spdlog::info("recorder: wrote {} vessel states, {} commands, {} UAV states, {} trajectories, {} mapped points",
                 l.vessel.size(), l.commands.size(), l.uav.size(), l.plans.size(), l.mapped.size());
  } catch (const std::exception& e) {
    spdlog::error("recorder: {}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace tandem

int main(int argc, char** argv) { return tandem::record(argc, argv); }
