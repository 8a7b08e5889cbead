// run_encounters: the encounter scenarios in one process each (mission_runner.hpp),
// scored by the rules of the road (encounter_scores.hpp), with the cost of
// the traffic: the same mission with the moving vessels taken out.
//   run_encounters [--config DIR] [--obstacles truth|camera] [--scenario NAME]... [--out FILE]
//                  [--figure PNG [--figure-of NAME]...]
// Prints a markdown table (and writes it to FILE): per scenario its outcome,
// the smallest CPA, and per vessel the encounter, CPA, the time before the
// CPA at which the own vessel acted, the rules broken and the score; then
// the path and time it cost against the run without the traffic. With
// --figure, a PNG of the runs named by --figure-of (all without it): each
// panel the own track, the vessels' true tracks and the CPAs
// (encounter_figure.hpp).
// Exit code: 0 when no run collided, 3 when one did, 1 on an error.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tools/encounter_figure.hpp"
#include "tools/encounter_scores.hpp"
#include "tools/mission_report.hpp"
#include "tools/mission_runner.hpp"

using namespace tandem;

namespace {

// The default set: the 22 scaled Imazu problems and the extra cases.
std::vector<std::string> default_scenarios() {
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

struct Run {
  report::MissionFigures figures;
  report::MissionLog log;
};

Run sail(runner::RunnerConfig config) {
  spdlog::set_level(spdlog::level::err);
  const runner::RunResult r = runner::run_mission(config);
  report::ReportInputs in = report::report_inputs(r.log, config.sim.scenario);
  in.hull_half_width_m = config.usv.planning.planner.footprint.half_width_m;
  in.usv_node = config.usv.basics.node_name;
  return {report::compute_figures(in), r.log};
}

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

std::string outcome_word(const report::MissionFigures& f) {
  switch (f.outcome.kind) {
    case report::Outcome::kArrived:
      return "arrived";
    case report::Outcome::kCollided:
      return "**collided**";
    case report::Outcome::kAborted:
      return "aborted";
    case report::Outcome::kTimedOut:
      return "timed out";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_dir = "config";
  std::string obstacles = "truth";
  std::vector<std::string> scenarios;
  std::string out_file;
  std::string figure_file;
  std::vector<std::string> figure_of;
  double timeout_s = 250.0;
  CLI::App app{"run_encounters: the encounter scenarios, scored by the rules of the road"};
  app.add_option("--config", config_dir, "the nodes' configuration folder")->check(CLI::ExistingDirectory);
  app.add_option("--obstacles", obstacles, "the UAV's map: truth (ground truth) or camera (its perception)")
      ->check(CLI::IsMember({"camera", "truth"}));
  app.add_option("--scenario", scenarios, "scenario names of <config>/scenarios/ (default: the whole set)");
  app.add_option("--out", out_file, "also write the table here");
  app.add_option("--timeout", timeout_s, "simulated seconds per run");
  app.add_option("--figure", figure_file, "a PNG of the runs' tracks and CPAs");
  app.add_option("--figure-of", figure_of, "the scenarios drawn in the figure (default: every one run)");
  CLI11_PARSE(app, argc, argv);
  if (scenarios.empty()) scenarios = default_scenarios();
  try {
    std::ostringstream table;
    table << "| scenario | outcome | smallest CPA (m) | vessel: encounter, CPA (m), acted before CPA (s), score; rules "
             "broken | extra path (m) | extra time (s) |\n|---|---|---|---|---|---|\n";
    bool collided = false;
    int encounters = 0, clean = 0;
    double score_sum = 0.0;
    struct Drawn {
      std::string title;
      sim::Scenario scenario;
      report::MissionLog log;
      std::vector<report::EncounterScore> scores;
    };
    std::vector<Drawn> drawn;
    for (const std::string& name : scenarios) {
      const std::string file = (std::filesystem::path(config_dir) / "scenarios" / (name + ".yaml")).string();
      runner::RunnerConfig config = runner::load_runner_config(config_dir, std::filesystem::absolute(file));
      config.obstacles = runner::obstacle_source_from_string(obstacles);
      config.timeout_s = timeout_s;
      const Run run = sail(config);
      runner::RunnerConfig calm = config;  // the same mission without the traffic
      auto& obstacles_of = calm.sim.scenario.world.obstacles;
      obstacles_of.erase(
          std::remove_if(obstacles_of.begin(), obstacles_of.end(), [](const sim::Obstacle& o) { return o.moving(); }),
          obstacles_of.end());
      const Run baseline = sail(calm);
      const std::vector<report::EncounterScore> scores = report::score_encounters(run.log);
      double smallest = std::numeric_limits<double>::infinity();
      std::ostringstream cells;
      for (const report::EncounterScore& s : scores) {
        smallest = std::min(smallest, s.cpa_m);
        if (cells.tellp() > 0) cells << "<br>";
        cells << s.vessel << ": " << s.encounter << ", " << number(s.cpa_m, 1) << ", "
              << number(s.acted_before_cpa_s, 1) << ", " << number(s.score, 2);
        for (const std::string& b : s.broken) cells << "; " << b;
        ++encounters;
        clean += s.broken.empty() ? 1 : 0;
        score_sum += s.score;
      }
      collided = collided || run.figures.outcome.kind == report::Outcome::kCollided;
      const bool both = run.figures.arrived && baseline.figures.arrived;
      table << "| " << name << " | " << outcome_word(run.figures) << " | " << number(smallest, 1) << " | "
            << cells.str() << " | "
            << (both ? number(run.figures.metrics.length_m - baseline.figures.metrics.length_m, 1) : "-") << " | "
            << (both ? number(run.figures.mission_time_s - baseline.figures.mission_time_s, 1) : "-") << " |\n";
      std::fprintf(stderr, "%s: %s\n", name.c_str(), outcome_word(run.figures).c_str());
      if (!figure_file.empty() &&
          (figure_of.empty() || std::find(figure_of.begin(), figure_of.end(), name) != figure_of.end())) {
        std::string word = outcome_word(run.figures);
        word.erase(std::remove(word.begin(), word.end(), '*'), word.end());
        drawn.push_back({name + " (" + obstacles + "): " + word, config.sim.scenario, run.log, scores});
      }
    }
    table << "\n"
          << encounters << " encounters, " << clean << " with no rule broken; mean score "
          << number(encounters > 0 ? score_sum / encounters : 0.0, 2) << " (UAV map: " << obstacles << ")\n";
    std::printf("%s", table.str().c_str());
    if (!figure_file.empty() && !drawn.empty()) {
      std::vector<report::EncounterPanel> panels;
      for (const Drawn& d : drawn) panels.push_back({d.title, &d.scenario, &d.log, d.scores});
      report::write_encounter_figure(panels, figure_file);
    }
    if (!out_file.empty()) std::ofstream(out_file) << table.str();
    return collided ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_encounters: %s\n", e.what());
    return 1;
  }
}
