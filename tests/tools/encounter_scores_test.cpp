#include "tools/encounter_scores.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

namespace tandem::report {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The own vessel from the origin heading north at 1.7 m/s for 60 s, its
// heading `psi(t)`; one vessel from `from` at constant `velocity`
// (its true track every 0.5 s, 6 x 2.4 m).
MissionLog sail(const std::function<double(double)>& psi, const Eigen::Vector2d& from,
                const Eigen::Vector2d& velocity) {
  MissionLog log;
  double x = 0.0, y = 0.0;
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i;
    VesselSample s;
    s.t_s = t;
    s.x_m = x;
    s.y_m = y;
    s.psi_rad = psi(t);
    s.u_mps = 1.7;
    log.vessel.push_back(s);
    x += 0.1 * 1.7 * std::cos(s.psi_rad);
    y += 0.1 * 1.7 * std::sin(s.psi_rad);
    if (i % 5 == 0) {
      TrackSample v;
      v.t_s = t;
      v.id = 4;
      v.confirmed = v.moving = true;
      v.x_m = from.x() + t * velocity.x();
      v.y_m = from.y() + t * velocity.y();
      v.vx_mps = velocity.x();
      v.vy_mps = velocity.y();
      v.length_m = 6.0;
      v.width_m = 2.4;
      log.true_tracks.push_back(v);
    }
  }
  return log;
}

// Heading `angle` (rad, positive: to starboard) for 10 s from `at_s`, north otherwise.
std::function<double(double)> swerve(double angle, double at_s = 10.0) {
  return [angle, at_s](double t) { return t >= at_s && t < at_s + 10.0 ? angle : 0.0; };
}

bool broke(const EncounterScore& s, const std::string& rule) {
  return std::any_of(s.broken.begin(), s.broken.end(), [&](const std::string& b) { return b.rfind(rule, 0) == 0; });
}

TEST(EncounterScores, HeadOnPassedPortToPortIsCleanAndStarboardToStarboardBreaksRule14) {
  // 60 m apart (classified) at 11.8 s; the own vessel acts at 14 s.
  const Eigen::Vector2d from(100.0, 0.0), velocity(-1.7, 0.0);
  const auto starboard = score_encounters(sail(swerve(30.0 * kDeg, 14.0), from, velocity));
  ASSERT_EQ(starboard.size(), 1u);
  EXPECT_EQ(starboard[0].encounter, "head-on");
  EXPECT_TRUE(starboard[0].broken.empty()) << starboard[0].broken.front();
  EXPECT_GT(starboard[0].cpa_m, 6.0);
  EXPECT_NEAR(starboard[0].course_change_deg, 30.0, 1e-6);
  // It acted at 14 s; the CPA (about 7 m abeam) came at about 29 s.
  EXPECT_NEAR(starboard[0].acted_before_cpa_s, starboard[0].cpa_time_s - 14.0, 0.11);
  EXPECT_GT(starboard[0].cpa_time_s, 25.0);

  const auto port = score_encounters(sail(swerve(-30.0 * kDeg, 14.0), from, velocity));
  ASSERT_EQ(port.size(), 1u);
  EXPECT_TRUE(broke(port[0], "Rule 14: passed starboard to starboard"));
  EXPECT_TRUE(broke(port[0], "Rule 14: altered course to port"));
  EXPECT_LT(port[0].score, starboard[0].score);

  const auto straight = score_encounters(sail(swerve(0.0), from, velocity));
  ASSERT_EQ(straight.size(), 1u);
  EXPECT_NEAR(straight[0].cpa_m, 0.0, 1e-9) << "the hulls meet";
  EXPECT_TRUE(std::isnan(straight[0].acted_before_cpa_s));
  EXPECT_EQ(straight[0].score, 0.0);
}

TEST(EncounterScores, AGiveWayVesselCrossingAheadOfTheOthersBowBreaksRules15And16) {
  // From the starboard side, westwards, to the route 50 m north at 35 s; the
  // own vessel holding its course reaches that point first, at 29 s.
  const Eigen::Vector2d from(50.0, 60.0), velocity(0.0, -1.7);
  const auto ahead = score_encounters(sail(swerve(0.0), from, velocity));
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_EQ(ahead[0].encounter, "crossing, give way");
  EXPECT_TRUE(broke(ahead[0], "Rule 15")) << ahead[0].cpa_m;
  EXPECT_TRUE(broke(ahead[0], "Rule 16"));
  // Turned hard to starboard (60 deg for 10 s) it passes astern.
  const auto astern = score_encounters(sail(swerve(60.0 * kDeg), from, velocity));
  ASSERT_EQ(astern.size(), 1u);
  EXPECT_FALSE(broke(astern[0], "Rule 15"));
  EXPECT_FALSE(broke(astern[0], "Rule 16"));
}

TEST(EncounterScores, AStandOnVesselTurningToPortForAVesselOnItsPortSideBreaksRule17) {
  const Eigen::Vector2d from(50.0, -60.0), velocity(0.0, 1.7);  // from the port side, eastwards
  const auto to_port = score_encounters(sail(swerve(-30.0 * kDeg), from, velocity));
  ASSERT_EQ(to_port.size(), 1u);
  EXPECT_EQ(to_port[0].encounter, "crossing, stand on");
  EXPECT_TRUE(broke(to_port[0], "Rule 17"));
  const auto to_starboard = score_encounters(sail(swerve(30.0 * kDeg), from, velocity));
  EXPECT_FALSE(broke(to_starboard[0], "Rule 17"));
}

TEST(EncounterScores, AVesselThatNeverComesNearIsNoEncounter) {
  EXPECT_TRUE(score_encounters(sail(swerve(0.0), Eigen::Vector2d(0.0, 200.0), Eigen::Vector2d(1.7, 0.0))).empty());
}

}  // namespace
}  // namespace tandem::report
