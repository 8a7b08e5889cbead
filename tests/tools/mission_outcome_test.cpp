// A mission's outcome (report::mission_outcome), the one rule every report
// uses: on synthetic records of a straight run past one block, a collision
// is collided even when the hull goes on to the goal; an abort is aborted
// with its reason, has no time to arrival, and is measured only up to the
// abort; an arrival is arrived with its time; a run still under way at the
// record's end timed out. The report's table, metrics.md and the
// experiments' tables say the same.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/world.hpp"
#include "tools/experiments.hpp"
#include "tools/mission_report.hpp"

namespace tandem::report {
namespace {

// One 2 x 2 m block centred at (30, 52): a hull sailing north along y = 50
// passes 1 m from its edge.
sim::World one_block() {
  sim::World w;
  sim::Obstacle b;
  b.name = "block";
  b.footprint_m = sim::box_footprint({30.0, 52.0}, 2.0, 2.0, 0.0);
  w.obstacles.push_back(b);
  return w;
}

constexpr double kT0 = 500.0;  // the record's first stamp (mission clock)

// A plan from (10, 50) north to (40, 50) at 1.5 m/s, started at kT0, its
// optimised trajectory 0.2 m west of where the hull sails.
PlanRecord the_plan() {
  PlanRecord p;
  p.plan_id = 1;
  p.optimised = true;
  p.start_s = kT0;
  p.trigger = "new goal";
  for (int k = 0; k <= 400; ++k) p.points.push_back({0.05 * k, 10.0 + 1.5 * 0.05 * k, 49.8, 0, 1.5, 0, 0, 60, 0});
  return p;
}

// The hull at time t (from kT0) is at `x(t)`, `y(t)`; samples every 0.05 s for `duration_s`.
template <typename X, typename Y>
MissionLog record(double duration_s, X x, Y y) {
  MissionLog log;
  for (int k = 0; 0.05 * k <= duration_s + 1e-9; ++k) {
    const double t = 0.05 * k;
    log.vessel.push_back({kT0 + t, x(t), y(t), 0.0, 1.5, 0.0, 0.0, 100.0 * t});
    if (k % 2 == 0) log.commands.push_back({kT0 + t, 60.0, 0.0, 5e-4, 1u});
  }
  log.plans.push_back(the_plan());
  log.states.push_back({kT0 - 1.0, "usv_node", "planning"});
  log.states.push_back({kT0, "usv_node", "tracking"});
  log.states.push_back({kT0, "sim_node", "running"});
  return log;
}

ReportInputs inputs(const MissionLog& log, const sim::World& world) {
  ReportInputs in;
  in.log = log;
  in.world = &world;
  in.start_m = {10.0, 50.0};
  in.goal_m = {40.0, 50.0};
  in.goal_tolerance_m = 2.0;
  in.hull_half_width_m = 0.54;
  in.title = "outcome test";
  return in;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(MissionOutcome, ArrivedWithItsTimeToArrival) {
  const sim::World world = one_block();
  const ReportInputs in = inputs(record(
                                     20.0, [](double t) { return 10.0 + 1.5 * t; }, [](double) { return 50.0; }),
                                 world);
  const MissionFigures f = compute_figures(in);
  EXPECT_EQ(f.outcome.kind, Outcome::kArrived);
  EXPECT_EQ(outcome_text(f.outcome), "arrived");
  EXPECT_TRUE(f.arrived);
  EXPECT_NEAR(f.time_to_arrival_s(), 28.0 / 1.5, 0.06);  // within 2 m of (40, 50)
  EXPECT_NEAR(f.outcome.at_s, f.time_to_arrival_s(), 1e-9);
  EXPECT_FALSE(f.outcome.collision.touched);
  EXPECT_NEAR(f.outcome.collision.min_clearance_m, 1.0, 1e-9);
  EXPECT_NEAR(f.outcome.collision.min_clearance_at_s, 19.0 / 1.5, 0.06);  // abeam the block's near corner
  EXPECT_NEAR(f.metrics.tracking_max_m, 0.2, 1e-9);
  const std::string table = figures_markdown(f);
  EXPECT_TRUE(has(table, "| outcome | arrived at 18.7 s |")) << table;
  EXPECT_TRUE(has(table, "0.54 m, to a true obstacle) | no (minimum clearance 1.00 m at 12.7 s) |")) << table;
  EXPECT_TRUE(has(table, "| mission time to arrival (first plan to arrival) | 18.7 s |")) << table;
}

// The hull swerves to 0.3 m of the block, then sails on to the goal, and
// usv_node says arrived: collided all the same.
TEST(MissionOutcome, ACollisionIsCollidedEvenWhenTheGoalIsReachedAfterwards) {
  const sim::World world = one_block();
  MissionLog log = record(
      20.0, [](double t) { return 10.0 + 1.5 * t; },
      [](double t) { return 10.0 + 1.5 * t >= 29.0 && 10.0 + 1.5 * t <= 31.0 ? 50.7 : 50.0; });
  log.states.push_back({kT0 + 18.8, "usv_node", "arrived"});
  const ReportInputs in = inputs(log, world);
  const MissionOutcome o = mission_outcome(in);
  EXPECT_EQ(o.kind, Outcome::kCollided);
  EXPECT_EQ(outcome_text(o), "collided");
  EXPECT_TRUE(o.collision.touched);
  EXPECT_NEAR(o.collision.first_contact_s, 19.0 / 1.5, 0.06);
  EXPECT_NEAR(o.at_s, o.collision.first_contact_s, 1e-9);
  EXPECT_NEAR(o.collision.min_clearance_m, 0.3, 1e-9);
  const MissionFigures f = compute_figures(in);
  EXPECT_EQ(f.outcome.kind, Outcome::kCollided);
  EXPECT_TRUE(f.arrived);                              // it did reach the goal
  EXPECT_NEAR(f.mission_time_s, 28.0 / 1.5, 0.06);     // the time it reached the goal is kept
  EXPECT_FALSE(std::isfinite(f.time_to_arrival_s()));  // but the mission did not arrive
  EXPECT_NEAR(f.min_clearance_m, 0.3, 1e-9);
  EXPECT_EQ(outcome_line(o).rfind("collided at 12.7 s (minimum clearance 0.30 m at 12.7 s)", 0), 0u) << outcome_line(o);
  // The report written from it (make_report's and run_mission's) says so.
  const auto dir = std::filesystem::temp_directory_path() / ("tandem_outcome_" + std::to_string(::getpid()));
  write_report(in, dir.string());
  std::ifstream file(dir / "metrics.md");
  std::stringstream md;
  md << file.rdbuf();
  EXPECT_TRUE(has(md.str(), "| outcome | collided at 12.7 s")) << md.str();
  EXPECT_TRUE(has(md.str(), "to a true obstacle) | yes, first at 12.7 s (minimum clearance 0.30 m at 12.7 s) |"))
      << md.str();
  EXPECT_TRUE(has(md.str(), "| mission time to arrival (first plan to arrival) | n/a (the mission did not arrive) |"))
      << md.str();
  EXPECT_FALSE(has(md.str(), "| outcome | arrived")) << md.str();
  std::filesystem::remove_all(dir);
}

// usv_node aborts at 10 s (no path) and the hull stops there; the plan's
// reference goes on without it.
TEST(MissionOutcome, AnAbortIsAbortedWithItsReasonAndMeasuredOnlyUpToIt) {
  const sim::World world = one_block();
  MissionLog log = record(
      30.0, [](double t) { return 10.0 + 1.5 * std::min(t, 10.0); }, [](double) { return 50.0; });
  log.states.push_back({kT0 + 10.0, "usv_node", "aborted"});
  const ReportInputs in = inputs(log, world);
  const MissionFigures f = compute_figures(in);
  EXPECT_EQ(f.outcome.kind, Outcome::kAborted);
  EXPECT_EQ(f.outcome.reason, "no path to the goal");
  EXPECT_EQ(outcome_text(f.outcome), "aborted (no path to the goal)");
  EXPECT_NEAR(f.outcome.at_s, 10.0, 1e-9);
  EXPECT_FALSE(f.arrived);
  EXPECT_FALSE(std::isfinite(f.mission_time_s));
  EXPECT_FALSE(std::isfinite(f.time_to_arrival_s()));
  // Measured up to the abort: 0.2 m off the reference all the way; after it
  // the reference runs away from the stopped hull at 1.5 m/s.
  EXPECT_NEAR(f.tracked_time_s, 10.0, 1e-9);
  EXPECT_NEAR(f.metrics.duration_s, 10.0, 0.051);
  EXPECT_NEAR(f.metrics.tracking_max_m, 0.2, 1e-9);
  EXPECT_NEAR(f.metrics.tracking_rmse_m, 0.2, 1e-9);
  EXPECT_NEAR(f.metrics.length_m, 15.0, 0.08);
  const std::string table = figures_markdown(f);
  EXPECT_TRUE(has(table, "| outcome | aborted (no path to the goal) at 10.0 s |")) << table;
  EXPECT_TRUE(has(table, "| mission time to arrival (first plan to arrival) | n/a (the mission did not arrive) |"))
      << table;
  EXPECT_TRUE(has(table, "| time measured (a plan tracked) | 10.0 s |")) << table;
  // usv_node's state lost, likewise.
  log.states.back().state = "state_lost";
  EXPECT_EQ(outcome_text(mission_outcome(inputs(log, world))), "aborted (the vessel's state was lost)");
}

// Still tracking, half-way, when the record ends.
TEST(MissionOutcome, ARunStillUnderWayAtTheEndTimedOut) {
  const sim::World world = one_block();
  ReportInputs in = inputs(record(
                               20.0, [](double t) { return 10.0 + 0.5 * t; }, [](double) { return 50.0; }),
                           world);
  const MissionFigures f = compute_figures(in);
  EXPECT_EQ(f.outcome.kind, Outcome::kTimedOut);
  EXPECT_EQ(outcome_text(f.outcome), "timed out");
  EXPECT_NEAR(f.outcome.at_s, 20.0, 1e-9);
  EXPECT_FALSE(std::isfinite(f.time_to_arrival_s()));
  EXPECT_NEAR(f.tracked_time_s, 20.0, 1e-9);
  EXPECT_TRUE(has(figures_markdown(f), "| outcome | timed out at 20.0 s |")) << figures_markdown(f);
  // A run stopped early (the demo: a node exited) is aborted for that reason.
  in.stopped_because = "usv_node exited early";
  EXPECT_EQ(outcome_text(mission_outcome(in)), "aborted (usv_node exited early)");
}

// The experiments' tables count the same outcomes and list the runs that did not arrive.
TEST(MissionOutcome, TheExperimentsTablesSayEachRunsOutcome) {
  const sim::World world = one_block();
  const auto x = [](double t) { return 10.0 + 1.5 * t; };
  const auto row = [&](std::uint64_t seed, const MissionLog& log) {
    experiments::RunRow r;
    r.scenario = "paper";
    r.method = "GOP+LOP";
    r.seed = seed;
    r.figures = compute_figures(inputs(log, world));
    r.arrived = r.figures.outcome.kind == Outcome::kArrived;
    r.collided = r.figures.outcome.collision.touched;
    return r;
  };
  MissionLog aborted = record(
      30.0, [](double t) { return 10.0 + 1.5 * std::min(t, 10.0); }, [](double) { return 50.0; });
  aborted.states.push_back({kT0 + 10.0, "usv_node", "aborted"});
  const std::vector<experiments::RunRow> rows = {
      row(1, record(20.0, x, [](double) { return 50.0; })),
      row(2, record(20.0, x, [](double t) { return 10.0 + 1.5 * t >= 29.0 && 10.0 + 1.5 * t <= 31.0 ? 50.7 : 50.0; })),
      row(3, aborted)};
  experiments::ExperimentConfig e;
  e.comparison.scenarios = {"paper"};
  e.comparison.methods = {"GOP+LOP"};
  e.comparison.seeds = {1, 2, 3};
  const std::string tables = experiments::doc_tables(e, rows, "paper");
  EXPECT_TRUE(has(tables, "| 1/3 arrived, 1 collided, 1 aborted |")) << tables;
  EXPECT_TRUE(has(tables, "- comparison, paper, GOP+LOP, seed 2: collided at 12.7 s")) << tables;
  EXPECT_TRUE(has(tables, "- comparison, paper, GOP+LOP, seed 3: aborted (no path to the goal) at 10.0 s")) << tables;
  EXPECT_FALSE(has(tables, "seed 1:")) << tables;
  // Time to arrival over the run that arrived alone.
  EXPECT_TRUE(has(tables, "| 18.7 |")) << tables;
  const std::string csv = experiments::runs_csv(rows);
  EXPECT_TRUE(has(csv, ",\"collided\",")) << csv;
  EXPECT_TRUE(has(csv, ",\"aborted (no path to the goal)\",10,")) << csv;
  const std::string summary = experiments::summary_markdown(e, rows);
  EXPECT_TRUE(has(summary, "Runs that did not arrive:")) << summary;
}

}  // namespace
}  // namespace tandem::report
