// The seed's experiments as batches of in-process missions (mission_runner.hpp):
// every scenario x method x seed of an experiment file, with the methods the
// seed compares:
//
//   LOP      no UAV map: the USV plans and replans on its own range scans
//            alone (optimised, NMPC)
//   GP+LOP   the UAV's map; the lattice / Hybrid A* trajectory as it is, NMPC
//   GOP+LOP  the UAV's map; the optimised trajectory, NMPC (the seed's method)
//   GOP+LP   the UAV's map; the optimised trajectory, the PID + line-of-sight tracker
//
// Runs are deterministic: the wall-time budgets of the planner, the
// optimiser and the NMPC are replaced by their expansion and evaluation
// limits, the planning worker runs on the runner's thread, and the noise is
// seeded; only the measured control time differs between two runs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tools/mission_report.hpp"
#include "tools/mission_runner.hpp"

namespace tandem::experiments {

struct Method {
  std::string name;  // LOP, GP+LOP, GOP+LOP, GOP+LP
  bool uav_map = true;
  bool optimise = true;
  std::string tracker = "nmpc";
};
// Throws std::invalid_argument for an unknown name.
Method method_from_name(const std::string& name);

struct ExperimentConfig {
  std::string name;
  std::string description;
  std::vector<std::string> scenarios;  // names of config/scenarios/
  std::vector<std::string> methods;    // see Method
  std::vector<std::uint64_t> seeds;    // each replaces the scenario's seed (noise, disturbances)
  std::string uav_map = "truth";       // how the UAV maps: truth (ground-truth clouds) or camera (the network)
  double timeout_s = 200.0;            // simulated, per run
};
// config/experiments/*.yaml; throws core::ConfigError naming file and key.
ExperimentConfig load_experiment_config(const std::string& path);

struct RunRow {
  std::string scenario;
  std::string method;
  std::uint64_t seed = 0;
  bool arrived = false;
  bool collided = false;
  report::MissionFigures figures;
  double wall_time_s = 0.0;
};

// Runs every scenario x method x seed with the nodes' configuration in
// `config_dir`; `progress` (optional) is called after each run with its
// index (from 1), the total and the row.
std::vector<RunRow> run_experiment(const ExperimentConfig& experiment, const std::string& config_dir,
                                   const std::function<void(std::size_t, std::size_t, const RunRow&)>& progress = {});

// One run (the building block of run_experiment).
RunRow run_one(const std::string& config_dir, const std::string& scenario, const Method& method,
               std::uint64_t seed, const std::string& uav_map, double timeout_s);

// runs.csv: one row per run, every figure.
std::string runs_csv(const std::vector<RunRow>& rows);
// The tables: per scenario and over all scenarios, per method, mean and
// standard deviation over the seeds, with units and definitions.
std::string summary_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows);

}  // namespace tandem::experiments
