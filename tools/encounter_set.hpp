// The encounter set as a batch: each scenario sailed in process
// (mission_runner.hpp) with a UAV map, scored by the rules of the road
// (encounter_scores.hpp), and sailed again with its moving vessels taken
// out for the cost of the traffic. run_encounters and run_experiments's
// encounter block both run it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "tools/encounter_figure.hpp"
#include "tools/encounter_scores.hpp"
#include "tools/mission_log.hpp"

namespace tandem::report {

// The 22 scaled Imazu problems (imazu/01 ... imazu/22) and the extra cases.
std::vector<std::string> default_encounter_scenarios();

struct EncounterRun {
  std::string scenario;  // its name under <config>/scenarios/
  std::string outcome;   // "arrived", "collided", "aborted", "timed out"
  bool collided = false;
  double smallest_cpa_m = 0.0;
  std::vector<EncounterScore> scores;
  bool baseline_arrived = false;  // both arrived: the extra path and time are set
  double extra_path_m = 0.0;
  double extra_time_s = 0.0;
  sim::Scenario sailed;  // as sailed, for a figure
  MissionLog log;        // kept only for the scenarios asked for (keep_logs_of)
};

struct EncounterSetOptions {
  std::string config_dir = "config";
  std::string uav_map = "truth";  // truth or camera
  double timeout_s = 250.0;       // simulated, per run
  bool baseline = true;           // also sail each without its moving vessels
  std::vector<std::string> keep_logs_of;
};

// Runs `scenarios` in order; `progress` (optional) after each.
std::vector<EncounterRun> run_encounter_set(const std::vector<std::string>& scenarios,
                                            const EncounterSetOptions& options,
                                            const std::function<void(const EncounterRun&)>& progress = {});

// The markdown table of the runs and its summary line (encounters, those
// with no rule broken, the mean score, the UAV map).
std::string encounter_table(const std::vector<EncounterRun>& runs, const std::string& uav_map);

// A figure panel of a run whose log was kept.
EncounterPanel encounter_panel(const EncounterRun& run, const std::string& uav_map);

}  // namespace tandem::report
