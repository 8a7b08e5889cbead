// Follows a planned path by steering at a point a fixed distance ahead along
// it (a "carrot", in the spirit of line-of-sight guidance), with the goal
// seeking controller doing heading and speed. It is the tracker
// `control.tracker: path_follower`: it follows the path at the goal's cruise
// speed and ignores the trajectory's timing (the NMPC and the PID track it).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "usv_node/goal_seeking_controller.hpp"

namespace tandem::usv {

struct PathFollowerConfig {
  double lookahead_m = 6.0;       // carrot distance along the path
  double search_window_m = 15.0;  // progress is searched this far ahead of the last
};

class PathFollower {
 public:
  PathFollower(const GoalSeekingController& controller, const PathFollowerConfig& config);

  // A new path (x, y per point, dense). Resets the progress.
  void set_path(std::vector<Eigen::Vector2d> path);
  // The command for state `x`; zero once within `tolerance_m` of the path's end.
  core::HullControl command(const core::HullState& x, double cruise_speed_mps, double tolerance_m);
  // Distance from the vessel to the closest point of the path (cross-track).
  double cross_track_m() const { return cross_track_m_; }
  double remaining_m() const;

 private:
  const GoalSeekingController& controller_;
  PathFollowerConfig config_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> arc_m_;  // cumulative length at each point
  std::size_t progress_ = 0;
  double cross_track_m_ = 0.0;
  Eigen::Vector2d carrot_ = Eigen::Vector2d::Zero();
};

}  // namespace tandem::usv
