// run_experiments: the seed's comparisons as a batch of in-process missions
// (tools/experiments.hpp), deterministic, with a progress line per run.
//   run_experiments [--experiment FILE] [--config DIR] [--out DIR]
// Writes DIR/runs.csv (every run, every figure) and DIR/summary.md (the tables).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tools/experiments.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  std::string experiment_file = "config/experiments/paper_table.yaml";
  std::string config_dir = "config";
  std::string out_dir;
  CLI::App app{"run_experiments: the seed's method comparison over scenarios and seeds, in one process"};
  app.add_option("--experiment", experiment_file, "the experiment file")->check(CLI::ExistingFile);
  app.add_option("--config", config_dir, "the nodes' configuration folder")->check(CLI::ExistingDirectory);
  app.add_option("--out", out_dir, "where runs.csv and summary.md go (default: report/experiments/<name>)");
  CLI11_PARSE(app, argc, argv);
  try {
    const experiments::ExperimentConfig experiment = experiments::load_experiment_config(experiment_file);
    if (out_dir.empty()) out_dir = "report/experiments/" + experiment.name;
    spdlog::set_level(spdlog::level::err);  // the runs' own warnings would drown the progress
    const auto start = std::chrono::steady_clock::now();
    const auto rows = experiments::run_experiment(
        experiment, config_dir, [&](std::size_t i, std::size_t n, const experiments::RunRow& r) {
          std::printf("[%3zu/%zu] %-16s %-8s seed %-3llu %s  %6.2f m  RMSE %.3f m  %.1f s in %.1f s\n", i, n,
                      r.scenario.c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed),
                      r.collided ? "COLLIDED" : r.arrived ? "arrived " : "stopped ", r.figures.metrics.length_m,
                      r.figures.metrics.tracking_rmse_m, r.figures.mission_time_s, r.wall_time_s);
          std::fflush(stdout);
        });
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::filesystem::create_directories(out_dir);
    std::ofstream(std::filesystem::path(out_dir) / "runs.csv") << experiments::runs_csv(rows);
    const std::string summary = experiments::summary_markdown(experiment, rows);
    std::ofstream(std::filesystem::path(out_dir) / "summary.md") << summary;
    std::printf("\n%s\n%zu runs in %.1f s; written to %s/\n", summary.c_str(), rows.size(), total_s, out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_experiments: %s\n", e.what());
    return 1;
  }
  return 0;
}
