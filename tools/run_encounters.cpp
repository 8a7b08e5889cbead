// run_encounters: the encounter scenarios in one process each, scored by the
// rules of the road, with the cost of the traffic: the same mission with the
// moving vessels taken out (encounter_set.hpp).
//   run_encounters [--config DIR] [--obstacles truth|camera] [--scenario NAME]... [--out FILE]
//                  [--no-baseline] [--figure PNG [--figure-of NAME]...]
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
#include <cstdio>
#include <fstream>

#include "tools/encounter_set.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  report::EncounterSetOptions options;
  std::vector<std::string> scenarios;
  std::string out_file;
  std::string figure_file;
  std::vector<std::string> figure_of;
  bool no_baseline = false;
  CLI::App app{"run_encounters: the encounter scenarios, scored by the rules of the road"};
  app.add_option("--config", options.config_dir, "the nodes' configuration folder")->check(CLI::ExistingDirectory);
  app.add_option("--obstacles", options.uav_map, "the UAV's map: truth (ground truth) or camera (its perception)")
      ->check(CLI::IsMember({"camera", "truth"}));
  app.add_option("--scenario", scenarios, "scenario names of <config>/scenarios/ (default: the whole set)");
  app.add_option("--out", out_file, "also write the table here");
  app.add_option("--timeout", options.timeout_s, "simulated seconds per run");
  app.add_flag("--no-baseline", no_baseline, "do not sail each again without its vessels (no extra path and time)");
  app.add_option("--figure", figure_file, "a PNG of the runs' tracks and CPAs");
  app.add_option("--figure-of", figure_of, "the scenarios drawn in the figure (default: every one run)");
  CLI11_PARSE(app, argc, argv);
  if (scenarios.empty()) scenarios = report::default_encounter_scenarios();
  options.baseline = !no_baseline;
  if (!figure_file.empty()) options.keep_logs_of = figure_of.empty() ? scenarios : figure_of;
  try {
    spdlog::set_level(spdlog::level::err);
    const std::vector<report::EncounterRun> runs = report::run_encounter_set(
        scenarios, options,
        [](const report::EncounterRun& r) { std::fprintf(stderr, "%s: %s\n", r.scenario.c_str(), r.outcome.c_str()); });
    const std::string table = report::encounter_table(runs, options.uav_map);
    std::printf("%s", table.c_str());
    if (!out_file.empty()) std::ofstream(out_file) << table;
    if (!figure_file.empty()) {
      std::vector<report::EncounterPanel> panels;
      for (const report::EncounterRun& r : runs) {
        if (std::find(options.keep_logs_of.begin(), options.keep_logs_of.end(), r.scenario) !=
            options.keep_logs_of.end()) {
          panels.push_back(report::encounter_panel(r, options.uav_map));
        }
      }
      if (!panels.empty()) report::write_encounter_figure(panels, figure_file);
    }
    const bool collided = std::any_of(runs.begin(), runs.end(), [](const auto& r) { return r.collided; });
    return collided ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_encounters: %s\n", e.what());
    return 1;
  }
}
