// The experiment runner: the same run twice gives the same numbers to the
// last digit (all but the measured control time), and on a small fixed
// batch the ordering of the seed's table 1 holds: with the UAV's map and the
// optimised trajectory (GOP+LOP) the way is the shortest and the tracking
// the most accurate, against the range scans alone (LOP) and the planner's
// trajectory as it is (GP+LOP).
#include "tools/experiments.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace tandem::experiments {
namespace {

const std::string kConfig = std::string(TANDEM_SOURCE_DIR) + "/config";

TEST(Experiments, TheSameRunTwiceGivesTheSameNumbers) {
  const Method method = method_from_name("GOP+LOP");
  const RunRow a = run_one(kConfig, "paper", method, 7, "truth", 60.0);
  const RunRow b = run_one(kConfig, "paper", method, 7, "truth", 60.0);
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
  const RunRow c = run_one(kConfig, "paper", method, 8, "truth", 60.0);
  EXPECT_NE(fa.metrics.tracking_rmse_m, c.figures.metrics.tracking_rmse_m);
}

TEST(Experiments, TheSeedsOrderingHoldsOnASmallBatch) {
  ExperimentConfig e;
  e.name = "ordering";
  e.scenarios = {"paper"};
  e.methods = {"LOP", "GP+LOP", "GOP+LOP"};
  e.seeds = {1};
  e.timeout_s = 120.0;
  const auto rows = run_experiment(e, kConfig);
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
  EXPECT_NE(runs_csv(rows).find("paper,GOP+LOP,1,1,0,"), std::string::npos) << runs_csv(rows);
}

TEST(Experiments, TheExperimentFileIsValidated) {
  const auto c = load_experiment_config(kConfig + "/experiments/paper_table.yaml");
  EXPECT_EQ(c.methods.size(), 4u);
  EXPECT_THROW(method_from_name("RRT"), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::experiments
