#include "usv_node/path_follower.hpp"

#include <algorithm>
#include <limits>

namespace tandem::usv {

PathFollower::PathFollower(const GoalSeekingController& controller, const PathFollowerConfig& config)
    : controller_(controller), config_(config) {}

void PathFollower::set_path(std::vector<Eigen::Vector2d> path) {
  path_ = std::move(path);
  arc_m_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i) arc_m_[i] = arc_m_[i - 1] + (path_[i] - path_[i - 1]).norm();
  progress_ = 0;
}

double PathFollower::remaining_m() const { return path_.empty() ? 0.0 : arc_m_.back() - arc_m_[progress_]; }

core::HullControl PathFollower::command(const core::HullState& x, double cruise_speed_mps, double tolerance_m) {
  if (path_.empty()) return core::HullControl::Zero();
  const Eigen::Vector2d p = x.head<2>();
  // Progress: the closest point within a window ahead of the last progress.
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = progress_;
  for (std::size_t i = progress_; i < path_.size() && arc_m_[i] - arc_m_[progress_] <= config_.search_window_m; ++i) {
    const double d = (path_[i] - p).squaredNorm();
    if (d < best) {
      best = d;
      best_i = i;
    }
  }
  progress_ = best_i;
  cross_track_m_ = std::sqrt(best);
  std::size_t c = progress_;
  while (c + 1 < path_.size() && arc_m_[c] - arc_m_[progress_] < config_.lookahead_m) ++c;
  carrot_ = path_[c];
  GoalSeekingTarget target;
  target.x_m = carrot_.x();
  target.y_m = carrot_.y();
  target.cruise_speed_mps = cruise_speed_mps;
  // Slow down only towards the path's end, not towards each carrot.
  const bool near_end = c + 1 == path_.size();
  target.tolerance_m = near_end ? tolerance_m : 0.0;
  if (near_end && (path_.back() - p).norm() < tolerance_m) return core::HullControl::Zero();
  if (!near_end) {
    // Keep the carrot beyond the slowdown distance so the speed holds.
    const Eigen::Vector2d d = carrot_ - p;
    const double n = d.norm();
    const double hold = controller_.config().slowdown_distance_m;
    if (n > 1e-6 && n < hold) {
      const Eigen::Vector2d far = p + d / n * hold;
      target.x_m = far.x();
      target.y_m = far.y();
    }
  }
  return controller_.command(x, target);
}

}  // namespace tandem::usv
