#include "shared/tracking/tracker.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace tandem::tracking {
namespace {

using V = Eigen::Vector2d;

Measurement at(const V& p, std::uint32_t cluster = 0, double sigma = 0.5) {
  Measurement m;
  m.position_m = p;
  m.covariance_m2 = sigma * sigma * Eigen::Matrix2d::Identity();
  m.cluster_id = cluster;
  m.length_m = 8.0;
  m.width_m = 3.0;
  m.orientation_rad = 0.0;
  m.has_extent = true;
  m.point_count = 100;
  return m;
}

const std::vector<V> kView = {{-100, -100}, {100, -100}, {100, 100}, {-100, 100}};
const std::vector<V> kNoView;

TrackerConfig cv_config() {
  TrackerConfig c;
  c.motion.model = MotionModel::kConstantVelocity;
  return c;
}

TEST(Tracker, ATrackIsConfirmedAtThreeHitsOfFiveFramesInView) {
  MultiTargetTracker t(cv_config());
  auto r = t.update({at(V(0, 0))}, 0.0, kView);
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(r.measurements[0].outcome, UpdateResult::Outcome::kStartedTrack);
  const std::uint64_t id = t.tracks()[0].id;
  EXPECT_EQ(id, 1u);
  EXPECT_FALSE(t.tracks()[0].confirmed);
  t.update({}, 0.5, kView);  // a miss
  EXPECT_FALSE(t.tracks()[0].confirmed);
  r = t.update({at(V(0, 0))}, 1.0, kView);
  EXPECT_EQ(r.measurements[0].outcome, UpdateResult::Outcome::kAssigned);
  EXPECT_EQ(r.measurements[0].track_id, id);
  EXPECT_FALSE(t.tracks()[0].confirmed);
  t.update({at(V(0, 0))}, 1.5, kView);  // third hit in four frames
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_TRUE(t.tracks()[0].confirmed);
  EXPECT_EQ(t.tracks()[0].id, id);
  EXPECT_EQ(t.tracks()[0].hits, 3);
  EXPECT_EQ(t.tracks_confirmed(), 1u);
  EXPECT_NEAR(t.tracks()[0].age_s, 1.5, 1e-12);
  EXPECT_TRUE(t.tracks()[0].seen_by(Source::kUavCamera));
  EXPECT_FALSE(t.tracks()[0].seen_by(Source::kUsvRange));
}

TEST(Tracker, ATentativeTrackThatCanNoLongerReachThreeOfFiveIsDropped) {
  TrackerConfig c = cv_config();
  c.delete_existence = 0.0;  // the M of N rule alone
  MultiTargetTracker t(c);
  t.update({at(V(0, 0))}, 0.0, kView);
  t.update({}, 0.5, kView);
  t.update({}, 1.0, kView);
  ASSERT_EQ(t.tracks().size(), 1u);  // 1 hit, 2 misses: 3 of 5 still possible
  t.update({}, 1.5, kView);
  EXPECT_TRUE(t.tracks().empty());
  EXPECT_EQ(t.tracks_deleted(), 1u);
  // The next track gets a new id: ids are never reused.
  t.update({at(V(0, 0))}, 2.0, kView);
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].id, 2u);
}

TEST(Tracker, TwoMissesInViewEndATentativeTracksExistence) {
  MultiTargetTracker t(cv_config());
  t.update({at(V(0, 0))}, 0.0, kView);
  EXPECT_DOUBLE_EQ(t.tracks()[0].existence, 0.5);
  t.update({}, 0.5, kView);
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_NEAR(t.tracks()[0].existence, 0.1, 1e-3);  // 0.5 * 0.1 / (0.5 * 0.1 + 0.5 * 0.9)
  t.update({}, 1.0, kView);                         // 0.012 < 0.05
  EXPECT_TRUE(t.tracks().empty());
}

// A track of a target at (0, 0) after `frames` hits at 2 Hz (confirmed from 3).
void feed_static(MultiTargetTracker& t, int frames) {
  for (int k = 0; k < frames; ++k) t.update({at(V(0, 0))}, 0.5 * k, kView);
}

