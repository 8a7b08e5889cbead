// The experiment runner: the same run twice gives the same numbers to the
// last digit (all but the measured control time), and on a small fixed
// batch the ordering of the paper's table 1 holds: with the UAV's map and the
// optimised trajectory (GOP+LOP) the way is the shortest and the tracking
// the most accurate, against the range scans alone (LOP) and the planner's
// trajectory as it is (GP+LOP), and that of its table 2: the NMPC tracks
// better than the PID (GOP+LP).
#include "tools/experiments.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "shared/core/config_reader.hpp"

namespace tandem::experiments {
namespace {

const std::string kConfig = std::string(TANDEM_SOURCE_DIR) + "/config";

RunSpec paper_run(std::uint64_t seed) {
  RunSpec r;
  r.scenario = "paper";
  r.method = method_from_name("GOP+LOP");
  r.seed = seed;
  r.timeout_s = 60.0;
  return r;
}

TEST(Experiments, TheSameRunTwiceGivesTheSameNumbers) {
  const RunRow a = run_one(kConfig, paper_run(7));
  const RunRow b = run_one(kConfig, paper_run(7));
  ASSERT_TRUE(a.arrived);
  EXPECT_EQ(a.arrived, b.arrived);
  const auto& fa = a.figures;
  const auto& fb = b.figures;
  EXPECT_EQ(fa.metrics.length_m, fb.metrics.length_m);
  EXPECT_EQ(fa.metrics.tracking_rmse_m, fb.metrics.tracking_rmse_m);
  EXPECT_EQ(fa.metrics.tracking_max_m, fb.metrics.tracking_max_m);
  EXPECT_EQ(fa.metrics.cross_track_rmse_m, fb.metrics.cross_track_rmse_m);
  EXPECT_EQ(fa.metrics.mean_speed_mps, fb.metrics.mean_speed_mps);
  EXPECT_EQ(fa.metrics.energy_j, fb.metrics.energy_j);
  EXPECT_EQ(fa.min_clearance_m, fb.min_clearance_m);
  EXPECT_EQ(fa.mission_time_s, fb.mission_time_s);
  EXPECT_EQ(fa.plans, fb.plans);
  // Another seed is another run (the sensors' noise).
  const RunRow c = run_one(kConfig, paper_run(8));
  EXPECT_NE(fa.metrics.tracking_rmse_m, c.figures.metrics.tracking_rmse_m);
}

TEST(Experiments, ThePapersOrderingHoldsOnASmallBatch) {
  ExperimentConfig e;
  e.name = "ordering";
  e.comparison.scenarios = {"paper"};
  e.comparison.methods = {"LOP", "GP+LOP", "GOP+LOP", "GOP+LP"};
  e.comparison.seeds = {1};
  e.timeout_s = 120.0;
  // Two jobs: the rows come back in order, with the numbers of one job.
  BatchOptions two;
  two.jobs = 2;
  const auto rows = run_experiment(e, kConfig, {}, two);
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& r : rows) {
    EXPECT_TRUE(r.arrived) << r.method;
    EXPECT_FALSE(r.collided) << r.method;
  }
  const auto& lop = rows[0].figures.metrics;
  const auto& gp = rows[1].figures.metrics;
  const auto& gop = rows[2].figures.metrics;
  EXPECT_LT(gop.length_m, lop.length_m) << "the UAV's map against the range scans alone";
  EXPECT_LE(gop.length_m, gp.length_m + 0.5) << "optimised against the planner's trajectory";
  EXPECT_LT(gop.tracking_rmse_m, gp.tracking_rmse_m);
  EXPECT_LT(gop.tracking_rmse_m, lop.tracking_rmse_m);
  // Table 2: the NMPC tracks the optimised trajectories better than the PID.
  const auto& pid = rows[3].figures.metrics;
  EXPECT_LT(gop.tracking_rmse_m, pid.tracking_rmse_m) << "NMPC against PID";
  EXPECT_LT(gop.tracking_max_m, pid.tracking_max_m) << "NMPC against PID";
  // The tables name every method.
  const std::string md = summary_markdown(e, rows);
  for (const char* m : {"| LOP |", "| GP+LOP |", "| GOP+LOP |", "| GOP+LP |"}) {
    EXPECT_NE(md.find(m), std::string::npos) << m;
  }
  EXPECT_NE(runs_csv(rows).find("comparison,paper,GOP+LOP,1,1,0,"), std::string::npos) << runs_csv(rows);
  EXPECT_NE(ordering_markdown(e, rows).find("- paper: GOP+LOP is the shortest"), std::string::npos)
      << ordering_markdown(e, rows);
  EXPECT_NE(ordering_markdown(e, rows).find("NMPC against PID: better RMSE, better maximum"), std::string::npos)
      << ordering_markdown(e, rows);
  // A run on its own gives the numbers it gave in the batch of two jobs.
  RunSpec alone;
  alone.scenario = "paper";
  alone.method = method_from_name("GP+LOP");
  alone.seed = 1;
  alone.timeout_s = 120.0;
  const RunRow single = run_one(kConfig, alone);
  EXPECT_EQ(single.figures.metrics.tracking_rmse_m, rows[1].figures.metrics.tracking_rmse_m);
  EXPECT_EQ(single.figures.metrics.length_m, rows[1].figures.metrics.length_m);
}

TEST(Experiments, TheExperimentFileIsValidated) {
  const auto c = load_experiment_config(kConfig + "/experiments/paper_table.yaml");
  EXPECT_EQ(c.comparison.methods.size(), 4u);
  EXPECT_FALSE(c.variants.empty());
  EXPECT_EQ(c.figure_scenario, "paper");
  EXPECT_THROW(method_from_name("RRT"), std::invalid_argument);
  // The runs: the comparison's first, the figure runs keep their record.
  const auto runs = plan_runs(c);
  std::size_t comparison = 0, kept = 0;
  for (const auto& r : runs) {
    comparison += r.group.empty() ? 1 : 0;
    kept += r.keep_log ? 1 : 0;
    if (r.keep_log) {
      EXPECT_EQ(r.scenario, "paper");
    }
  }
  EXPECT_EQ(comparison, c.comparison.scenarios.size() * c.comparison.methods.size() * c.comparison.seeds.size());
  EXPECT_EQ(kept, c.comparison.methods.size());
  EXPECT_TRUE(runs.front().group.empty());
  EXPECT_FALSE(runs.back().group.empty());
  // The encounter block: the whole set, with the true map and the network's.
  ASSERT_TRUE(c.encounters.has_value());
  EXPECT_TRUE(c.encounters->scenarios.empty());
  EXPECT_EQ(c.encounters->uav_maps, (std::vector<std::string>{"truth", "camera"}));
  EXPECT_FALSE(c.encounters->figure_of.empty());
}

// The goals and the ordering are stated from the rows, met or not.
TEST(Experiments, GoalsAndOrderingSayWhatHolds) {
  ExperimentConfig e;
  e.comparison.scenarios = {"paper"};
  e.comparison.methods = {"GOP+LOP", "GOP+LP"};
  e.comparison.seeds = {1};
  RunGroup current;
  current.name = "current";
  current.scenarios = {"paper"};
  current.methods = {"GOP+LOP"};
  current.seeds = {1};
  e.variants = {current};
  const auto row = [](const std::string& group, const std::string& method, double rmse, double max, double speed,
                      double length) {
    RunRow r;
    r.group = group;
    r.scenario = "paper";
    r.method = method;
    r.seed = 1;
    r.arrived = true;
    r.figures.metrics.tracking_rmse_m = rmse;
    r.figures.metrics.tracking_max_m = max;
    r.figures.metrics.mean_speed_mps = speed;
    r.figures.metrics.length_m = length;
    return r;
  };
  const std::vector<RunRow> rows = {row("", "GOP+LOP", 0.04, 0.20, 1.7, 58.0), row("", "GOP+LP", 0.03, 0.10, 1.7, 57.0),
                                    row("current", "GOP+LOP", 0.30, 0.5, 1.6, 58.0)};
  const std::string goals = goals_markdown(e, rows, "paper", 100.0);
  EXPECT_NE(goals.find("RMSE <= 0.05 m | 0.040 m | yes"), std::string::npos) << goals;
  EXPECT_NE(goals.find("maximum error <= 0.12 m | 0.200 m | **no**"), std::string::npos) << goals;
  EXPECT_NE(goals.find("mean speed >= 1.675 m/s | 1.700 m/s | yes"), std::string::npos) << goals;
  EXPECT_NE(goals.find("current: tracking RMSE <= 0.15 m | 0.300 m | **no**"), std::string::npos) << goals;
  EXPECT_NE(goals.find("within 120 s | 100 s for 3 runs | yes"), std::string::npos) << goals;
  const std::string order = ordering_markdown(e, rows);
  EXPECT_NE(order.find("GOP+LOP is **not** the shortest"), std::string::npos) << order;
  EXPECT_NE(order.find("NMPC against PID: **worse** RMSE, **worse** maximum"), std::string::npos) << order;
  const std::string tables = doc_tables(e, rows, "paper");
  EXPECT_NE(tables.find("| paper, GOP+LOP | 52.85 | 0.113 | 0.2312 | 1.675 |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| current | GOP+LOP | 1 |"), std::string::npos) << tables;
}

TEST(Experiments, ABadExperimentFileIsRefusedNamingTheKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("tandem_experiments_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto refused = [&](const std::string& text, const std::string& key) {
    const std::string file = (dir / "bad.yaml").string();
    std::ofstream(file) << text;
    try {
      load_experiment_config(file);
    } catch (const core::ConfigError& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  const std::string head = "name: bad\nscenarios: [paper]\nmethods: [GOP+LOP]\nseeds: [1]\n";
  EXPECT_TRUE(refused(head + "variants:\n  - {name: Has Space, scenarios: [paper], methods: [LOP], seeds: [1]}\n",
                      "variants[0].name"));
  EXPECT_TRUE(refused(head + "variants:\n  - {name: a, scenarios: [paper], methods: [PID], seeds: [1]}\n",
                      "variants[0].methods"));
  EXPECT_TRUE(refused(head + "variants:\n  - {name: a, scenarios: [paper], methods: [LOP], seeds: [1], "
                             "disturbances: {current: {speed: 1}}}\n",
                      "speed"));
  EXPECT_TRUE(refused(head + "figures: {scenario: narrow_channel}\n", "figures.scenario"));
  EXPECT_TRUE(refused(head + "seeds_typo: [1]\n", "seeds_typo"));
  EXPECT_TRUE(refused(head + "encounters: {uav_maps: [sonar]}\n", "encounters.uav_maps"));
  EXPECT_TRUE(refused(head + "encounters: {uav_maps: [truth], typo: 1}\n", "typo"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tandem::experiments
