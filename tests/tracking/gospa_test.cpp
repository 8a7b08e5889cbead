#include "shared/tracking/gospa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

namespace tandem::tracking {
namespace {

using V = Eigen::Vector2d;

TEST(Gospa, EmptySetsAreZeroApart) {
  const GospaResult g = gospa({}, {});
  EXPECT_EQ(g.distance, 0.0);
  EXPECT_EQ(g.assigned + g.missed_count + g.false_count, 0u);
}

TEST(Gospa, OneMissedObjectCostsHalfTheCutOffToThePowerP) {
  const GospaResult g = gospa({V(1, 2)}, {}, 5.0, 2.0);
  EXPECT_DOUBLE_EQ(g.missed, 12.5);  // 5^2 / 2
  EXPECT_DOUBLE_EQ(g.false_part, 0.0);
  EXPECT_DOUBLE_EQ(g.localisation, 0.0);
  EXPECT_NEAR(g.distance, std::sqrt(12.5), 1e-12);
  EXPECT_EQ(g.missed_count, 1u);
}

TEST(Gospa, OneFalseEstimateCostsTheSame) {
  const GospaResult g = gospa({}, {V(1, 2)}, 5.0, 2.0);
  EXPECT_DOUBLE_EQ(g.false_part, 12.5);
  EXPECT_DOUBLE_EQ(g.missed, 0.0);
  EXPECT_NEAR(g.distance, std::sqrt(12.5), 1e-12);
  EXPECT_EQ(g.false_count, 1u);
}

TEST(Gospa, OneMatchedPairIsItsDistance) {
  const GospaResult g = gospa({V(0, 0)}, {V(3, 4)}, 10.0, 2.0);
  EXPECT_NEAR(g.distance, 5.0, 1e-12);
  EXPECT_NEAR(g.localisation, 25.0, 1e-12);
  EXPECT_EQ(g.assigned, 1u);
  ASSERT_EQ(g.pairs.size(), 1u);
  EXPECT_EQ(g.pairs[0], std::make_pair(0, 0));
}

TEST(Gospa, APairBeyondTheCutOffIsOneMissAndOneFalse) {
  const GospaResult g = gospa({V(0, 0)}, {V(6, 0)}, 5.0, 2.0);
  EXPECT_EQ(g.assigned, 0u);
  EXPECT_EQ(g.missed_count, 1u);
  EXPECT_EQ(g.false_count, 1u);
  EXPECT_NEAR(g.distance, 5.0, 1e-12);  // sqrt(12.5 + 12.5)
  EXPECT_TRUE(g.pairs.empty());
}

TEST(Gospa, MixedCaseByHand) {
  // (0,0)-(1,0) matched at 1; (10,0) missed; (20,0) false (10 m from (10,0), beyond c).
  const GospaResult g = gospa({V(0, 0), V(10, 0)}, {V(20, 0), V(1, 0)}, 5.0, 2.0);
  EXPECT_NEAR(g.localisation, 1.0, 1e-12);
  EXPECT_NEAR(g.missed, 12.5, 1e-12);
  EXPECT_NEAR(g.false_part, 12.5, 1e-12);
  EXPECT_NEAR(g.distance, std::sqrt(26.0), 1e-12);
  // p = 1: the parts are distances, the cut-off's half c / 2.
  const GospaResult g1 = gospa({V(0, 0), V(10, 0)}, {V(20, 0), V(1, 0)}, 5.0, 1.0);
  EXPECT_NEAR(g1.distance, 1.0 + 2.5 + 2.5, 1e-12);
}

// The definition, by enumerating every partial assignment.
double gospa_by_enumeration(const std::vector<V>& x, const std::vector<V>& y, double c, double p) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<bool> used(y.size(), false);
  std::function<void(std::size_t, double, int)> go = [&](std::size_t i, double sum, int assigned) {
    if (i == x.size()) {
      const double total = sum + 0.5 * std::pow(c, p) *
                                     static_cast<double>(x.size() + y.size() - 2 * static_cast<std::size_t>(assigned));
      best = std::min(best, total);
      return;
    }
    go(i + 1, sum, assigned);  // x_i unassigned
    for (std::size_t j = 0; j < y.size(); ++j) {
      const double d = (x[i] - y[j]).norm();
      if (used[j] || d >= c) continue;
      used[j] = true;
      go(i + 1, sum + std::pow(d, p), assigned + 1);
      used[j] = false;
    }
  };
  go(0, 0.0, 0);
  return std::pow(best, 1.0 / p);
}

TEST(Gospa, AgreesWithTheDefinitionOnRandomSets) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 12.0);
  std::uniform_int_distribution<int> n(0, 5);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<V> x(static_cast<std::size_t>(n(rng))), y(static_cast<std::size_t>(n(rng)));
    for (auto& v : x) v = V(u(rng), u(rng));
    for (auto& v : y) v = V(u(rng), u(rng));
    const double p = trial % 2 == 0 ? 2.0 : 1.0;
    const GospaResult g = gospa(x, y, 5.0, p);
    EXPECT_NEAR(g.distance, gospa_by_enumeration(x, y, 5.0, p), 1e-9) << "trial " << trial;
    EXPECT_NEAR(std::pow(g.distance, p), g.localisation + g.missed + g.false_part, 1e-9);
  }
}