TEST(Tracker, OutsideTheObservedRegionATrackCoastsWithGrowingCovarianceAndIsNotPenalised) {
  MultiTargetTracker t(cv_config());
  feed_static(t, 10);
  ASSERT_TRUE(t.tracks()[0].confirmed);
  const double r0 = t.tracks()[0].existence;
  double last_trace = t.tracks()[0].covariance.trace();
  const std::vector<V> elsewhere = {{50, 50}, {90, 50}, {90, 90}, {50, 90}};
  for (int k = 0; k < 60; ++k) {  // 30 s seeing only elsewhere
    const UpdateResult r = t.update({}, 5.0 + 0.5 * k, elsewhere);
    ASSERT_EQ(t.tracks().size(), 1u) << k;
    EXPECT_EQ(r.missed, 0u);
    EXPECT_EQ(r.coasted, 1u);
    EXPECT_EQ(t.tracks()[0].misses_in_a_row, 0);
    EXPECT_GT(t.tracks()[0].covariance.trace(), last_trace);
    last_trace = t.tracks()[0].covariance.trace();
  }
  // Only the slow survival decay: exp(-30 s / 600 s).
  EXPECT_NEAR(t.tracks()[0].existence, r0 * std::exp(-30.0 / 600.0), 1e-9);
  EXPECT_NEAR(t.tracks()[0].time_since_update_s, 30.0, 1e-9);
  // No region at all (unknown) coasts likewise.
  t.update({}, 35.0, kNoView);
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].misses_in_a_row, 0);
  // Until its position is too uncertain to be of use: lost.
  double time = 35.0;
  while (!t.tracks().empty() && time < 200.0) t.update({}, time += 1.0, kNoView);
  EXPECT_TRUE(t.tracks().empty());
  EXPECT_GT(time, 45.0);
  EXPECT_LT(time, 120.0);
}

TEST(Tracker, InsideTheRegionAMissedTrackLosesExistenceAndIsDeleted) {
  MultiTargetTracker t(cv_config());
  feed_static(t, 10);
  double last = t.tracks()[0].existence;
  int frames = 0;
  for (int k = 0; k < 10 && !t.tracks().empty(); ++k) {
    const UpdateResult r = t.update({}, 5.0 + 0.5 * k, kView);
    ++frames;
    if (!t.tracks().empty()) {
      EXPECT_EQ(r.missed, 1u);
      EXPECT_LT(t.tracks()[0].existence, last);
      last = t.tracks()[0].existence;
    }
  }
  EXPECT_TRUE(t.tracks().empty());
  EXPECT_LE(frames, t.config().max_misses_in_view);
}

TEST(Tracker, AMissAtTheRegionsEdgeIsNotCounted) {
  MultiTargetTracker t(cv_config());
  feed_static(t, 10);
  // The track at (0, 0) lies 0.5 m inside this region's edge: within the margin.
  const std::vector<V> edge = {{-0.5, -50}, {50, -50}, {50, 50}, {-0.5, 50}};
  const UpdateResult r = t.update({}, 5.0, edge);
  EXPECT_EQ(r.missed, 0u);
  EXPECT_EQ(r.coasted, 1u);
}

TEST(Tracker, AMeasurementImplyingAnImpossibleSpeedIsRefusedEvenInsideAWideGate) {
  TrackerConfig c = cv_config();
  c.gate_chi2 = 1e9;                     // every pair in the gate,
  c.new_object_density_per_m2 = 1e-300;  // and as likely as a new object: only the speed check decides
  MultiTargetTracker t(c);
  feed_static(t, 10);
  const std::uint64_t id = t.tracks()[0].id;
  // 60 m in 1 s: 60 m/s.
  const UpdateResult r = t.update({at(V(60, 0))}, 5.5, kView);
  EXPECT_EQ(r.measurements[0].outcome, UpdateResult::Outcome::kStartedTrack);
  EXPECT_NE(r.measurements[0].track_id, id);
  EXPECT_EQ(t.rejections().counts().at("implied_speed"), 1u);
  // 5 m in 1 s is a speed a vessel has: taken.
  MultiTargetTracker u(c);
  feed_static(u, 10);
  const UpdateResult r2 = u.update({at(V(5, 0))}, 5.5, kView);
  EXPECT_EQ(r2.measurements[0].outcome, UpdateResult::Outcome::kAssigned);
  EXPECT_EQ(u.rejections().total(), 0u);
}

