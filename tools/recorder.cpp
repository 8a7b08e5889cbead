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
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "shared/core/schedule.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/topics.hpp"
#include "tools/mission_log.hpp"
#include "tools/plan_record.hpp"

namespace tandem {
namespace {

using SampleInfo = eprosima::fastdds::dds::SampleInfo;

double ns_to_s(std::uint64_t ns) { return static_cast<double>(ns) * 1e-9; }

// The command line.
struct RecorderOptions {
  std::string out_dir;  // the record's folder
  int domain_id = -1;   // -1: TANDEM_DOMAIN_ID, else 0
  std::string usv_id = "usv1";
  std::string uav_id = "uav1";
  double run_for_s = 0.0;  // 0: until SIGINT / SIGTERM
};

// Joins the domain, builds the record from the samples as they come (on the
// listener threads, under one lock), and once stopped leaves the domain and
// writes the record.
class Recorder {
 public:
  explicit Recorder(RecorderOptions options) : options_(std::move(options)) {
    // The nodes' precedence: --domain, then TANDEM_DOMAIN_ID, then 0.
    dds_config_.domain_id = options_.domain_id >= 0 ? options_.domain_id : dds::domain_id_from_environment(0);
  }

  // Records until a stop, then writes the record; the exit code.
  int run() {
    try {
      join_domain();
      spdlog::info("recorder: recording domain {} into {}", dds_config_.domain_id, options_.out_dir);
      wait_for_stop();
      take_record();
      leave_domain();
      write_record();
    } catch (const std::exception& e) {
      leave_domain();
      spdlog::error("recorder: {}", e.what());
      return 1;
    }
    return 0;
  }

 private:
  void join_domain() {
    participant_.emplace("recorder", dds_config_);
    dds::Participant& p = *participant_;
    vessel_reader_.emplace(p, dds::topics::kVesselStateTrue,
                           [this](const msg::VesselState& s, const SampleInfo&) { on_vessel_state(s); });
    thrust_reader_.emplace(p, dds::topics::kThrust,
                           [this](const msg::ThrusterCommand& c, const SampleInfo&) { on_thrust(c); });
    uav_reader_.emplace(p, dds::topics::kUavState,
                        [this](const msg::UavState& s, const SampleInfo&) { on_uav_state(s); });
    plan_reader_.emplace(p, dds::topics::kPlan, [this](const msg::Trajectory& t, const SampleInfo&) { on_plan(t); });
    obstacle_reader_.emplace(p, dds::topics::kObstacles,
                             [this](const msg::ObstacleCloud& c, const SampleInfo&) { on_obstacles(c); });
    status_reader_.emplace(p, dds::topics::kStatus,
                           [this](const msg::NodeStatus& s, const SampleInfo&) { on_status(s); });
    clock_reader_.emplace(p, dds::topics::kClock, [this](const msg::Clock& c, const SampleInfo&) { on_clock(c); });
    tracks_reader_.emplace(p, dds::topics::kTracks,
                           [this](const msg::ObstacleTracks& t, const SampleInfo&) { on_tracks(t, false); });
    true_tracks_reader_.emplace(p, dds::topics::kTracksTrue,
                                [this](const msg::ObstacleTracks& t, const SampleInfo&) { on_tracks(t, true); });
  }

  // Until SIGINT / SIGTERM or --run-for, looking every 0.1 s.
  void wait_for_stop() {
    const core::Deadline deadline(options_.run_for_s);
    core::Ticker poll(0.1);
    while (poll.wait()) {
      if (deadline.passed()) break;
    }
  }

  // The record so far, copied while the readers may still be delivering.
  void take_record() {
    std::lock_guard<std::mutex> lock(mutex_);
    recorded_ = log_.log();
  }

  // The readers and the participant leave the domain here, before the
  // disk is touched: Fast DDS's threads never wait on the file writes.
  // (Readers first, in the reverse of their creation, then the participant.)
  void leave_domain() {
    true_tracks_reader_.reset();
    tracks_reader_.reset();
    clock_reader_.reset();
    status_reader_.reset();
    obstacle_reader_.reset();
    plan_reader_.reset();
    uav_reader_.reset();
    thrust_reader_.reset();
    vessel_reader_.reset();
    participant_.reset();
  }

  void write_record() const {
    report::write_mission_log(recorded_, options_.out_dir);
    const auto& l = recorded_;
    spdlog::info(
        "recorder: wrote {} vessel states, {} commands, {} UAV states, {} trajectories, {} mapped points, {} track "
        "samples ({} true)",
        l.vessel.size(), l.commands.size(), l.uav.size(), l.plans.size(), l.mapped.size(), l.tracks.size(),
        l.true_tracks.size());
  }

  // ---- Listener threads ----

