#include "usv_node/path_follower.hpp"

#include <gtest/gtest.h>

namespace tandem::usv {
namespace {

// An L: 40 m north, then 40 m east, with a 10 m radius corner (wider than the
// hull's turning radius), followed in closed loop on the hull model.
std::vector<Eigen::Vector2d> l_path() {
  std::vector<Eigen::Vector2d> path;
  for (double s = 0; s <= 30.0; s += 0.5) path.emplace_back(s, 0.0);
  for (double a = 0; a <= M_PI / 2; a += 0.05) path.emplace_back(30.0 + 10.0 * std::sin(a), 10.0 - 10.0 * std::cos(a));
  for (double s = 10.0; s <= 40.0; s += 0.5) path.emplace_back(40.0, s);
  return path;
}

TEST(PathFollower, FollowsACornerClosely) {
  const core::OtterModel model;
  const GoalSeekingController controller(model, GoalSeekingConfig{});
  PathFollower follower(controller, PathFollowerConfig{});
  follower.set_path(l_path());
  core::HullState x = core::HullState::Zero();
  double worst = 0.0;
  double t = 0.0;
  for (; t < 120.0; t += 0.1) {
    const core::HullControl tau = follower.command(x, 1.6, 1.5);
    if (t > 5.0) worst = std::max(worst, follower.cross_track_m());
    if (tau.isZero() && follower.remaining_m() < 2.0) break;
    for (int i = 0; i < 10; ++i) x = model.step(x, tau, 0.01);
  }
  EXPECT_LT((x.head<2>() - Eigen::Vector2d(40, 40)).norm(), 2.0) << x.transpose();
  EXPECT_LT(worst, 2.0);
  EXPECT_LT(t, 80.0);
}

TEST(PathFollower, NoPathNoThrust) {
  const core::OtterModel model;
  const GoalSeekingController controller(model, GoalSeekingConfig{});
  PathFollower follower(controller, PathFollowerConfig{});
  EXPECT_TRUE(follower.command(core::HullState::Zero(), 1.6, 1.0).isZero());
}

}  // namespace
}  // namespace tandem::usv
