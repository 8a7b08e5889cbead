// Samples a time-parameterised Trajectory at any time: linear interpolation
// between the two samples around t (psi is never wrapped in a Trajectory, so
// it interpolates linearly too); before the first sample the first point,
// after the last sample the last point is held.
#pragma once

#include <cstddef>

#include "usv_node/planning/planning_types.hpp"  // wrap_angle, kPi
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::usv {

// The reference at time t_s. `hint` (in/out, may be null) is the index of the
// sample at or before the previous query; queries that move forward in time
// then cost O(1). Throws std::invalid_argument on an empty trajectory.
TrajectoryPoint sample_trajectory(const Trajectory& ref, double t_s, std::size_t* hint = nullptr);

}  // namespace tandem::usv
