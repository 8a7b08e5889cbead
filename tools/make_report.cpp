// make_report: a mission report from a record (tools/recorder) and its scenario.
//   make_report --record DIR --scenario config/scenarios/paper.yaml [--out DIR]
// Writes map.png, states.png and metrics.md into --out (default: the record's folder).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/scenario.hpp"
#include "tools/mission_report.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  std::string record;
  std::string scenario_file;
  std::string out;
  CLI::App app{"make_report: plots and figures of a recorded mission"};
  app.add_option("--record", record, "the record's folder")->required()->check(CLI::ExistingDirectory);
  app.add_option("--scenario", scenario_file, "the scenario it sailed")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "where the report goes (default: the record's folder)");
  CLI11_PARSE(app, argc, argv);
  if (out.empty()) out = record;
  try {
    const sim::Scenario sc = sim::load_scenario(scenario_file);
    report::ReportInputs in;
    in.log = report::read_mission_log(record);
    in.world = &sc.world;
    in.start_m = {sc.start.x_m, sc.start.y_m};
    // Arrival is at the last goal (the scenario's, or that of its last goal change).
    const sim::ScenarioGoal& goal = sc.goal_changes.empty() ? sc.goal : sc.goal_changes.back().goal;
    in.goal_m = {goal.pose.x_m, goal.pose.y_m};
    in.goal_tolerance_m = goal.tolerance_m;
    in.title = "Tandem mission, scenario '" + sc.name + "'";
    std::filesystem::create_directories(out);
    const report::MissionFigures f = report::compute_figures(in);
    report::draw_map(in, (std::filesystem::path(out) / "map.png").string());
    report::draw_states(in, (std::filesystem::path(out) / "states.png").string());
    const std::string table = report::figures_markdown(f);
    std::ofstream(std::filesystem::path(out) / "metrics.md")
        << "# " << in.title << "\n\n" << table << "\nTracking error: distance to the tracked reference (the optimised "
        << "trajectory of the plan in force) at the same time; cross-track error: distance to that reference's "
        << "path. Times are the mission clock's.\n";
    std::printf("%s", table.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
