// The mission record and report: a record written and read back is the
// same; the figures of a known run are what they must be; the plots are
// written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sim/scenario.hpp"
#include "tools/mission_log.hpp"
#include "tools/mission_report.hpp"

namespace tandem::report {
namespace {

// A straight run north at 1.5 m/s from (10, 50), 0.2 m east of a reference
// that a replan at t = 10 s moves 0.1 m further east.
MissionLog straight_run() {
  MissionLog log;
  log.world_time_offset_s = 1000.0;
  const double t0 = 1000.0;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.05 * k;
    log.vessel.push_back({t0 + t, 10.0 + 1.5 * t, 50.2, 0.0, 1.5, 0.0, 0.0, 100.0 * t});
    if (k % 2 == 0) log.commands.push_back({t0 + t, 60.0, 0.0, 3e-4, k < 200 ? 1u : 2u});
    log.uav.push_back({t0 + t, 20.0 + 1.5 * t, 50.0, -30.0});
  }
  for (std::uint32_t id : {1u, 2u}) {
    for (bool opt : {false, true}) {
      PlanRecord p;
      p.plan_id = id;
      p.optimised = opt;
      p.start_s = t0 + (id == 1 ? 0.0 : 10.0);
      const double x0 = id == 1 ? 10.0 : 25.0;
      const double y = opt ? (id == 1 ? 50.0 : 50.1) : 49.0;  // the initial ones are off: not tracked
      for (int k = 0; k <= 600; ++k) p.points.push_back({0.05 * k, x0 + 1.5 * 0.05 * k, y, 0, 1.5, 0, 0, 60, 0});
      log.plans.push_back(p);
    }
  }
  log.mapped.push_back({t0 + 1.0, 40.0, 55.0});
  log.states.push_back({t0, "usv_node", "tracking"});
  return log;
}

TEST(MissionLog, WrittenAndReadBackIsTheSame) {
  const MissionLog a = straight_run();
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("tandem_log_" + std::to_string(::getpid()))).string();
  write_mission_log(a, dir);
  const MissionLog b = read_mission_log(dir);
  ASSERT_EQ(b.vessel.size(), a.vessel.size());
  ASSERT_EQ(b.plans.size(), a.plans.size());
  EXPECT_EQ(b.plans[3].points.size(), a.plans[3].points.size());
  EXPECT_EQ(b.plans[1].optimised, true);
  EXPECT_DOUBLE_EQ(b.vessel[17].x_m, a.vessel[17].x_m);
  EXPECT_EQ(b.commands[250 / 2].plan_id, 2u);
  EXPECT_EQ(b.states[0].state, "tracking");
  EXPECT_DOUBLE_EQ(b.world_time_offset_s, 1000.0);
  std::filesystem::remove_all(dir);
}

// A vessel crossing east at 2 m/s under the UAV's track; a second one far
// away that the UAV never comes near. usv_node's moving track follows the
// first 1 m off, changes its id once, and a false track appears for 10 s.
MissionLog run_with_tracks() {
  MissionLog log = straight_run();
  const double t0 = 1000.0;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.5 * k;
    log.true_tracks.push_back({t0 + t, 7, true, true, 30.0, 30.0 + 2.0 * t, 0.0, 2.0, 10.0, 4.0, 1.0});
    log.true_tracks.push_back({t0 + t, 9, true, true, 150.0, 10.0, 1.0, 0.0, 10.0, 4.0, 1.0});
    const std::uint32_t id = k < 20 ? 3 : 4;
    log.tracks.push_back({t0 + t, id, true, true, 31.0, 30.0 + 2.0 * t, 0.0, 2.0, 10.0, 4.0, 0.99});
    if (k >= 10 && k < 30) log.tracks.push_back({t0 + t, 5, true, true, 60.0, 80.0, 0.5, 0.0, 3.0, 2.0, 0.9});
    log.tracks.push_back({t0 + t, 6, true, false, 40.0, 55.0, 0.0, 0.0, 3.0, 3.0, 0.99});  // a static block
  }
  return log;
}

