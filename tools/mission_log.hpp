// One mission's record, the single source of every plot and figure of a
// report: the true vessel states, the thruster commands (with the time the
// controller took), the UAV's positions, every trajectory the USV published
// (initial and optimised), the obstacle points the UAV mapped, and each
// node's state changes. tools/recorder writes it from the mission's DDS
// topics; an in-process run writes the same record, so both are measured by
// the same code (mission_report.hpp). Times are the stamps of the messages
// (the mission clock: wall time, or simulated time in lockstep), in seconds.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace tandem::report {

struct VesselSample {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0, psi_rad = 0.0, u_mps = 0.0, v_mps = 0.0, r_radps = 0.0;
  double energy_j = 0.0;
};

struct CommandSample {
  double t_s = 0.0;
  double tau_u_n = 0.0, tau_r_nm = 0.0;
  double compute_time_s = 0.0;
  std::uint32_t plan_id = 0;
};

struct UavSample {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  // NED
};

struct PlanPoint {
  double t_s = 0.0;  // from the plan's start
  double x_m = 0.0, y_m = 0.0, psi_rad = 0.0, u_mps = 0.0, v_mps = 0.0, r_radps = 0.0;
  double tau_u_n = 0.0, tau_r_nm = 0.0;
};

struct PlanRecord {
  std::uint32_t plan_id = 0;
  bool optimised = false;  // kind: initial (false) or optimised
  double start_s = 0.0;    // stamp: the mission time of the first point
  std::vector<PlanPoint> points;
  std::string trigger;       // why it was planned ("new goal", "obstacle on path", ...)
  double map_stamp_s = 0.0;  // the newest obstacle cloud in its map (a camera frame's stamp; 0: none)
};

struct MappedPoint {
  double t_s = 0.0;  // when it was first mapped
  double x_m = 0.0, y_m = 0.0;
};

// One track at one time: usv_node's estimate (tandem/usv/tracks) or the
// simulator's truth (tandem/sim/tracks_true, id = the obstacle's index).
struct TrackSample {
  double t_s = 0.0;
  std::uint32_t id = 0;
  bool confirmed = false;
  bool moving = false;
  double x_m = 0.0, y_m = 0.0, vx_mps = 0.0, vy_mps = 0.0;
  double length_m = 0.0, width_m = 0.0;
  double existence = 0.0;
};

struct StateChange {
  double t_s = 0.0;
  std::string node;
  std::string state;
};

struct MissionLog {
  // The simulator's world time of a stamp t is t - world_time_offset_s (from
  // its Clock; 0 when unknown).
  double world_time_offset_s = 0.0;
  std::vector<VesselSample> vessel;
  std::vector<CommandSample> commands;
  std::vector<UavSample> uav;
  std::vector<PlanRecord> plans;
  std::vector<MappedPoint> mapped;
  std::vector<StateChange> states;
  std::vector<TrackSample> tracks;       // every track of every tracks message
  std::vector<TrackSample> true_tracks;  // the truth, likewise
};

// Builds a record from the mission's data as it comes: the recorder's DDS
// callbacks and the in-process runner call the same methods, so both
// records hold the same things. Not thread-safe (the recorder locks).
class MissionLogBuilder {
 public:
  static constexpr double kMappedCell_m = 0.25;  // one mapped point per cell of this size

  void vessel(const VesselSample& s) { log_.vessel.push_back(s); }
  void command(const CommandSample& c) { log_.commands.push_back(c); }
  void uav(const UavSample& u) { log_.uav.push_back(u); }
  void plan(PlanRecord p) { log_.plans.push_back(std::move(p)); }
  void track(const TrackSample& t) { log_.tracks.push_back(t); }
  void true_track(const TrackSample& t) { log_.true_tracks.push_back(t); }
  // An obstacle point the UAV's camera mapped at t; a cell already mapped is skipped.
  void mapped(double t_s, double x_m, double y_m);
  // A node's state; only changes are recorded.
  void state(double t_s, const std::string& node, const std::string& state);
  // The first offset given is kept.
  void world_time_offset(double offset_s);

  const MissionLog& log() const { return log_; }

 private:
  MissionLog log_;
  bool have_offset_ = false;
  std::set<std::pair<long, long>> mapped_cells_;
  std::map<std::string, std::string> last_state_;
};

// CSV files in `dir` (created): meta.csv, vessel.csv, commands.csv, uav.csv,
// plans.csv (one row per trajectory point), mapped.csv, states.csv,
// tracks.csv and tracks_true.csv (one row per track and message; optional
// when read: older records have none).
void write_mission_log(const MissionLog& log, const std::string& dir);
// Throws std::runtime_error naming the file and line of a malformed row.
MissionLog read_mission_log(const std::string& dir);

}  // namespace tandem::report
