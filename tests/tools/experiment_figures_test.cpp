// The experiments' comparison figures: both are written for two small runs,
// decode to an image showing each run's colour, and a path that cannot be
// written throws.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "sim/scenario.hpp"
#include "tools/experiment_figures.hpp"
#include "tools/mission_log.hpp"
#include "tools/plot.hpp"

namespace tandem::report {
namespace {

// North from (10, 50) at `speed` m/s, `offset` m east of one plan's
// straight reference at 1.5 m/s; a command every 0.1 s; arrival at 20 s.
MissionLog straight_run(double offset_m, double speed_mps, double tau_u_n) {
  MissionLog log;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    log.vessel.push_back({t, 10.0 + speed_mps * t, 50.0 + offset_m, 0.0, speed_mps, 0.0, 0.0, 100.0 * t});
    log.commands.push_back({t, tau_u_n + 5.0 * std::sin(t), 0.5 * std::cos(t), 2e-4, 1u});
  }
  PlanRecord p;
  p.plan_id = 1;
  p.optimised = true;
  p.start_s = 0.0;
  for (int k = 0; k <= 200; ++k) p.points.push_back({0.1 * k, 10.0 + 1.5 * 0.1 * k, 50.0, 0, 1.5, 0, 0, 60, 0});
  log.plans.push_back(p);
  log.states.push_back({0.0, "usv_node", "tracking"});
  log.states.push_back({20.0, "usv_node", "arrived"});
  return log;
}

// Two blocks beside the route, one of them appearing after 5 s.
sim::Scenario small_scenario() {
  sim::Scenario sc;
  sc.name = "two_blocks";
  sc.start = {10.0, 50.0, 0.0};
  sc.goal.pose = {40.0, 50.0, 0.0};
  sc.goal.tolerance_m = 2.0;
  sim::Obstacle a;
  a.name = "west";
  a.footprint_m = sim::box_footprint({25.0, 44.0}, 6.0, 4.0, 0.3);
  sim::Obstacle b = a;
  b.name = "east, later";
  b.footprint_m = sim::box_footprint({30.0, 56.0}, 4.0, 4.0, 0.0);
  b.appears_at_s = 5.0;
  sc.world.obstacles = {a, b};
  return sc;
}

// Pixels within `tol` of `colour` in every channel.
int pixels_of(const cv::Mat& img, const cv::Scalar& colour, int tol = 30) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      bool near = true;
      for (int ch = 0; ch < 3; ++ch) near = near && std::abs(p[ch] - static_cast<int>(colour[ch])) <= tol;
      n += near ? 1 : 0;
    }
  }
  return n;
}

class ExperimentFigures : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("tandem_experiment_figures_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    runs_ = {{"NMPC", straight_run(0.0, 1.5, 60.0)}, {"PID", straight_run(0.3, 1.45, 75.0)}};
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The figure at `path`, decoded, showing both runs' colours well beyond
  // their legend entries (a short line each).
  void expect_both_runs_drawn(const std::filesystem::path& path) const {
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << path;
    EXPECT_GT(img.cols, 400);
    EXPECT_GT(img.rows, 400);
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      EXPECT_GT(pixels_of(img, plot::run_colour(i)), 400) << runs_[i].method << " in " << path;
    }
  }

  std::filesystem::path dir_;
  std::vector<MethodRun> runs_;
};

TEST_F(ExperimentFigures, MethodComparisonShowsEveryTrack) {
  const auto path = dir_ / "methods.png";
  draw_method_comparison(small_scenario(), runs_, "two runs", path.string());
  expect_both_runs_drawn(path);
  // The obstacles are drawn: the one there from the start and the later one.
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
  EXPECT_GT(pixels_of(img, plot::kObstacleFill, 5), 1000);
  EXPECT_GT(pixels_of(img, plot::kLaterFill, 5), 1000);
}

TEST_F(ExperimentFigures, TrackerComparisonShowsEveryRun) {
  const auto path = dir_ / "trackers.png";
  draw_tracker_comparison(runs_, "two runs", path.string());
  expect_both_runs_drawn(path);
}

TEST_F(ExperimentFigures, NothingToDrawStillMakesAFigure) {
  draw_method_comparison(small_scenario(), {}, "no runs", (dir_ / "methods.png").string());
  draw_tracker_comparison({}, "no runs", (dir_ / "trackers.png").string());
  EXPECT_FALSE(cv::imread((dir_ / "methods.png").string()).empty());
  EXPECT_FALSE(cv::imread((dir_ / "trackers.png").string()).empty());
}

TEST_F(ExperimentFigures, AnUnwritablePathThrows) {
  const std::string path = (dir_ / "no such folder" / "figure.png").string();
  EXPECT_THROW(draw_method_comparison(small_scenario(), runs_, "t", path), std::runtime_error);
  EXPECT_THROW(draw_tracker_comparison(runs_, "t", path), std::runtime_error);
}

}  // namespace
}  // namespace tandem::report
