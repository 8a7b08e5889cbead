#include "usv_node/control/reference_sampler.hpp"

#include <cmath>
#include <stdexcept>

namespace tandem::usv {

TrajectoryPoint sample_trajectory(const Trajectory& ref, double t_s, std::size_t* hint) {
  if (ref.empty()) throw std::invalid_argument("sample_trajectory: empty trajectory");
  const std::size_t n = ref.size();
  if (t_s <= ref.front().t_s) {
    if (hint) *hint = 0;
    return ref.front();
  }
  if (t_s >= ref.back().t_s) {
    if (hint) *hint = n - 1;
    return ref.back();
  }
  std::size_t i = hint ? *hint : 0;
  if (i >= n || ref[i].t_s > t_s) i = 0;
  // Short forward walk first (the usual case), binary search otherwise.
  std::size_t walked = 0;
  while (i + 1 < n && ref[i + 1].t_s <= t_s && walked < 8) {
    ++i;
    ++walked;
  }
  if (i + 1 < n && ref[i + 1].t_s <= t_s) {
    std::size_t lo = i, hi = n - 1;  // ref[lo].t <= t < ref[hi].t
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (ref[mid].t_s <= t_s)
        lo = mid;
      else
        hi = mid;
    }
    i = lo;
  }
  if (hint) *hint = i;
  const TrajectoryPoint& a = ref[i];
  const TrajectoryPoint& b = ref[i + 1];
  const double span = b.t_s - a.t_s;
  const double w = span > 0.0 ? (t_s - a.t_s) / span : 0.0;
  auto lerp = [w](double p, double q) { return p + w * (q - p); };
  TrajectoryPoint p;
  p.t_s = t_s;
  p.s_m = lerp(a.s_m, b.s_m);
  p.x_m = lerp(a.x_m, b.x_m);
  p.y_m = lerp(a.y_m, b.y_m);
  p.psi_rad = lerp(a.psi_rad, b.psi_rad);
  p.u_mps = lerp(a.u_mps, b.u_mps);
  p.v_mps = lerp(a.v_mps, b.v_mps);
  p.r_radps = lerp(a.r_radps, b.r_radps);
  p.tau_u_n = lerp(a.tau_u_n, b.tau_u_n);
  p.tau_r_nm = lerp(a.tau_r_nm, b.tau_r_nm);
  return p;
}

}  // namespace tandem::usv
