// run_experiments: the paper's comparisons as a batch of in-process missions
// (tools/experiments.hpp), deterministic, with a progress line per run (its
// outcome, report::outcome_line, length and tracking RMSE).
//   run_experiments [--experiment FILE] [--config DIR] [--out DIR] [--jobs N] [--records]
//                   [--block all|comparison|encounters]
// Writes to DIR: runs.csv (every run, every figure), summary.md (every
// table), tables.md (the tables of docs/experiments.md and the paper's
// ordering) and, when the experiment names a figure scenario,
// trajectories.png (the methods' tracks on its map) and trackers.png (NMPC
// against PID: states and controls). An experiment with an encounter block
// also gets encounters_<map>.md (the encounter table of each UAV map) and
// encounters.png (the scenarios of figure_of, a column per map); the
// encounter runs go one after the other (the planner's budget is wall time).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tools/encounter_set.hpp"
#include "tools/experiments.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  std::string experiment_file = "config/experiments/paper_table.yaml";
  std::string config_dir = "config";
  std::string out_dir;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool records = false;
  std::string block = "all";
  CLI::App app{"run_experiments: the paper's method comparison over scenarios and seeds, in one process"};
  app.add_option("--experiment", experiment_file, "the experiment file")->check(CLI::ExistingFile);
  app.add_option("--config", config_dir, "the nodes' configuration folder")->check(CLI::ExistingDirectory);
  app.add_option("--out", out_dir, "where the results go (default: report/experiments/<name>)");
  app.add_option("--jobs", jobs, "runs at the same time (default: the number of cores)")->check(CLI::Range(1u, 64u));
  app.add_flag("--records", records, "also write every run's record to <out>/records/");
  app.add_option("--block", block, "all, comparison (the comparison and its variants) or encounters")
      ->check(CLI::IsMember({"all", "comparison", "encounters"}));
  CLI11_PARSE(app, argc, argv);
  try {
    const experiments::ExperimentConfig experiment = experiments::load_experiment_config(experiment_file);
    if (out_dir.empty()) out_dir = "report/experiments/" + experiment.name;
    const std::filesystem::path out(out_dir);
    std::filesystem::create_directories(out);
    spdlog::set_level(spdlog::level::err);  // the runs' own warnings would drown the progress
    if (block != "comparison" && experiment.encounters) {
      const auto& e = *experiment.encounters;
      const std::vector<std::string> scenarios =
          e.scenarios.empty() ? report::default_encounter_scenarios() : e.scenarios;
      std::vector<std::vector<report::EncounterRun>> by_map;
      for (const std::string& map : e.uav_maps) {
        report::EncounterSetOptions options;
        options.config_dir = config_dir;
        options.uav_map = map;
        options.timeout_s = e.timeout_s;
        options.keep_logs_of = e.figure_of;
        std::size_t done = 0;
        by_map.push_back(report::run_encounter_set(scenarios, options, [&](const report::EncounterRun& r) {
          std::printf("[%3zu/%zu] encounters %-6s %-34s %-9s smallest CPA %.1f m\n", ++done, scenarios.size(),
                      map.c_str(), r.scenario.c_str(), r.outcome.c_str(), r.smallest_cpa_m);
          std::fflush(stdout);
        }));
        const std::string table = report::encounter_table(by_map.back(), map);
        std::ofstream(out / ("encounters_" + map + ".md")) << table;
        std::printf("\n%s\n", table.c_str());
      }
      if (!e.figure_of.empty()) {
        std::vector<report::EncounterPanel> panels;  // rows: scenarios; columns: maps
        for (const std::string& name : e.figure_of) {
          for (std::size_t m = 0; m < by_map.size(); ++m) {
            for (const report::EncounterRun& r : by_map[m]) {
              if (r.scenario == name) panels.push_back(report::encounter_panel(r, e.uav_maps[m]));
            }
          }
        }
        if (!panels.empty()) {
          const std::string png = (out / "encounters.png").string();
          report::write_encounter_figure(panels, png, static_cast<int>(by_map.size()));
          std::printf("figure: %s\n", png.c_str());
        }
      }
    }
    if (block == "encounters") return 0;
    experiments::BatchOptions options;
    options.jobs = jobs;
    if (records) options.records_dir = (out / "records").string();
    const auto start = std::chrono::steady_clock::now();
    const auto rows = experiments::run_experiment(
        experiment, config_dir,
        [&](std::size_t i, std::size_t n, const experiments::RunRow& r) {
          std::printf("[%3zu/%zu] %-18s %-16s %-8s seed %-3llu %-22s %6.2f m  RMSE %.3f m  (%.1f s of wall time)\n", i,
                      n, r.group.empty() ? "comparison" : r.group.c_str(), r.scenario.c_str(), r.method.c_str(),
                      static_cast<unsigned long long>(r.seed), report::outcome_line(r.figures.outcome).c_str(),
                      r.figures.metrics.length_m, r.figures.metrics.tracking_rmse_m, r.wall_time_s);
          std::fflush(stdout);
        },
        options);
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ofstream(out / "runs.csv") << experiments::runs_csv(rows);
    const std::string summary = experiments::summary_markdown(experiment, rows);
    std::ofstream(out / "summary.md") << summary;
    const std::string figure_scenario =
        experiment.figure_scenario.empty() ? experiment.comparison.scenarios.front() : experiment.figure_scenario;
    std::ofstream(out / "tables.md") << experiments::doc_tables(experiment, rows, figure_scenario) << "\n"
                                     << experiments::ordering_markdown(experiment, rows) << "\n"
                                     << experiments::goals_markdown(experiment, rows, figure_scenario, total_s) << "\n("
                                     << rows.size() << " runs in " << static_cast<int>(total_s + 0.5) << " s with "
                                     << jobs << " jobs.)\n";
    for (const auto& png : experiments::write_figures(experiment, rows, config_dir, out_dir)) {
      std::printf("figure: %s\n", png.c_str());
    }
    std::printf("\n%s\n%zu runs in %.1f s with %u jobs; written to %s/\n", summary.c_str(), rows.size(), total_s, jobs,
                out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_experiments: %s\n", e.what());
    return 1;
  }
  return 0;
}
