// The paper's experiments as batches of in-process missions (mission_runner.hpp):
// every scenario x method x seed of an experiment file, with the methods the
// paper compares:
//
//   LOP      no UAV map: the USV plans and replans on its own range scans
//            alone (optimised, NMPC)
//   GP+LOP   the UAV's map; the lattice / Hybrid A* trajectory as it is, NMPC
//   GOP+LOP  the UAV's map; the optimised trajectory, NMPC (the paper's method)
//   GOP+LP   the UAV's map; the optimised trajectory, the PID + line-of-sight tracker
//
// and variants beyond the paper (the UAV's map from its trained network,
// current and waves, moving vessels), each a block of runs of its own.
//
// Runs are deterministic: the wall-time budgets of the planner, the
// optimiser and the NMPC are replaced by their expansion and evaluation
// limits, the planning worker runs on the run's own thread, and the noise is
// seeded; only the measured control time differs between two runs. Runs are
// independent, so a batch runs them on several threads and still gives the
// same numbers.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/disturbances.hpp"
#include "tools/mission_report.hpp"

namespace tandem::experiments {

struct Method {
  std::string name;  // LOP, GP+LOP, GOP+LOP, GOP+LP
  bool uav_map = true;
  bool optimise = true;
  std::string tracker = "nmpc";
};
// Throws std::invalid_argument for an unknown name.
Method method_from_name(const std::string& name);

// A block of runs: every scenario x method x seed.
struct RunGroup {
  std::string name;  // empty for the paper's comparison; a variant's name otherwise
  std::string description;
  std::vector<std::string> scenarios;  // names of config/scenarios/
  std::vector<std::string> methods;    // see Method
  std::vector<std::uint64_t> seeds;    // each replaces the scenario's seed (noise, disturbances)
  std::string uav_map = "truth";       // how the UAV maps: truth (ground-truth clouds) or camera (the network)
  std::optional<sim::DisturbanceConfig> disturbances;  // replaces the scenarios' own
};

struct ExperimentConfig {
  std::string name;
  std::string description;
  RunGroup comparison;             // the paper's comparison (the file's top level)
  std::vector<RunGroup> variants;  // beyond the paper
  double timeout_s = 200.0;        // simulated, per run
  // The figures: the comparison's runs of this scenario and seed (empty: none).
  std::string figure_scenario;
  std::uint64_t figure_seed = 1;
  // The encounter block (`encounters:`): the encounter scenarios, with each
  // UAV map, scored by the rules of the road (tools/encounter_set.hpp).
  struct Encounters {
    std::vector<std::string> scenarios;  // empty: the whole set
    std::vector<std::string> uav_maps{"truth"};
    std::vector<std::string> figure_of;  // the scenarios of encounters.png (one column per map)
    double timeout_s = 250.0;
  };
  std::optional<Encounters> encounters;
};
// config/experiments/*.yaml; throws core::ConfigError naming file and key.
ExperimentConfig load_experiment_config(const std::string& path);

// One run.
struct RunSpec {
  std::string group;  // RunGroup::name
  std::string scenario;
  Method method;
  std::uint64_t seed = 0;
  std::string uav_map = "truth";
  std::optional<sim::DisturbanceConfig> disturbances;
  double timeout_s = 200.0;
  bool keep_log = false;  // keep the run's record in RunRow::log
};

struct RunRow {
  std::string group;
  std::string scenario;
  std::string method;
  std::uint64_t seed = 0;
  // From the report (report::mission_outcome, figures.outcome): the outcome
  // is arrived; the true hull touched an obstacle (the outcome is collided).
  bool arrived = false;
  bool collided = false;
  report::MissionFigures figures;
  double wall_time_s = 0.0;
  std::optional<report::MissionLog> log;  // with RunSpec::keep_log
};

// Every run of an experiment, in order: the comparison's, then each
// variant's; the comparison's runs of the figure scenario and seed keep
// their record.
std::vector<RunSpec> plan_runs(const ExperimentConfig& experiment);

// One run with the nodes' configuration in `config_dir`.
RunRow run_one(const std::string& config_dir, const RunSpec& spec);

struct BatchOptions {
  unsigned jobs = 1;        // runs at the same time, each on a thread of its own
  std::string records_dir;  // non-empty: every run's record goes to <dir>/<group>/<scenario>_<method>_seed<k>/
};

// Runs every run of plan_runs; the rows come back in plan order whatever
// the number of jobs. `progress` (optional) is called after each run (from
// one thread at a time) with the number done, the total and the row.
std::vector<RunRow> run_experiment(const ExperimentConfig& experiment, const std::string& config_dir,
                                   const std::function<void(std::size_t, std::size_t, const RunRow&)>& progress = {},
                                   const BatchOptions& options = {});

// runs.csv: one row per run, every figure, its outcome (report::outcome_text)
// and when; a figure that does not apply (time to arrival) is left empty.
std::string runs_csv(const std::vector<RunRow>& rows);
// The tables: for the comparison and each variant, over all its scenarios
// and per scenario, one line per method (its runs' outcomes, collisions,
// mean and standard deviation over the seeds; time to arrival over the runs
// that arrived), then each run that did not arrive with its outcome, with
// units and definitions.
std::string summary_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows);

// The paper's published figures (its tables 1 and 2, the paper-like scenario).
struct PaperRow {
  const char* method;
  double length_m;  // NaN: not given
  double tracking_rmse_m;
  double tracking_max_m;
  double mean_speed_mps;
  double control_time_s;  // the paper's "time" column
};
const std::vector<PaperRow>& paper_rows();

// The tables docs/experiments.md shows: the comparison on `scenario` next to
// the paper's rows, the comparison over all its scenarios, one line per
// variant and method, and each run that did not arrive with its outcome.
std::string doc_tables(const ExperimentConfig& experiment, const std::vector<RunRow>& rows,
                       const std::string& scenario);

// The paper's ordering on the comparison's rows, as sentences that say
// whether it holds over all scenarios and per scenario: GOP+LOP the
// shortest and the most accurate; NMPC (GOP+LOP) more accurate than PID
// (GOP+LP).
std::string ordering_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows);

// Tandem's own goals for its method (GOP+LOP), each with the measured value
// and whether it is met: on `scenario` in calm water tracking RMSE at most
// 0.05 m, maximum at most 0.12 m, mean speed at least the paper's 1.675
// m/s; no collision in any run of GOP+LOP; in the variant named `current`
// (if any) RMSE at most 0.15 m; the whole batch within 120 s (`batch_s`).
std::string goals_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows,
                           const std::string& scenario, double batch_s);

// The figures of the figure scenario and seed (ExperimentConfig), from the
// comparison's runs that kept their record: `trajectories.png`, the
// methods' tracks on the scenario's map, and `trackers.png`, the states
// and controls of NMPC (GOP+LOP) against PID (GOP+LP). Returns the files
// written (none when the experiment names no figure scenario).
std::vector<std::string> write_figures(const ExperimentConfig& experiment, const std::vector<RunRow>& rows,
                                       const std::string& config_dir, const std::string& out_dir);

}  // namespace tandem::experiments
