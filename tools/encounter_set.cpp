#include "tools/encounter_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "tools/mission_report.hpp"
#include "tools/mission_runner.hpp"

namespace tandem::report {

namespace {

struct Sailed {
  MissionFigures figures;
  MissionLog log;
};

Sailed sail(const runner::RunnerConfig& config) {
  const runner::RunResult r = runner::run_mission(config);
  ReportInputs in = report_inputs(r.log, config.sim.scenario);
  in.hull_half_width_m = config.usv.planning.planner.footprint.half_width_m;
  in.usv_node = config.usv.basics.node_name;
  return {compute_figures(in), r.log};
}

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

std::string outcome_word(const MissionFigures& f) {
  switch (f.outcome.kind) {
    case Outcome::kArrived:
      return "arrived";
    case Outcome::kCollided:
      return "collided";
    case Outcome::kAborted:
      return "aborted";
    case Outcome::kTimedOut:
      return "timed out";
  }
  return "?";
}

}  // namespace

std::vector<std::string> default_encounter_scenarios() {
  std::vector<std::string> names;
  for (int i = 1; i <= 22; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "imazu/%02d", i);
    names.emplace_back(name);
  }
  for (const char* extra :
       {"head_on", "crossing_vessels", "encounters/crossing_vessels_1_8", "encounters/crossing_vessels_2_2",
        "encounters/no_give_way", "encounters/fast_boat", "encounters/behind_a_block"}) {
    names.emplace_back(extra);
  }
  return names;
}

std::vector<EncounterRun> run_encounter_set(const std::vector<std::string>& scenarios,
                                            const EncounterSetOptions& options,
                                            const std::function<void(const EncounterRun&)>& progress) {
  std::vector<EncounterRun> runs;
  for (const std::string& name : scenarios) {
    const std::string file = (std::filesystem::path(options.config_dir) / "scenarios" / (name + ".yaml")).string();
    runner::RunnerConfig config = runner::load_runner_config(options.config_dir, std::filesystem::absolute(file));
    config.obstacles = runner::obstacle_source_from_string(options.uav_map);
    config.timeout_s = options.timeout_s;
    Sailed run = sail(config);
    EncounterRun out;
    out.scenario = name;
    out.outcome = outcome_word(run.figures);
    out.collided = run.figures.outcome.kind == Outcome::kCollided;
    out.scores = score_encounters(run.log);
    out.smallest_cpa_m = std::numeric_limits<double>::infinity();
    for (const EncounterScore& s : out.scores) out.smallest_cpa_m = std::min(out.smallest_cpa_m, s.cpa_m);
    if (options.baseline) {
      runner::RunnerConfig calm = config;  // the same mission without the traffic
      auto& obstacles = calm.sim.scenario.world.obstacles;
      obstacles.erase(
          std::remove_if(obstacles.begin(), obstacles.end(), [](const sim::Obstacle& o) { return o.moving(); }),
          obstacles.end());
      const Sailed baseline = sail(calm);
      out.baseline_arrived = run.figures.arrived && baseline.figures.arrived;
      out.extra_path_m = run.figures.metrics.length_m - baseline.figures.metrics.length_m;
      out.extra_time_s = run.figures.mission_time_s - baseline.figures.mission_time_s;
    }
    out.sailed = config.sim.scenario;
    const auto& keep = options.keep_logs_of;
    if (std::find(keep.begin(), keep.end(), name) != keep.end()) out.log = std::move(run.log);
    if (progress) progress(out);
    runs.push_back(std::move(out));
  }
  return runs;
}

std::string encounter_table(const std::vector<EncounterRun>& runs, const std::string& uav_map) {
  std::ostringstream table;
  table << "| scenario | outcome | smallest CPA (m) | vessel: encounter, CPA (m), acted before CPA (s), score; rules "
           "broken | extra path (m) | extra time (s) |\n|---|---|---|---|---|---|\n";
  int encounters = 0, clean = 0;
  double score_sum = 0.0;
  for (const EncounterRun& run : runs) {
    std::ostringstream cells;
    for (const EncounterScore& s : run.scores) {
      if (cells.tellp() > 0) cells << "<br>";
      cells << s.vessel << ": " << s.encounter << ", " << number(s.cpa_m, 1) << ", " << number(s.acted_before_cpa_s, 1)
            << ", " << number(s.score, 2);
      for (const std::string& b : s.broken) cells << "; " << b;
      ++encounters;
      clean += s.broken.empty() ? 1 : 0;
      score_sum += s.score;
    }
    table << "| " << run.scenario << " | " << (run.collided ? "**collided**" : run.outcome) << " | "
          << number(run.smallest_cpa_m, 1) << " | " << cells.str() << " | "
          << (run.baseline_arrived ? number(run.extra_path_m, 1) : "-") << " | "
          << (run.baseline_arrived ? number(run.extra_time_s, 1) : "-") << " |\n";
  }
  table << "\n"
        << encounters << " encounters, " << clean << " with no rule broken; mean score "
        << number(encounters > 0 ? score_sum / encounters : 0.0, 2) << " (UAV map: " << uav_map << ")\n";
  return table.str();
}

EncounterPanel encounter_panel(const EncounterRun& run, const std::string& uav_map) {
  return {run.scenario + " (" + uav_map + "): " + run.outcome, &run.sailed, &run.log, run.scores};
}

}  // namespace tandem::report
