// run_mission: one mission in one process on simulated time (mission_runner.hpp),
// with the same record and report as the demo over DDS.
//   run_mission [--config DIR] [--scenario NAME|FILE] [--obstacles camera|truth|none]
//               [--report DIR] [--timeout S] [--quiet]
// Writes DIR/record/ (the recorder's CSV files), map.png, states.png and metrics.md,
// and prints the outcome (report::mission_outcome) and the figures.
// Exit code: 0 arrived, 3 collided, 4 aborted, 5 timed out, 1 an error.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "tools/mission_report.hpp"
#include "tools/mission_runner.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  std::string config_dir = "config";
  std::string scenario = "paper";
  std::string obstacles = "camera";
  std::string report_dir = "report/run_mission";
  double timeout_s = 300.0;
  bool quiet = false;
  CLI::App app{"run_mission: one mission in one process, on simulated time, with its report"};
  app.add_option("--config", config_dir, "the nodes' configuration folder")->check(CLI::ExistingDirectory);
  app.add_option("--scenario", scenario, "a scenario name of <config>/scenarios/ or a file");
  app.add_option("--obstacles", obstacles, "the UAV's map: camera (its perception), truth (ground truth) or none")
      ->check(CLI::IsMember({"camera", "truth", "none"}));
  app.add_option("--report", report_dir, "where the record and the report go");
  app.add_option("--timeout", timeout_s, "simulated seconds before giving up");
  app.add_flag("--quiet", quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);
  try {
    std::string scenario_file = scenario;
    if (!std::filesystem::exists(scenario_file)) {
      scenario_file = (std::filesystem::path(config_dir) / "scenarios" / (scenario + ".yaml")).string();
    }
    runner::RunnerConfig config = runner::load_runner_config(config_dir, std::filesystem::absolute(scenario_file));
    config.obstacles = runner::obstacle_source_from_string(obstacles);
    config.timeout_s = timeout_s;
    if (quiet) spdlog::set_level(spdlog::level::warn);
    const runner::RunResult r = runner::run_mission(config, [&](double t, const std::string& state, double to_go) {
      if (!quiet)
        std::printf("\r  t %6.1f s  %-18s %6.1f m to go", t, state.c_str(), std::isfinite(to_go) ? to_go : 0.0);
      std::fflush(stdout);
    });
    if (!quiet) std::printf("\n");
    report::write_mission_log(r.log, (std::filesystem::path(report_dir) / "record").string());
    report::ReportInputs in = report::report_inputs(r.log, config.sim.scenario);
    in.hull_half_width_m = config.usv.planning.planner.footprint.half_width_m;
    in.usv_node = config.usv.basics.node_name;
    const auto figures = report::write_report(in, report_dir);
    std::printf("%s: %s; %.1f s simulated in %.1f s of wall time (%.1fx), %llu camera frames\n\n%s",
                config.sim.scenario.name.c_str(), report::outcome_line(figures.outcome).c_str(), r.sim_time_s,
                r.wall_time_s, r.sim_time_s / std::max(1e-9, r.wall_time_s), static_cast<unsigned long long>(r.frames),
                report::figures_markdown(figures).c_str());
    switch (figures.outcome.kind) {
      case report::Outcome::kArrived:
        return 0;
      case report::Outcome::kCollided:
        return 3;
      case report::Outcome::kAborted:
        return 4;
      case report::Outcome::kTimedOut:
        return 5;
    }
    return 5;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_mission: %s\n", e.what());
    return 1;
  }
}