TEST(Gospa, RefusesACutOffOrOrderOutOfRange) {
  EXPECT_THROW(gospa({}, {}, 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(gospa({}, {}, 5.0, 0.5), std::invalid_argument);
  EXPECT_THROW(TrackScorer(5.0, 0.0), std::invalid_argument);
}

TEST(TrackScorer, CountsSwitchesErrorsConfirmationAndFalseTracks) {
  TrackScorer s(5.0, 2.0);
  const TruthObject a{1, V(0, 0), V(1, 0), false};
  const TruthObject b{2, V(50, 0), V(0, 0), false};
  // t = 0: a seen, no track; b not yet known.
  s.add_frame(0.0, {a}, {});
  // t = 1: track 10 on a (1 m off, velocity 0.5 m/s off); track 99 far from everything.
  s.add_frame(1.0, {a}, {{10, V(1, 0), V(1.5, 0), false}, {99, V(200, 0), V(0, 0), false}});
  // t = 2: a lost by its track (no estimate): no switch yet; b appears with track 20.
  s.add_frame(2.0, {a, b}, {{20, V(50, 0), V(0, 0), false}});
  // t = 3: a's track is now 11: one identity switch; b keeps 20.
  s.add_frame(3.0, {a, b}, {{11, V(0, 0), V(1, 0), false}, {20, V(50, 0), V(0, 0), false}});
  // t = 4: back to 11 on a (no switch), b still 20.
  s.add_frame(4.0, {a, b}, {{11, V(0, 0), V(1, 0), false}, {20, V(50, 0), V(0, 0), false}});
  const TrackScores r = s.scores();
  EXPECT_EQ(r.frames, 5u);
  EXPECT_DOUBLE_EQ(r.duration_s, 4.0);
  EXPECT_EQ(r.identity_switches, 1u);
  EXPECT_EQ(r.matched_pairs, 6u);
  // Position errors: 1 m once, 0 otherwise; velocity: 0.5 m/s once.
  EXPECT_NEAR(r.position_rmse_m, std::sqrt(1.0 / 6.0), 1e-12);
  EXPECT_NEAR(r.velocity_rmse_mps, std::sqrt(0.25 / 6.0), 1e-12);
  ASSERT_EQ(r.confirmations.size(), 2u);
  EXPECT_DOUBLE_EQ(r.confirmations[0].delay_s(), 1.0);  // a: first seen at 0, a track at 1
  EXPECT_DOUBLE_EQ(r.confirmations[1].delay_s(), 0.0);  // b: a track from its first frame
  EXPECT_DOUBLE_EQ(r.max_confirmation_delay_s, 1.0);
  EXPECT_DOUBLE_EQ(r.mean_confirmation_delay_s, 0.5);
  EXPECT_EQ(r.truths_never_confirmed, 0u);
  EXPECT_EQ(r.false_tracks, 1u);  // 99
  EXPECT_DOUBLE_EQ(r.false_tracks_per_minute, 1.0 / (4.0 / 60.0));
  // GOSPA per frame: 12.5 (a missed); 1 + 12.5 (99 false); 12.5 (a missed); 0; 0.
  EXPECT_NEAR(r.mean_gospa_m, (std::sqrt(12.5) + std::sqrt(13.5) + std::sqrt(12.5)) / 5.0, 1e-12);
  EXPECT_NEAR(r.mean_missed, 25.0 / 5.0, 1e-12);
  EXPECT_NEAR(r.mean_false, 12.5 / 5.0, 1e-12);
  EXPECT_NEAR(r.mean_localisation, 1.0 / 5.0, 1e-12);
}

TEST(TrackScorer, TimesTheMovingFlagAndCountsStaticObjectsGivenAMovingTrack) {
  TrackScorer s;
  const V p(0, 0), q(40, 0), v(1, 0), o(0, 0);
  // Object 1 drifts at first, is under way from 1 s; its track is moving from 3 s.
  // Object 2 never moves; its track is moving at 2 s (wrongly).
  for (int k = 0; k <= 4; ++k) {
    const double t = 1.0 * k;
    s.add_frame(t, {{1, p, v, k >= 1}, {2, q, o, false}}, {{5, p, v, k >= 3}, {6, q, o, k == 2}});
  }
  const TrackScores r = s.scores();
  EXPECT_DOUBLE_EQ(r.mean_moving_delay_s, 2.0);
  EXPECT_DOUBLE_EQ(r.max_moving_delay_s, 2.0);
  EXPECT_EQ(r.moving_truths_never_flagged, 0u);
  EXPECT_EQ(r.static_truths_flagged_moving, 1u);
  ASSERT_EQ(r.confirmations.size(), 2u);
  EXPECT_DOUBLE_EQ(r.confirmations[0].first_moving_s, 1.0);
  EXPECT_DOUBLE_EQ(r.confirmations[0].moving_delay_s(), 2.0);
  EXPECT_TRUE(std::isnan(r.confirmations[1].first_moving_s));
  // Under way but never flagged.
  TrackScorer u;
  u.add_frame(0.0, {{1, p, v, true}}, {{5, p, v, false}});
  EXPECT_EQ(u.scores().moving_truths_never_flagged, 1u);
}

TEST(TrackScorer, ATruthNeverTrackedIsCountedUnconfirmed) {
  TrackScorer s;
  s.add_frame(0.0, {{7, V(0, 0), V(0, 0), false}}, {});
  s.add_frame(0.5, {{7, V(0, 0), V(0, 0), false}}, {{1, V(30, 0), V(0, 0), false}});
  const TrackScores r = s.scores();
  EXPECT_EQ(r.truths_never_confirmed, 1u);
  EXPECT_TRUE(std::isnan(r.confirmations.at(0).confirmed_s));
  EXPECT_EQ(r.matched_pairs, 0u);
  EXPECT_EQ(r.position_rmse_m, 0.0);
  EXPECT_EQ(r.false_tracks, 1u);
}

}  // namespace
}  // namespace tandem::tracking
