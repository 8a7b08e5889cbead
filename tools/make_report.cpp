// make_report: a mission report from a record (tools/recorder) and its scenario.
//   make_report --record DIR --scenario config/scenarios/paper.yaml [--out DIR]
//               [--hull-half-width M] [--stopped-because TEXT]
// Writes map.png, states.png and metrics.md into --out (default: the record's
// folder); prints "outcome: ..." (report::outcome_line: it starts with
// collided, arrived, aborted (<reason>) or timed out) and the figures' table.
// Exits 0 when the report is written, whatever the outcome; 1 when it cannot be.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "sim/scenario.hpp"
#include "tools/mission_report.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  std::string record;
  std::string scenario_file;
  std::string out;
  double hull_half_width_m = core::HullFootprint{}.half_width_m;
  std::string stopped_because;
  CLI::App app{"make_report: plots and figures of a recorded mission"};
  app.add_option("--record", record, "the record's folder")->required()->check(CLI::ExistingDirectory);
  app.add_option("--scenario", scenario_file, "the scenario it sailed")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "where the report goes (default: the record's folder)");
  app.add_option("--hull-half-width", hull_half_width_m,
                 "the hull touches an obstacle when its centre is closer than this, m (usv_node.yaml's "
                 "planning.hull_half_width_m; default 0.54)")
      ->check(CLI::Range(core::kMinHalfWidthM, core::kMaxHalfWidthM));
  app.add_option("--stopped-because", stopped_because,
                 "the run was stopped before its time limit, for this reason: a mission that did not collide, "
                 "arrive or abort is aborted for it rather than timed out");
  CLI11_PARSE(app, argc, argv);
  if (out.empty()) out = record;
  try {
    const sim::Scenario sc = sim::load_scenario(scenario_file);
    report::ReportInputs in = report::report_inputs(report::read_mission_log(record), sc);
    in.hull_half_width_m = hull_half_width_m;
    in.stopped_because = stopped_because;
    const report::MissionFigures f = report::write_report(in, out);
    std::printf("outcome: %s\n\n%s", report::outcome_line(f.outcome).c_str(), report::figures_markdown(f).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
