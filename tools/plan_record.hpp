// A published Trajectory message as a record's plan: the recorder (from the
// plan topic) and the in-process runner (from usv_node's own PlanMessages)
// record plans through this one conversion.
#pragma once

#include "Trajectory.h"
#include "tools/mission_log.hpp"

namespace tandem::report {

// `start_s` is the mission time of the trajectory's t = 0 (its header stamp).
inline PlanRecord plan_record_of(const msg::Trajectory& t, double start_s) {
  PlanRecord p;
  p.plan_id = t.plan_id();
  p.optimised = t.kind() == msg::TRAJECTORY_KIND_OPTIMISED;
  p.start_s = start_s;
  p.trigger = t.trigger();
  p.map_stamp_s = 1e-9 * static_cast<double>(t.map_stamp_ns());
  p.points.reserve(t.points().size());
  for (const auto& q : t.points()) {
    p.points.push_back(
        {q.t_s(), q.x_m(), q.y_m(), q.psi_rad(), q.u_mps(), q.v_mps(), q.r_radps(), q.tau_u_n(), q.tau_r_nm()});
  }
  return p;
}

}  // namespace tandem::report