TEST(Tracker, ATrackCoastedForLongTakesItsObjectBackButNoNewObjectFarFromIt) {
  // A track lost from view for 40 s: its position sigma is about 35 m, so a
  // measurement 90 m away is inside its chi-square gate; a new object there
  // is likelier than the track, and it starts a track of its own.
  for (const bool far : {true, false}) {
    MultiTargetTracker t(cv_config());
    feed_static(t, 10);
    const std::uint64_t id = t.tracks().at(0).id;
    for (int k = 1; k <= 40; ++k) t.update({}, 4.5 + k, kNoView);
    const double sigma = std::sqrt(t.tracks().at(0).covariance.topLeftCorner<2, 2>().eigenvalues().real().maxCoeff());
    ASSERT_GT(sigma, 25.0);
    const V z = far ? V(90, 0) : V(5, 0);
    ASSERT_LT((z - t.tracks().at(0).position_m).squaredNorm() / (sigma * sigma), t.config().gate_chi2);
    const UpdateResult r = t.update({at(z)}, 45.5, kView);
    if (far) {
      EXPECT_EQ(r.measurements[0].outcome, UpdateResult::Outcome::kStartedTrack);
      EXPECT_NE(r.measurements[0].track_id, id);
    } else {
      EXPECT_EQ(r.measurements[0].outcome, UpdateResult::Outcome::kAssigned);
      EXPECT_EQ(r.measurements[0].track_id, id);
    }
  }
}

TEST(Tracker, BadInputIsRefusedAndCounted) {
  MultiTargetTracker t(cv_config());
  feed_static(t, 4);
  const std::size_t n = t.tracks().size();
  EXPECT_TRUE(t.update({at(V(0, 0))}, std::numeric_limits<double>::quiet_NaN(), kView).refused);
  EXPECT_TRUE(t.update({at(V(0, 0))}, 0.5, kView).refused);  // before the last update (1.5 s)
  Measurement nan = at(V(std::numeric_limits<double>::quiet_NaN(), 0));
  Measurement not_pd = at(V(1, 1));
  not_pd.covariance_m2 << 1.0, 2.0, 2.0, 1.0;  // indefinite
  const UpdateResult r = t.update({nan, not_pd, at(V(0, 0))}, 2.0, {{0, 0}, {std::nan(""), 1}, {1, 1}});
  EXPECT_FALSE(r.refused);
  EXPECT_EQ(r.measurements[0].outcome, UpdateResult::Outcome::kRefused);
  EXPECT_EQ(r.measurements[1].outcome, UpdateResult::Outcome::kRefused);
  EXPECT_EQ(r.measurements[2].outcome, UpdateResult::Outcome::kAssigned);
  EXPECT_EQ(t.tracks().size(), n);
  const auto counts = t.rejections().counts();
  EXPECT_EQ(counts.at("non_finite_time"), 1u);
  EXPECT_EQ(counts.at("out_of_order_time"), 1u);
  EXPECT_EQ(counts.at("bad_measurement"), 2u);
  EXPECT_EQ(counts.at("non_finite_region"), 1u);
  EXPECT_EQ(t.rejections().total(), 5u);
  // The same time again is fine (a second sensor's frame at the same stamp).
  EXPECT_FALSE(t.update({}, 2.0, kNoView).refused);
}

TEST(Tracker, GlobalNearestNeighbourTakesTheBestJointAssignment) {
  // Two confirmed tracks 3 m apart (measurement noise 1 m).
  MultiTargetTracker t(cv_config());
  for (int k = 0; k < 10; ++k) t.update({at(V(0, 0), 1, 1.0), at(V(3, 0), 2, 1.0)}, 0.5 * k, kView);
  ASSERT_EQ(t.confirmed_tracks().size(), 2u);
  const std::uint64_t a = t.tracks()[0].id, b = t.tracks()[1].id;
  ASSERT_NEAR(t.tracks()[0].position_m.x(), 0.0, 1e-6);
  ASSERT_NEAR(t.tracks()[1].position_m.x(), 3.0, 1e-6);
  // m1 at 1.4 m is a's nearest (1.4 against 1.6 from b), m2 at -1.6 m in a's
  // gate only (4.6 m from b). Taking a's nearest first would leave b without
  // one; jointly a <- m2 and b <- m1.
  const UpdateResult r = t.update({at(V(1.4, 0), 11, 1.0), at(V(-1.6, 0), 12, 1.0)}, 5.0, kView);
  EXPECT_EQ(r.measurements[0].track_id, b);
  EXPECT_EQ(r.measurements[1].track_id, a);
  EXPECT_EQ(r.assigned, 2u);
  EXPECT_EQ(r.started, 0u);
}

TEST(Tracker, AFragmentBesideAConfirmedTrackStartsNoTrack) {
  MultiTargetTracker t(cv_config());
  feed_static(t, 10);
  // The vessel split into two clusters, 0.6 m either side of the track.
  const UpdateResult r = t.update({at(V(0.6, 0), 1), at(V(-0.6, 0), 2)}, 5.0, kView);
  EXPECT_EQ(r.assigned, 1u);
  EXPECT_EQ(r.fragments, 1u);
  EXPECT_EQ(r.started, 0u);
  EXPECT_EQ(t.tracks().size(), 1u);
}

