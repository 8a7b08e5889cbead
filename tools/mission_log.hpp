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
#include <string>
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
};

struct MappedPoint {
  double t_s = 0.0;  // when it was first mapped
  double x_m = 0.0, y_m = 0.0;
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
};

// CSV files in `dir` (created): meta.csv, vessel.csv, commands.csv, uav.csv,
// plans.csv (one row per trajectory point), mapped.csv, states.csv.
void write_mission_log(const MissionLog& log, const std::string& dir);
// Throws std::runtime_error naming the file and line of a malformed row.
MissionLog read_mission_log(const std::string& dir);

}  // namespace tandem::report
