#include "usv_node/planning/trajectory_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tandem::usv {
namespace {

struct Fixture {
  core::OtterModel model;
  PlannerConfig config;
  SteadyMotion turn = tightest_steady_turn(model, config.planning_speed_mps, config.turn);
  double radius = turn.radius_m();

  // 20 m ahead, a 120 degree tight turn to starboard, 15 m ahead, a gentle
  // turn to port, 10 m ahead.
  Path s_path() const {
    Path path;
    Pose2 p{10.0, 10.0, 0.3};
    auto add = [&](double length, double rate) {
      PathSegment seg{p, length, rate, Direction::kForward};
      path.append(seg);
      p = seg.end();
    };
    add(20.0, 0.0);
    add(radius * 2.0 * kPi / 3.0, 1.0 / radius);
    add(15.0, 0.0);
    add(12.0, -0.5 / radius);
    add(10.0, 0.0);
    return path;
  }
  std::vector<double> rates() const { return {-1.0 / radius, -0.5 / radius, 0.0, 0.5 / radius, 1.0 / radius}; }
};

TEST(TrajectoryBuilder, SamplesEveryDtFromRestToRest) {
  const Fixture f;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  const Path path = f.s_path();
  const Trajectory traj = builder.build(path, 0.0);
  ASSERT_GT(traj.size(), 10u);
  for (std::size_t k = 0; k < traj.size(); ++k) EXPECT_NEAR(traj[k].t_s, k * f.config.trajectory.dt_s, 1e-12);
  EXPECT_NEAR(traj.front().u_mps, 0.0, 1e-12);
  EXPECT_NEAR(traj.front().x_m, path.start().x_m, 1e-9);
  EXPECT_NEAR(traj.front().psi_rad, path.start().psi_rad, 1e-9);
  EXPECT_NEAR(traj.back().x_m, path.end().x_m, 1e-6);
  EXPECT_NEAR(traj.back().y_m, path.end().y_m, 1e-6);
  EXPECT_NEAR(std::hypot(traj.back().u_mps, traj.back().v_mps), 0.0, 1e-9);
  EXPECT_NEAR(traj.back().s_m, path.length_m(), 1e-6);
}

TEST(TrajectoryBuilder, RespectsSpeedAccelerationAndTurnRateLimits) {
  const Fixture f;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  const HullLimits& lim = builder.limits();
  EXPECT_GT(lim.max_acceleration_mps2, 0.1);
  EXPECT_GT(lim.max_deceleration_mps2, 0.1);
  EXPECT_NEAR(lim.max_yaw_rate_radps, f.turn.yaw_rate_radps, 1e-12);
  const Trajectory traj = builder.build(f.s_path(), 0.0);
  const double dt = f.config.trajectory.dt_s;
  double top_speed = 0.0, max_sway = 0.0;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const double speed = std::hypot(traj[k].u_mps, traj[k].v_mps);
    top_speed = std::max(top_speed, speed);
    max_sway = std::max(max_sway, std::abs(traj[k].v_mps));
    EXPECT_LE(speed, f.config.planning_speed_mps + 1e-9);
    EXPECT_LE(std::abs(traj[k].r_radps), lim.max_yaw_rate_radps + 1e-9) << "at t = " << traj[k].t_s;
    if (k > 0) {
      const double prev = std::hypot(traj[k - 1].u_mps, traj[k - 1].v_mps);
      const double a = (speed - prev) / dt;
      EXPECT_LE(a, lim.max_acceleration_mps2 + 1e-6);
      EXPECT_GE(a, -lim.max_deceleration_mps2 - 1e-6);
    }
  }
  EXPECT_NEAR(top_speed, f.config.planning_speed_mps, 1e-6);  // it does reach cruise speed
  EXPECT_GT(max_sway, 0.02);                                  // and slides in the turns
}

