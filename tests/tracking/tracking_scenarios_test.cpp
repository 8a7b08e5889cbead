// The tracker on the simulator's own world: oracle clouds under a camera
// footprint that moves as the UAV's does over a USV sailing its route
// (tracking_harness.hpp), at 2 Hz.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "tests/tracking/tracking_harness.hpp"

namespace tandem::tracking {
namespace {

namespace th = harness;

// What a run did per truth: the track ids GOSPA gave it, whether one of
// them was moving, and the frames' times.
struct Observed {
  std::map<std::uint64_t, std::set<std::uint64_t>> track_ids;             // by truth id
  std::map<std::uint64_t, std::vector<std::pair<double, bool>>> moving;   // by truth id: (t, its track moving)
  std::map<std::uint64_t, std::set<std::uint32_t>> moving_clusters_seen;  // cluster id -> times it was excluded
  std::set<std::uint32_t> moving_clusters;
  std::function<void(const th::Frame&)> extra;

  std::function<void(const th::Frame&)> callback() {
    return [this](const th::Frame& f) {
      if (extra) extra(f);
      if (!f.camera) return;
      const auto est = th::estimates_in_view(*f.tracker, f.region, f.result);
      std::vector<Eigen::Vector2d> x, y;
      for (const auto& o : f.truth) x.push_back(o.position_m);
      for (const auto& e : est) y.push_back(e.position_m);
      for (const auto& [i, j] : gospa(x, y).pairs) {
        const std::uint64_t truth = f.truth[static_cast<std::size_t>(i)].id;
        const std::uint64_t id = est[static_cast<std::size_t>(j)].track_id;
        track_ids[truth].insert(id);
        moving[truth].emplace_back(f.t_s, th::find_track(*f.tracker, id)->moving);
      }
      for (const std::uint32_t c : f.tracker->moving_cluster_ids(f.measurements, f.result)) moving_clusters.insert(c);
    };
  }
  bool ever_moving(std::uint64_t truth) const {
    const auto it = moving.find(truth);
    if (it == moving.end()) return false;
    return std::any_of(it->second.begin(), it->second.end(), [](const auto& e) { return e.second; });
  }
};

TrackerConfig defaults() { return TrackerConfig{}; }

TEST(TrackingScenarios, CrossingVesselsAreConfirmedWithinAFewFramesAndKeepTheirIds) {
  const th::Scene scene = th::crossing_vessels();
  Observed o;
  const th::RunSummary r = th::run(scene, th::RunOptions{}, defaults(), MeasurementConfig{}, o.callback());
  const TrackScores& s = r.scores;
  ASSERT_EQ(s.confirmations.size(), 4u);  // the ferry, the fishing boat, the tug and the beacon were seen
  EXPECT_EQ(s.truths_never_confirmed, 0u);
  // Confirmed at the third hit: 1 s after the first sight at 2 Hz; at most one frame more.
  EXPECT_LE(s.max_confirmation_delay_s, 1.5);
  EXPECT_EQ(s.identity_switches, 0u);
  EXPECT_EQ(s.false_tracks, 0u);
  EXPECT_LT(s.mean_gospa_m, 0.8);
  EXPECT_LT(s.position_rmse_m, 1.3);
  EXPECT_LT(s.velocity_rmse_mps, 0.9);
  for (std::uint64_t truth = 0; truth < 4; ++truth) EXPECT_EQ(o.track_ids[truth].size(), 1u) << truth;
  // The vessels become moving; the beacon (obstacle 3) never does.
  for (std::uint64_t vessel = 0; vessel < 3; ++vessel) {
    EXPECT_TRUE(o.ever_moving(vessel)) << scene.world.obstacles[vessel].name;
    EXPECT_TRUE(o.moving_clusters.count(static_cast<std::uint32_t>(vessel))) << vessel;
  }
  EXPECT_EQ(scene.world.obstacles[3].name, "beacon");
  EXPECT_FALSE(o.ever_moving(3));
  EXPECT_EQ(o.moving_clusters.count(3u), 0u);
  EXPECT_EQ(s.static_truths_flagged_moving, 0u);
  EXPECT_EQ(s.moving_truths_never_flagged, 0u);
  // The ferry is seen a sliver at a time as it enters the view, and is
  // moving only once it has been seen whole for 3 s and travelled (10 s).
  EXPECT_LE(s.max_moving_delay_s, 11.0);
  EXPECT_EQ(r.tracks_started, 4u);
}

TEST(TrackingScenarios, ThroughADropoutTracksCoastWithGrowingCovarianceAndKeepTheirIds) {
  for (const th::Scene& scene : {th::escort(), th::crossing_vessels()}) {
    SCOPED_TRACE(scene.name);
    Observed o;
    const std::uint32_t vessel = 0;  // the escort; the ferry
    std::uint64_t before = 0, after = 0;
    std::vector<double> traces;
    double last_before_s = -1.0;
    o.extra = [&](const th::Frame& f) {
      for (std::size_t j = 0; j < f.measurements.size(); ++j) {
        if (f.measurements[j].cluster_id != vessel) continue;
        const std::uint64_t id = f.result.measurements[j].track_id;
        if (f.t_s < scene.dropout_from_s) {
          before = id;
          last_before_s = f.t_s;
          // While no cloud comes, the track's prediction loosens.
          traces.clear();
          for (double t = f.t_s + 1.0; t < scene.dropout_to_s; t += 1.0) {
            for (const Track& k : f.tracker->predicted(t)) {
              if (k.id == id) traces.push_back(k.covariance.topLeftCorner<2, 2>().trace());
            }
          }
        } else if (after == 0) {
          after = id;
          // Coasted, not penalised: the track was not missed in the dark.
          const Track* k = th::find_track(*f.tracker, id);
          ASSERT_NE(k, nullptr);
          EXPECT_TRUE(k->confirmed);
          EXPECT_EQ(f.result.measurements[j].outcome, UpdateResult::Outcome::kAssigned);
        }
      }
    };
    th::RunOptions options;
    options.dropout = true;
    const th::RunSummary r = th::run(scene, options, defaults(), MeasurementConfig{}, o.callback());
    ASSERT_GT(last_before_s, scene.dropout_from_s - 1.0);
    ASSERT_GE(traces.size(), 8u);
    for (std::size_t i = 1; i < traces.size(); ++i) EXPECT_GT(traces[i], traces[i - 1]);
    EXPECT_GT(traces.back(), 3.0 * traces.front());
    EXPECT_NE(before, 0u);
    EXPECT_EQ(after, before);
    EXPECT_EQ(r.scores.identity_switches, 0u);
    EXPECT_EQ(o.track_ids[vessel].size(), 1u);
  }
}

TEST(TrackingScenarios, TwoVesselsPassingCloseKeepTheirIds) {
  for (const bool dropout : {false, true}) {  // with the dropout they meet unseen
    SCOPED_TRACE(dropout ? "meeting during a dropout" : "meeting in view");
    Observed o;
    th::RunOptions options;
    options.dropout = dropout;
    const th::RunSummary r = th::run(th::passing(), options, defaults(), MeasurementConfig{}, o.callback());
    ASSERT_EQ(o.track_ids[0].size(), 1u);
    ASSERT_EQ(o.track_ids[1].size(), 1u);
    EXPECT_NE(*o.track_ids[0].begin(), *o.track_ids[1].begin());
    EXPECT_EQ(r.scores.identity_switches, 0u);
    EXPECT_EQ(r.scores.truths_never_confirmed, 0u);
    EXPECT_EQ(r.tracks_started, 2u);
    EXPECT_TRUE(o.ever_moving(0));
    EXPECT_TRUE(o.ever_moving(1));
  }
}

TEST(TrackingScenarios, ATurningVesselKeepsOneTrackAndTheImmFollowsItBetter) {
  TrackerConfig cv = defaults();
  cv.motion.model = MotionModel::kConstantVelocity;
  TrackerConfig imm = defaults();
  imm.motion.model = MotionModel::kImm;
  Observed o;
  const th::RunSummary r_imm = th::run(th::turning(), th::RunOptions{}, imm, MeasurementConfig{}, o.callback());
  const th::RunSummary r_cv = th::run(th::turning(), th::RunOptions{}, cv);
  EXPECT_EQ(o.track_ids[0].size(), 1u);
  EXPECT_EQ(r_imm.scores.identity_switches, 0u);
  EXPECT_EQ(r_cv.scores.identity_switches, 0u);
  EXPECT_LT(r_imm.scores.position_rmse_m, 0.4);
  EXPECT_LT(r_imm.scores.position_rmse_m, 0.8 * r_cv.scores.position_rmse_m);
  EXPECT_LT(r_imm.scores.velocity_rmse_mps, 0.8 * r_cv.scores.velocity_rmse_mps);
  // Moving from soon after its first sight to the end; the buoy never.
  std::size_t moving = 0;
  for (const auto& [t, m] : o.moving[0]) moving += m ? 1 : 0;
  EXPECT_GT(moving, o.moving[0].size() * 9 / 10);
  EXPECT_FALSE(o.ever_moving(1));
}

TEST(TrackingScenarios, AStoppingVesselTurnsStaticAndMooredBoatsAndBlocksNeverMove) {
  Observed o;
  const th::Scene scene = th::stopping();
  th::run(scene, th::RunOptions{}, defaults(), MeasurementConfig{}, o.callback());
  EXPECT_EQ(o.track_ids[0].size(), 1u);
  const double stop_s = 25.0 / 1.5;
  bool moving_while_sailing = false;
  for (const auto& [t, m] : o.moving[0]) {
    if (t > 5.0 && t < stop_s) moving_while_sailing = moving_while_sailing || m;
    if (t > stop_s + 6.0) {
      EXPECT_FALSE(m) << "t = " << t;
    }
  }
  EXPECT_TRUE(moving_while_sailing);
  ASSERT_FALSE(o.moving[1].empty());  // the moored boat was seen
  ASSERT_FALSE(o.moving[2].empty());  // and the block
  EXPECT_FALSE(o.ever_moving(1));
  EXPECT_FALSE(o.ever_moving(2));
}

TEST(TrackingScenarios, RangeScansAloneTrackAVesselCrossingTheBow) {
  th::Scene scene;
  scene.name = "scan_crossing";
  scene.world = th::open_water(100.0, 100.0);
  scene.world.obstacles = {th::boat("crosser", 8.0, 3.0, {{45.0, 25.0}, {45.0, 80.0}}, 1.5, false)};
  scene.carrier.start_m = Eigen::Vector2d(20.0, 50.0);
  scene.carrier.goal_m = Eigen::Vector2d(25.0, 50.0);
  scene.carrier.speed_mps = 0.2;
  scene.duration_s = 30.0;
  th::RunOptions options;
  options.camera = false;
  options.scans = true;
  std::size_t near = 0, scans_with_vessel = 0;
  std::set<std::uint64_t> ids;
  const th::RunSummary r = th::run(scene, options, defaults(), MeasurementConfig{}, [&](const th::Frame& f) {
    if (f.measurements.empty() || f.t_s < 3.0) return;
    ++scans_with_vessel;
    const Eigen::Vector2d truth = th::centroid(f.snapshot->prisms().at(0).vertices_m);
    for (const Track& k : f.tracker->tracks()) {
      if (!k.confirmed) continue;
      ids.insert(k.id);
      EXPECT_TRUE(k.seen_by(Source::kUsvRange));
      // The scan sees the near side: about half a width short of the centroid.
      if ((k.position_m - truth).norm() < 3.0) ++near;
    }
  });
  EXPECT_EQ(r.camera_frames, 0u);
  ASSERT_GT(scans_with_vessel, 100u);
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_GT(near, scans_with_vessel * 9 / 10);
}

}  // namespace
}  // namespace tandem::tracking
