// make_report: a mission report from a record (tools/recorder) and its scenario.
//   make_report --record DIR --scenario config/scenarios/paper.yaml [--out DIR]
// Writes map.png, states.png and metrics.md into --out (default: the record's folder).
#include <CLI/CLI.hpp>
#include <cstdio>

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
    const report::MissionFigures f =
        report::write_report(report::report_inputs(report::read_mission_log(record), sc), out);
    const std::string table = report::figures_markdown(f);
    std::printf("%s", table.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