// x' = u cos psi - v sin psi, y' = u sin psi + v cos psi, psi' = r.
TEST(TrajectoryBuilder, StatesAreKinematicallyConsistent) {
  const Fixture f;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  const Trajectory traj = builder.build(f.s_path(), 0.0);
  const double dt = f.config.trajectory.dt_s;
  for (std::size_t k = 1; k + 1 < traj.size(); ++k) {
    const TrajectoryPoint& p = traj[k];
    const double vx = (traj[k + 1].x_m - traj[k - 1].x_m) / (2 * dt);
    const double vy = (traj[k + 1].y_m - traj[k - 1].y_m) / (2 * dt);
    const double c = std::cos(p.psi_rad), s = std::sin(p.psi_rad);
    // Central differences across a curvature jump are off by O(dt * a).
    EXPECT_NEAR(vx, p.u_mps * c - p.v_mps * s, 0.03) << "t = " << p.t_s;
    EXPECT_NEAR(vy, p.u_mps * s + p.v_mps * c, 0.03) << "t = " << p.t_s;
    EXPECT_NEAR(wrap_angle(traj[k + 1].psi_rad - traj[k - 1].psi_rad) / (2 * dt), p.r_radps, 1e-9);
  }
}

TEST(TrajectoryBuilder, FeedForwardHoldsTheSteadyTurn) {
  const Fixture f;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  const Trajectory traj = builder.build(f.s_path(), 0.0);
  // In the middle of the long straight at cruise speed: the straight-line force.
  const SteadyStateSolver solver(f.model, 0.6, 60);
  const double hold = solver.solve(f.config.planning_speed_mps, 0.0, Direction::kForward).tau_u_n;
  bool saw_straight = false, saw_turn = false;
  for (const TrajectoryPoint& p : traj) {
    const double speed = std::hypot(p.u_mps, p.v_mps);
    if (std::abs(speed - f.config.planning_speed_mps) < 1e-9 && std::abs(p.tau_r_nm) < 1e-9) {
      EXPECT_NEAR(p.tau_u_n, hold, 1.0);
      saw_straight = true;
    }
    if (p.tau_r_nm > 0.5 * f.turn.tau_r_nm) saw_turn = true;  // the starboard turn
    const core::HullControl sat = f.model.saturate(core::HullControl(p.tau_u_n, p.tau_r_nm));
    EXPECT_NEAR(sat(0), p.tau_u_n, 1e-9);
    EXPECT_NEAR(sat(1), p.tau_r_nm, 1e-9);
  }
  EXPECT_TRUE(saw_straight);
  EXPECT_TRUE(saw_turn);
}

TEST(TrajectoryBuilder, StartsAtTheVesselsSpeed) {
  const Fixture f;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  const Trajectory traj = builder.build(f.s_path(), 1.2);
  EXPECT_NEAR(traj.front().u_mps, 1.2, 1e-12);
  const Trajectory from_rest = builder.build(f.s_path(), 0.0);
  EXPECT_LT(traj.back().t_s, from_rest.back().t_s);  // a moving start arrives sooner
}

TEST(TrajectoryBuilder, StopsAtDirectionChanges) {
  Fixture f;
  f.config.motion_model = MotionModelKind::kReedsShepp;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  Path path;
  PathSegment ahead{Pose2{5, 5, 0}, 10.0, 0.0, Direction::kForward};
  path.append(ahead);
  path.append(PathSegment{ahead.end(), 6.0, 1.0 / f.radius, Direction::kReverse, 0.0, Manoeuvre::kAstern});
  const Trajectory traj = builder.build(path, 0.0);
  double min_speed_mid = 1e9;
  bool astern = false;
  for (const TrajectoryPoint& p : traj) {
    if (p.s_m > 9.0 && p.s_m < 11.0) min_speed_mid = std::min(min_speed_mid, std::hypot(p.u_mps, p.v_mps));
    if (p.u_mps < -0.1) astern = true;
    EXPECT_GE(p.u_mps, -f.config.trajectory.reverse_speed_mps - 1e-9);
  }
  EXPECT_LT(min_speed_mid, 0.1);
  EXPECT_TRUE(astern);
}

TEST(TrajectoryBuilder, EmptyPathGivesEmptyTrajectory) {
  const Fixture f;
  const TrajectoryBuilder builder(f.model, f.config, f.turn, f.rates());
  EXPECT_TRUE(builder.build(Path{}, 0.0).empty());
}

}  // namespace
}  // namespace tandem::usv
