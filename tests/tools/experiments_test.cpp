// The experiment runner: the same run twice gives the same numbers to the
// last digit (all but the measured control time), and on a small fixed
// batch the ordering of the seed's table 1 holds: with the UAV's map and the
// optimised trajectory (GOP+LOP) the way is the shortest and the tracking
// the most accurate, against the range scans alone (LOP) and the planner's
// trajectory as it is (GP+LOP).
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

TEST(Experiments, TheSeedsOrderingHoldsOnASmallBatch) {
  ExperimentConfig e;
  e.name = "ordering";
  e.comparison.scenarios = {"paper"};
  e.comparison.methods = {"LOP", "GP+LOP", "GOP+LOP"};
  e.comparison.seeds = {1};
  e.timeout_s = 120.0;
  // Two jobs: the rows come back in order, with the numbers of one job.
  BatchOptions two;
  two.jobs = 2;
  const auto rows = run_experiment(e, kConfig, {}, two);
  ASSERT_EQ(rows.size(), 3u);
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
  // The tables name every method.
  const std::string md = summary_markdown(e, rows);
  for (const char* m : {"| LOP |", "| GP+LOP |", "| GOP+LOP |"}) EXPECT_NE(md.find(m), std::string::npos) << m;
  EXPECT_NE(runs_csv(rows).find("comparison,paper,GOP+LOP,1,1,0,"), std::string::npos) << runs_csv(rows);
  EXPECT_NE(ordering_markdown(e, rows).find("- paper: GOP+LOP is the shortest"), std::string::npos)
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
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tandem::experiments
