// Deterministic message contents for the multi-process tests: both ends
// compute the same sample, so the receiver can check every byte arrived.
#pragma once

#include <string>

#include "ObstacleCloud.h"
#include "Trajectory.h"

namespace tandem::testing {

msg::ObstacleCloud make_cloud(int points, unsigned seed);
// Empty when `cloud` is exactly make_cloud(points, seed) (header aside), else what differs.
std::string check_cloud(const msg::ObstacleCloud& cloud, int points, unsigned seed);

msg::Trajectory make_plan(unsigned plan_id);
std::string check_plan(const msg::Trajectory& plan, unsigned plan_id);

}  // namespace tandem::testing
