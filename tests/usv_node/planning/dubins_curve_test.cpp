#include "usv_node/planning/dubins_curve.hpp"

#include <gtest/gtest.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <cmath>
#include <random>

#include "usv_node/planning/analytic_expansion.hpp"
#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {
namespace {

namespace ob = ompl::base;

constexpr double kRadiusM = 5.4159799634959676;  // the Otter's at 1.6 m/s

Pose2 random_pose(std::mt19937& rng, double extent_m) {
  std::uniform_real_distribution<double> pos(0.0, extent_m), ang(-kPi, kPi);
  return Pose2{pos(rng), pos(rng), ang(rng)};
}

// The curve ends on the target pose and its length is the word's.
TEST(DubinsCurve, CurvesCloseOnTheTarget) {
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const Pose2 a = random_pose(rng, i % 2 ? 200.0 : 15.0);
    const Pose2 b = random_pose(rng, i % 2 ? 200.0 : 15.0);
    const Path path = dubins_path(a, b, kRadiusM);
    ASSERT_FALSE(path.empty());
    EXPECT_NEAR(distance_m(path.end(), b), 0.0, 1e-4);
    EXPECT_NEAR(std::abs(wrap_angle(path.end().psi_rad - b.psi_rad)), 0.0, 1e-5);
    EXPECT_NEAR(path.length_m(), dubins_length(a, b, kRadiusM), 1e-9);
    EXPECT_GE(path.length_m(), distance_m(a, b) - 1e-9);
    EXPECT_LE(path.max_curvature_1pm(), 1.0 / kRadiusM + 1e-12);
  }
}

// Same lengths as OMPL's DubinsStateSpace where that one does not abort
// (fixed seed: these pairs are known to be safe for it).
TEST(DubinsCurve, AgreesWithOmpl) {
  ob::DubinsStateSpace ompl_space(kRadiusM);
  RobustDubinsStateSpace robust(kRadiusM);
  ob::State* a = ompl_space.allocState();
  ob::State* b = ompl_space.allocState();
  std::mt19937 rng(11);
  for (int i = 0; i < 2000; ++i) {
    to_state(random_pose(rng, 60.0), a);
    to_state(random_pose(rng, 60.0), b);
    EXPECT_NEAR(robust.distance(a, b), ompl_space.distance(a, b), 1e-6);
  }
  ompl_space.freeState(a);
  ompl_space.freeState(b);
}

// The inputs that made OMPL 1.5.2 abort inside a search (dubinsLSR: an angle
// within 5e-7 of 2 pi snapped to 0, then an assert that the curve closes).
// If OMPL ever stops aborting here, RobustDubinsStateSpace may go.
TEST(DubinsCurveDeathTest, Ompl152AbortsWhereTheRobustSolverDoesNot) {
  const Pose2 from{141.65661747185857, 61.854201848436126, 0.64906585039886622};
  const Pose2 to{190.0, 85.0, -2.3561944901923448};
  RobustDubinsStateSpace robust(kRadiusM);
  ob::State* a = robust.allocState();
  ob::State* b = robust.allocState();
  to_state(from, a);
  to_state(to, b);
  const double length = robust.distance(a, b);
  EXPECT_TRUE(std::isfinite(length));
  EXPECT_NEAR(distance_m(dubins_path(from, to, kRadiusM).end(), to), 0.0, 1e-4);
  ob::State* mid = robust.allocState();
  robust.interpolate(a, b, 0.5, mid);
  EXPECT_TRUE(std::isfinite(to_pose(mid).x_m));
  robust.freeState(mid);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        ob::DubinsStateSpace original(kRadiusM);
        original.distance(a, b);
      },
      "DUBINS_EPS");
  robust.freeState(a);
  robust.freeState(b);
}

// Two poses on one arc of the turning radius: the arc itself (its word has
// a straight of length 0, whose square-root argument rounds to either side
// of 0; on the wrong side a solver that refuses it answers with a loop).
TEST(DubinsCurve, PosesOnATurningCircleAreJoinedByTheArc) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> pos(0, 200), ang(-kPi, kPi), len(0.05, 10.0);
  for (int i = 0; i < 20000; ++i) {
    const Pose2 a{pos(rng), pos(rng), ang(rng)};
    const double s = len(rng);
    const double rate = (i % 2 ? 1.0 : -1.0) / kRadiusM;
    const Pose2 b = advance(a, s, rate, Direction::kForward);
    EXPECT_NEAR(dubins_length(a, b, kRadiusM), s, 1e-6) << i;
    // And along a straight line.
    const Pose2 c = advance(a, s, 0.0, Direction::kForward);
    EXPECT_NEAR(dubins_length(a, c, kRadiusM), s, 1e-6) << i;
  }
}

TEST(DubinsCurve, InterpolationFollowsTheCurve) {
  RobustDubinsStateSpace space(kRadiusM);
  ob::State* a = space.allocState();
  ob::State* b = space.allocState();
  ob::State* s = space.allocState();
  const Pose2 from{10, 10, 0.2}, to{30, 5, 2.5};
  to_state(from, a);
  to_state(to, b);
  const Path path = dubins_path(from, to, kRadiusM);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    space.interpolate(a, b, t, s);
    EXPECT_NEAR(distance_m(to_pose(s), path.pose_at(t * path.length_m())), 0.0, 1e-6);
  }
  space.freeState(a);
  space.freeState(b);
  space.freeState(s);
}

// OMPL's Reeds-Shepp space stays in use: many random pairs must not abort,
// and the curves built from its words close on the target.
TEST(ReedsSheppCurve, OmplWordsCloseOnTheTarget) {
  auto space = std::make_shared<ob::ReedsSheppStateSpace>(kRadiusM);
  ob::State* a = space->allocState();
  ob::State* b = space->allocState();
  std::mt19937 rng(5);
  for (int i = 0; i < 20000; ++i) {
    const Pose2 from = random_pose(rng, i % 2 ? 200.0 : 15.0);
    const Pose2 to = random_pose(rng, i % 2 ? 200.0 : 15.0);
    const Path path = shortest_curve(*space, MotionModelKind::kReedsShepp, kRadiusM, from, to, a, b);
    ASSERT_FALSE(path.empty());
    EXPECT_NEAR(distance_m(path.end(), to), 0.0, 1e-4);
    EXPECT_NEAR(std::abs(wrap_angle(path.end().psi_rad - to.psi_rad)), 0.0, 1e-5);
    to_state(from, a);
    to_state(to, b);
    EXPECT_NEAR(path.length_m(), space->distance(a, b), 1e-6);
  }
  space->freeState(a);
  space->freeState(b);
}

}  // namespace
}  // namespace tandem::usv