TEST(Tracker, MovingWithHysteresisAndTheClusterIdsOfMovingTracks) {
  MultiTargetTracker t(cv_config());
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.3);
  const auto jitter = [&]() { return V(noise(rng), noise(rng)); };
  // A vessel at 1.5 m/s along x for 20 s, then stopped; a block at (0, 30).
  bool was_moving = false, stopped_static = false, block_ever_moving = false;
  std::uint64_t vessel = 0, block = 0;
  for (int k = 0; k <= 120; ++k) {
    const double time = 0.5 * k;
    const V vessel_at(1.5 * std::min(time, 20.0), 0.0);
    const std::vector<Measurement> m = {at(vessel_at + jitter(), 4), at(V(0, 30) + jitter(), 9)};
    const UpdateResult r = t.update(m, time, kView);
    if (k == 0) {
      vessel = r.measurements[0].track_id;
      block = r.measurements[1].track_id;
    }
    ASSERT_EQ(r.measurements[0].track_id, vessel) << time;
    ASSERT_EQ(r.measurements[1].track_id, block) << time;
    const std::vector<std::uint32_t> ids = t.moving_cluster_ids(m, r);
    for (const Track& k2 : t.tracks()) {
      if (k2.id == block && k2.moving) block_ever_moving = true;
      if (k2.id != vessel) continue;
      if (time > 5.0 && time < 20.0) {
        EXPECT_TRUE(k2.moving) << time;
        EXPECT_EQ(ids, (std::vector<std::uint32_t>{4})) << time;
        EXPECT_NEAR(k2.heading_rad, 0.0, 0.15) << time;  // from the velocity
      }
      was_moving = was_moving || k2.moving;
      if (time > 30.0) {
        EXPECT_FALSE(k2.moving) << time;  // stopped: static again
        EXPECT_TRUE(ids.empty()) << time;
        stopped_static = true;
      }
    }
  }
  EXPECT_TRUE(was_moving);
  EXPECT_TRUE(stopped_static);
  EXPECT_FALSE(block_ever_moving);
}

TEST(Tracker, AVesselSlowingBetweenTheOffAndOnSpeedsStaysMoving) {
  MultiTargetTracker t(cv_config());
  // 1.5 m/s for 15 s, then 0.33 m/s: below the on speed (0.4), above the off speed (0.25).
  double x = 0.0;
  for (int k = 0; k <= 120; ++k) {
    const double time = 0.5 * k;
    t.update({at(V(x, 0))}, time, kView);
    x += 0.5 * (time < 15.0 ? 1.5 : 0.33);
    if (time == 14.5) {
      ASSERT_TRUE(t.tracks().at(0).moving);
    }
    if (time > 40.0) {
      EXPECT_NEAR(t.tracks().at(0).speed_mps(), 0.33, 0.03) << time;
      EXPECT_TRUE(t.tracks().at(0).moving) << time;
    }
  }
  // Slower than the off speed: static.
  for (int k = 121; k <= 200; ++k) {
    t.update({at(V(x, 0))}, 0.5 * k, kView);
    x += 0.5 * 0.1;
  }
  EXPECT_FALSE(t.tracks().at(0).moving);
}

// A block's cluster whose outline changes (merged with what lay beside it,
// then parted; the network's mask as the view changes) moves its centroid
// by up to half the change of its extent, and the block is not moving; a
// vessel that grows into view as it enters (its outline changing as much)
// travels further than that, and is.
TEST(Tracker, ACentroidMovedByAChangingOutlineIsNoTravel) {
  MultiTargetTracker t(cv_config());
  bool ever_moving = false;
  for (int k = 0; k <= 60; ++k) {
    const double time = 0.25 * k;
    const double f = std::min(time / 4.0, 1.0);  // the outline shrinks from one corner over 4 s
    Measurement m = at(V(37.5 + 2.5 * f, 47.6 + 3.75 * f));
    m.length_m = 15.0 - 5.0 * f;
    m.width_m = 13.0 - 7.5 * f;
    t.update({m}, time, kView);
    ASSERT_EQ(t.tracks().size(), 1u);
    ever_moving = ever_moving || t.tracks()[0].moving;
  }
  EXPECT_TRUE(t.tracks()[0].confirmed);
  EXPECT_FALSE(ever_moving);

  MultiTargetTracker u(cv_config());
  double flagged_at = -1.0;
  for (int k = 0; k <= 60; ++k) {
    const double time = 0.25 * k;
    const double length = std::min(2.0 + 2.0 * time, 10.0);  // 2 m/s into view, then whole
    Measurement m = at(V(2.0 * time - 0.5 * length, 0.0));
    m.length_m = length;
    m.width_m = std::min(1.0 + time, 4.0);
    u.update({m}, time, kView);
    if (flagged_at < 0.0 && u.tracks().at(0).moving) flagged_at = time;
  }
  EXPECT_GT(flagged_at, 0.0) << "the entering vessel never moved";
  EXPECT_LT(flagged_at, 8.0);
}

