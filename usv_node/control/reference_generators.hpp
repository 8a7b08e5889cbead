// Test and benchmark references for the trackers: constant-speed paths given
// by their curvature along the arc length, time-parameterised every dt with
// the full state and feed-forward filled consistently, as TrajectoryBuilder
// does: the heading is the direction of travel minus the steady sideslip at
// the sample's speed and curvature (SteadyStateSolver), (u, v) the path
// velocity in that body frame, r the rate of the heading (central
// differences) and tau the steady-state surge force and yaw moment
// (SteadyStateSolver, saturated to the propellers). The curvature changes
// smoothly (linear ramps) where a path switches turn direction, so the
// sideslip, and with it psi, stay continuous.
#pragma once

#include <functional>

#include "shared/core/otter_model.hpp"
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::usv {

struct ReferenceShape {
  double speed_mps = 1.0;
  double duration_s = 60.0;
  double dt_s = 0.05;
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double start_course_rad = 0.0;  // direction of travel at t = 0
};

// The generic builder: curvature_1pm(s) (> 0 to starboard) along the arc length.
Trajectory make_curvature_trajectory(const core::OtterModel& model, const ReferenceShape& shape,
                                     const std::function<double(double)>& curvature_1pm);

// A straight line.
Trajectory make_straight_reference(const core::OtterModel& model, const ReferenceShape& shape);
// A circle of radius radius_m, turning to starboard from the start.
Trajectory make_circle_reference(const core::OtterModel& model, const ReferenceShape& shape, double radius_m);
// A figure eight of two circles of radius radius_m (starboard loop, then
// port loop, repeated), the curvature ramped over ramp_length_m at each switch.
Trajectory make_figure_eight_reference(const core::OtterModel& model, const ReferenceShape& shape, double radius_m,
                                       double ramp_length_m);
// A path the hull cannot follow: straight, then an instant turn of
// corner_rad (the heading jumps) at corner_after_s, then straight. The
// states are the ideal (kinematic) ones; v = r = 0 and the feed-forward is
// the straight-line one throughout.
Trajectory make_corner_reference(const core::OtterModel& model, const ReferenceShape& shape, double corner_after_s,
                                 double corner_rad);

}  // namespace tandem::usv