  void on_vessel_state(const msg::VesselState& s) {
    if (s.header().vehicle_id() != options_.usv_id) return;
    std::lock_guard<std::mutex> lock(mutex_);
    log_.vessel({ns_to_s(s.header().stamp_ns()), s.x_m(), s.y_m(), s.psi_rad(), s.u_mps(), s.v_mps(), s.r_radps(),
                 s.energy_j()});
  }

  void on_thrust(const msg::ThrusterCommand& c) {
    if (c.header().vehicle_id() != options_.usv_id) return;
    std::lock_guard<std::mutex> lock(mutex_);
    log_.command({ns_to_s(c.header().stamp_ns()), c.tau_u_n(), c.tau_r_nm(), c.compute_time_s(), c.plan_id()});
  }

  void on_uav_state(const msg::UavState& s) {
    if (s.header().vehicle_id() != options_.uav_id) return;
    std::lock_guard<std::mutex> lock(mutex_);
    log_.uav({ns_to_s(s.header().stamp_ns()), s.position_m()[0], s.position_m()[1], s.position_m()[2]});
  }

  void on_plan(const msg::Trajectory& t) {
    if (t.header().vehicle_id() != options_.usv_id) return;
    // No points (not optimised, or a cancel): no trajectory to record.
    if (t.points().empty()) return;
    report::PlanRecord p = report::plan_record_of(t, ns_to_s(t.header().stamp_ns()));
    std::lock_guard<std::mutex> lock(mutex_);
    log_.plan(std::move(p));
  }

  // The UAV camera's clouds only: what the UAV mapped.
  void on_obstacles(const msg::ObstacleCloud& c) {
    if (c.source() != msg::OBSTACLE_SOURCE_UAV_CAMERA) return;
    const double t_s = ns_to_s(c.header().stamp_ns());
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& xyz = c.points_xyz_m();
    for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) log_.mapped(t_s, xyz[i], xyz[i + 1]);
  }

  void on_tracks(const msg::ObstacleTracks& m, bool truth) {
    if (!truth && m.header().vehicle_id() != options_.usv_id) return;
    const double t_s = ns_to_s(m.header().stamp_ns());
    std::lock_guard<std::mutex> lock(mutex_);
    for (const msg::ObstacleTrack& t : m.tracks()) {
      const report::TrackSample s{t_s,        t.track_id(), t.confirmed(), t.moving(),  t.x_m(),      t.y_m(),
                                  t.vx_mps(), t.vy_mps(),   t.length_m(),  t.width_m(), t.existence()};
      truth ? log_.true_track(s) : log_.track(s);
    }
  }

  void on_status(const msg::NodeStatus& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    log_.state(ns_to_s(s.header().stamp_ns()), s.node_name(), s.state());
  }

  void on_clock(const msg::Clock& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    log_.world_time_offset(ns_to_s(c.header().stamp_ns()) - ns_to_s(c.elapsed_ns()));
  }

  const RecorderOptions options_;
  dds::DdsConfig dds_config_;
  std::mutex mutex_;  // log_, between the listener threads
  report::MissionLogBuilder log_;
  report::MissionLog recorded_;  // log_ as it was when the recording stopped
  // In the domain from join_domain() to leave_domain().
  std::optional<dds::Participant> participant_;
  std::optional<dds::Reader<msg::VesselState>> vessel_reader_;
  std::optional<dds::Reader<msg::ThrusterCommand>> thrust_reader_;
  std::optional<dds::Reader<msg::UavState>> uav_reader_;
  std::optional<dds::Reader<msg::Trajectory>> plan_reader_;
  std::optional<dds::Reader<msg::ObstacleCloud>> obstacle_reader_;
  std::optional<dds::Reader<msg::NodeStatus>> status_reader_;
  std::optional<dds::Reader<msg::Clock>> clock_reader_;
  std::optional<dds::Reader<msg::ObstacleTracks>> tracks_reader_;
  std::optional<dds::Reader<msg::ObstacleTracks>> true_tracks_reader_;
};

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) {
  tandem::RecorderOptions options;
  CLI::App app{"recorder: writes a mission's record from its DDS topics"};
  app.add_option("--out", options.out_dir, "the record's folder")->required();
  app.add_option("--domain", options.domain_id, "DDS domain (default: TANDEM_DOMAIN_ID, else 0)");
  app.add_option("--usv", options.usv_id, "the vessel's vehicle id");
  app.add_option("--uav", options.uav_id, "the UAV's vehicle id");
  app.add_option("--run-for", options.run_for_s, "stop after this many seconds (0: at SIGINT / SIGTERM)");
  CLI11_PARSE(app, argc, argv);
  tandem::core::Shutdown::install();
  tandem::Recorder recorder(std::move(options));
  return recorder.run();
}