// A track seen for 1 s, coasted out of view for 4 s, then given clusters on
// its predicted line again: the line through both runs is no evidence (the
// wide gate of the coast may have joined two objects); it takes 2 s of the
// newest run without a gap.
TEST(Tracker, ATrackJoiningClustersSecondsApartIsNoTravel) {
  MultiTargetTracker t(cv_config());
  const auto along = [](double time) { return V(0.0, -3.0 * time); };
  for (double time : {0.0, 0.5, 1.0}) t.update({at(along(time))}, time, kView);
  ASSERT_TRUE(t.tracks().at(0).confirmed);
  for (double time = 1.5; time < 5.0; time += 0.5) t.update({}, time, kNoView);
  double flagged_s = -1.0;
  for (double time = 5.0; time <= 9.0 && flagged_s < 0.0; time += 0.5) {
    t.update({at(along(time))}, time, kView);
    ASSERT_EQ(t.tracks().size(), 1u);
    if (t.tracks()[0].moving) flagged_s = time;
  }
  EXPECT_GE(flagged_s, 7.0) << "moving before 2 s of the newest run";
}

TEST(Tracker, TheExtentIsSmoothedAndGivesAStaticTracksHeading) {
  MultiTargetTracker t(cv_config());
  for (int k = 0; k < 20; ++k) {
    Measurement m = at(V(0, 0));
    m.length_m = k % 2 == 0 ? 9.0 : 11.0;
    m.width_m = 3.0;
    m.orientation_rad = k % 2 == 0 ? 0.75 : 0.85;
    t.update({m}, 0.5 * k, kView);
  }
  const Track& k = t.tracks().at(0);
  EXPECT_FALSE(k.moving);
  EXPECT_NEAR(k.length_m, 10.0, 0.4);
  EXPECT_NEAR(k.width_m, 3.0, 1e-9);
  EXPECT_NEAR(k.orientation_rad, 0.8, 0.03);
  EXPECT_NEAR(k.heading_rad, 0.8, 0.03);
  // A truncated cluster does not shrink it.
  Measurement cut = at(V(0, 0));
  cut.length_m = 2.0;
  cut.truncated = true;
  t.update({cut}, 10.0, kView);
  EXPECT_NEAR(t.tracks().at(0).length_m, k.length_m, 1e-9);
}

TEST(Tracker, PredictedTracksMoveAlongTheirVelocityWithoutChangingTheTracker) {
  MultiTargetTracker t(cv_config());
  for (int k = 0; k < 20; ++k) t.update({at(V(2.0 * 0.5 * k, 0))}, 0.5 * k, kView);
  const Track now = t.tracks().at(0);
  const std::vector<Track> later = t.predicted(now.last_update_s + 5.0);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_NEAR(later[0].position_m.x(), now.position_m.x() + 5.0 * now.velocity_mps.x(), 1e-6);
  EXPECT_GT(later[0].covariance.trace(), now.covariance.trace());
  EXPECT_EQ(t.tracks().at(0).position_m, now.position_m);
}

}  // namespace
}  // namespace tandem::tracking

namespace tandem::tracking {
namespace {

// A vessel overtaken slowly (0.85 m/s, a whole cluster every 0.5 s with the
// clouds' 1 m centroid noise) is flagged moving within a few seconds.
TEST(Tracker, ASlowVesselIsFlaggedMovingSoon) {
  MultiTargetTracker t(TrackerConfig{});
  double flagged_s = -1.0;
  for (int k = 0; k <= 40 && flagged_s < 0.0; ++k) {
    const double time = 0.5 * k;
    t.update({at(V(0.85 * time, 0.0), 1, 1.0)}, time, kView);
    if (t.tracks().at(0).moving) flagged_s = time;
  }
  const Track& k = t.tracks().at(0);
  std::printf("flagged moving at %.1f s; speed %.2f, sigma %.3f\n", flagged_s, k.speed_mps(),
              std::sqrt(k.covariance.bottomRightCorner<2, 2>().trace() / 2));
  EXPECT_GE(flagged_s, 0.0);
  EXPECT_LE(flagged_s, 6.0);
}

}  // namespace
}  // namespace tandem::tracking