TEST(MissionReport, TracksAreScoredAgainstTheTruthTheUavSaw) {
  const auto scores = tracking_scores(run_with_tracks());
  ASSERT_TRUE(scores.has_value());
  EXPECT_EQ(scores->frames, 41u);
  // Vessel 9 is never within the camera's reach: not scored (never missed).
  EXPECT_EQ(scores->confirmations.size(), 1u);
  EXPECT_NEAR(scores->position_rmse_m, 1.0, 1e-9);
  EXPECT_NEAR(scores->velocity_rmse_mps, 0.0, 1e-9);
  EXPECT_EQ(scores->identity_switches, 1u);
  EXPECT_EQ(scores->false_tracks, 1u);  // track 5; the static block is not a moving track
  // GOSPA per frame (c = 5 m, p = 2): before the UAV comes within 14 m of
  // vessel 7 (t < 3.5 s, 7 frames) its track is a false one, sqrt(25 / 2);
  // then 1 m for the true pair, sqrt(1 + 25 / 2) with the false track 5
  // (20 frames), 1 m again (the other 14 frames).
  const double alone = std::sqrt(12.5), with_false = std::sqrt(1.0 + 12.5);
  EXPECT_NEAR(scores->mean_gospa_m, (7.0 * alone + 20.0 * with_false + 14.0 * 1.0) / 41.0, 1e-6);
  EXPECT_FALSE(tracking_scores(straight_run()).has_value());  // no tracks: no scores
  // The record keeps them (tracks.csv, tracks_true.csv).
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("tandem_tracks_" + std::to_string(::getpid()))).string();
  write_mission_log(run_with_tracks(), dir);
  const MissionLog back = read_mission_log(dir);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(back.tracks.size(), run_with_tracks().tracks.size());
  ASSERT_EQ(back.true_tracks.size(), run_with_tracks().true_tracks.size());
  EXPECT_EQ(back.tracks[1].id, run_with_tracks().tracks[1].id);
  EXPECT_DOUBLE_EQ(back.true_tracks[3].y_m, run_with_tracks().true_tracks[3].y_m);
  // And the report says so.
  const std::string md = figures_markdown(compute_figures(report_inputs(run_with_tracks(), sim::Scenario{})));
  EXPECT_NE(md.find("identity switches, false tracks per minute | 1, 3.00"), std::string::npos) << md;
}

TEST(MissionReport, FiguresOfAKnownRunAndThePlots) {
  const sim::Scenario sc = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  ReportInputs in;
  in.log = straight_run();
  in.world = &sc.world;
  in.start_m = {10.0, 50.0};
  in.goal_m = {40.0, 50.0};
  in.goal_tolerance_m = 2.0;
  in.title = "test";
  // The optimised trajectory of the plan in force is the reference.
  PlanPoint r;
  ASSERT_TRUE(tracked_reference_at(in.log, 1005.0, r));
  EXPECT_NEAR(r.y_m, 50.0, 1e-12);
  ASSERT_TRUE(tracked_reference_at(in.log, 1012.0, r));
  EXPECT_NEAR(r.y_m, 50.1, 1e-12);
  EXPECT_NEAR(r.x_m, 25.0 + 1.5 * 2.0, 1e-9);
  const MissionFigures f = compute_figures(in);
  EXPECT_TRUE(f.arrived);
  EXPECT_NEAR(f.mission_time_s, (38.0 - 10.0) / 1.5, 0.06);  // within 2 m of the goal
  EXPECT_EQ(f.plans, 2);
  EXPECT_EQ(f.replans, 1);
  EXPECT_EQ(f.optimised_plans, 2);
  // 0.2 m off before the replan, 0.1 m after: between the two.
  EXPECT_GT(f.metrics.tracking_rmse_m, 0.1);
  EXPECT_LT(f.metrics.tracking_rmse_m, 0.2);
  EXPECT_NEAR(f.metrics.tracking_max_m, 0.2, 1e-9);
  EXPECT_NEAR(f.metrics.mean_speed_mps, 1.5, 1e-6);
  EXPECT_NEAR(f.metrics.energy_j, 100.0 * f.mission_time_s, 6.0);
  EXPECT_NEAR(f.metrics.control_time_mean_s, 3e-4, 1e-12);
  double clearance = 1e9;  // the true obstacles along the mission, straight from the world
  for (const VesselSample& v : in.log.vessel) {
    if (v.t_s < 1000.0 || v.t_s > 1000.0 + f.mission_time_s + 1e-9) continue;
    clearance = std::min(clearance, sc.world.at(v.t_s - 1000.0).distance_to_obstacles({v.x_m, v.y_m}));
  }
  EXPECT_NEAR(f.min_clearance_m, clearance, 1e-9);
  EXPECT_NE(figures_markdown(f).find("| plans (replans) | 2 (1) |"), std::string::npos);
  const auto dir = std::filesystem::temp_directory_path() / ("tandem_report_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  draw_map(in, (dir / "map.png").string());
  draw_states(in, (dir / "states.png").string());
  EXPECT_GT(std::filesystem::file_size(dir / "map.png"), 10000u);
  EXPECT_GT(std::filesystem::file_size(dir / "states.png"), 10000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tandem::report
