#include "usv_node/planning/motion_primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/hull_turning.hpp"
#include "usv_node/planning/path.hpp"

namespace tandem::usv {
namespace {

TEST(MotionPrimitives, TurnWholeBinsAtTheHullsRadius) {
  const double radius = 5.416;
  const LatticeConfig config;
  const MotionPrimitiveSet set(radius, config, false);
  EXPECT_EQ(set.heading_bins(), 72);
  ASSERT_EQ(set.primitives().size(), 5u);  // straight, 2 tight, 2 gentle
  for (const MotionPrimitive& p : set.primitives()) {
    EXPECT_EQ(p.direction, Direction::kForward);
    EXPECT_LE(std::abs(p.heading_rate_1pm), 1.0 / radius + 1e-12);
    EXPECT_NEAR(p.heading_rate_1pm * p.length_m, p.heading_bins * set.bin_width_rad(), 1e-12);
    EXPECT_NEAR(p.length_m, set.step_length_m(), 1e-12);
    // Its end pose turns exactly that many bins.
    const Pose2 end = advance(Pose2{}, p.length_m, p.heading_rate_1pm, p.direction);
    EXPECT_NEAR(end.psi_rad, wrap_angle(p.heading_bins * set.bin_width_rad()), 1e-12);
  }
  // The tight turn is at exactly the radius, the step close to the target.
  EXPECT_NEAR(set.primitives()[1].heading_rate_1pm, 1.0 / radius, 1e-12);
  EXPECT_NEAR(set.step_length_m(), config.step_length_m, 0.5 * radius * set.bin_width_rad() + 1e-9);
}

TEST(MotionPrimitives, ReedsSheppAddsAsternTwins) {
  const MotionPrimitiveSet set(5.0, LatticeConfig{}, true);
  ASSERT_EQ(set.primitives().size(), 10u);
  int astern = 0;
  for (const auto& p : set.primitives()) astern += p.direction == Direction::kReverse;
  EXPECT_EQ(astern, 5);
  EXPECT_EQ(set.heading_rates().size(), 5u);
}

// The repertoire at usv_node's planning speed (1.9 m/s, a 6.7 m cruise
// radius): slow turns far tighter than the cruise turn, pivots on about the
// hull's length, astern straight and turning; each a motion the hull sails
// steadily within its propellers' limits, and none asks for a yaw rate above
// the trajectory builder's course-rate limit.
TEST(HullRepertoire, SlowTurnsPivotsAndAsternFromTheHullModel) {
  const core::OtterModel model;
  PlannerConfig config;
  config.planning_speed_mps = 1.9;
  const SteadyMotion design = tightest_steady_turn(model, config.planning_speed_mps, config.turn);
  const HullRepertoire rep = derive_repertoire(model, config, design);
  const double rate_limit = (1.0 - config.trajectory.yaw_rate_headroom) * std::abs(design.yaw_rate_radps);
  int slow = 0, pivot = 0, astern = 0, slow_ahead = 0;
  for (const RepertoireMotion& m : rep.motions) {
    SCOPED_TRACE(to_string(m.manoeuvre));
    EXPECT_GT(m.speed_mps, 0.0);
    EXPECT_LT(m.speed_mps, config.planning_speed_mps);
    EXPECT_LE(m.speed_mps * m.heading_rate_1pm, rate_limit + 1e-9);
    EXPECT_GT(m.energy_per_m_j, 0.0);
    std::printf("%-9s %s radius %6.2f m  speed %4.2f m/s  energy %6.1f J/m (cruise %.1f)\n", to_string(m.manoeuvre),
                m.direction == Direction::kForward ? "ahead " : "astern",
                m.heading_rate_1pm > 0.0 ? 1.0 / m.heading_rate_1pm : 0.0, m.speed_mps, m.energy_per_m_j,
                rep.cruise_energy_per_m_j);
    if (m.manoeuvre == Manoeuvre::kSlowTurn) {
      ++slow;
      EXPECT_LT(1.0 / m.heading_rate_1pm, 0.5 * design.radius_m());
    }
    if (m.manoeuvre == Manoeuvre::kPivot) {
      ++pivot;
      EXPECT_NEAR(1.0 / m.heading_rate_1pm, config.lattice.pivot_radius_m, 1e-12);
    }
    if (m.manoeuvre == Manoeuvre::kAstern) {
      ++astern;
      EXPECT_EQ(m.direction, Direction::kReverse);
    }
    if (m.manoeuvre == Manoeuvre::kSlowAhead) {
      ++slow_ahead;
      EXPECT_EQ(m.heading_rate_1pm, 0.0);
      EXPECT_EQ(m.speed_mps, config.lattice.slow_ahead_speed_mps);
      EXPECT_LT(m.energy_per_m_j, rep.cruise_energy_per_m_j);  // drag grows with speed
    }
  }
  EXPECT_EQ(slow_ahead, 1);
  EXPECT_EQ(slow, 1);
  EXPECT_EQ(pivot, 1);
  EXPECT_EQ(astern, 2);  // straight and turning

  // In the lattice: every turn both sides, whole bins at its exact curvature.
  const MotionPrimitiveSet set(design.radius_m(), config.lattice, false, rep);
  EXPECT_EQ(set.primitives().size(), 5u + 2u + 2u + 3u + 1u);
  for (const MotionPrimitive& p : set.primitives()) {
    const Pose2 end = advance(Pose2{}, p.length_m, p.heading_rate_1pm, p.direction);
    EXPECT_NEAR(end.psi_rad, wrap_angle(p.heading_bins * set.bin_width_rad()), 1e-9);
    EXPECT_EQ(p.manoeuvre == Manoeuvre::kCruise, p.speed_mps == 0.0);
  }

  // Switched off, it is empty. A tighter pivot is sailed slower: at the yaw
  // rate limit the hull turns on any radius, on the spot in the limit.
  PlannerConfig none = config;
  none.lattice.slow_turn_speed_mps = 0.0;
  none.lattice.slow_ahead_speed_mps = 0.0;
  none.lattice.pivot_radius_m = 0.0;
  none.lattice.astern = false;
  EXPECT_TRUE(derive_repertoire(model, none, design).motions.empty());
  PlannerConfig tight = config;
  tight.lattice.pivot_radius_m = 0.1;
  for (const RepertoireMotion& m : derive_repertoire(model, tight, design).motions) {
    if (m.manoeuvre == Manoeuvre::kPivot) {
      EXPECT_NEAR(m.speed_mps, 0.1 * rate_limit, 1e-9);
    }
  }
}

}  // namespace
}  // namespace tandem::usv
