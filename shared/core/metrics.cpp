#include "shared/core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::core {

Eigen::Vector2d reference_at(const std::vector<ReferenceSample>& ref, double t_s) {
  if (ref.empty()) return Eigen::Vector2d::Zero();
  if (t_s <= ref.front().t_s) return {ref.front().x_m, ref.front().y_m};
  if (t_s >= ref.back().t_s) return {ref.back().x_m, ref.back().y_m};
  const auto it =
      std::upper_bound(ref.begin(), ref.end(), t_s, [](double t, const ReferenceSample& s) { return t < s.t_s; });
  const ReferenceSample& b = *it;
  const ReferenceSample& a = *(it - 1);
  const double f = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 0.0;
  return {a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m)};
}

double distance_to_path(const std::vector<ReferenceSample>& ref, const Eigen::Vector2d& p) {
  if (ref.empty()) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Eigen::Vector2d a(ref[i].x_m, ref[i].y_m);
    if (i + 1 == ref.size()) {
      best = std::min(best, (p - a).norm());
      break;
    }
    const Eigen::Vector2d b(ref[i + 1].x_m, ref[i + 1].y_m);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - lo) * (v[hi] - v[lo]);
}

RunMetrics compute_metrics(const std::vector<RunSample>& run, const std::vector<ReferenceSample>& ref,
                           const std::vector<double>& control_times_s) {
  RunMetrics m;
  if (!control_times_s.empty()) {
    double sum = 0.0;
    for (double t : control_times_s) sum += t;
    m.control_time_mean_s = sum / control_times_s.size();
    m.control_time_p99_s = percentile(control_times_s, 99.0);
  }
  if (run.empty()) return m;
  m.duration_s = run.back().t_s - run.front().t_s;
  m.min_clearance_m = std::numeric_limits<double>::infinity();
  double track_sq = 0.0, cross_sq = 0.0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    const RunSample& s = run[i];
    const Eigen::Vector2d p(s.x_m, s.y_m);
    const double e = (p - reference_at(ref, s.t_s)).norm();
    const double c = distance_to_path(ref, p);
    track_sq += e * e;
    cross_sq += c * c;
    m.tracking_max_m = std::max(m.tracking_max_m, e);
    m.cross_track_max_m = std::max(m.cross_track_max_m, c);
    m.min_clearance_m = std::min(m.min_clearance_m, s.clearance_m);
    if (i > 0) {
      const RunSample& a = run[i - 1];
      const double dt = s.t_s - a.t_s;
      m.length_m += std::hypot(s.x_m - a.x_m, s.y_m - a.y_m);
      m.energy_j += 0.5 * (a.power_w + s.power_w) * dt;
      if (dt > 0.0) {
        const double du = (s.tau_u_n - a.tau_u_n) / dt, dr = (s.tau_r_nm - a.tau_r_nm) / dt;
        m.smoothness += (du * du + dr * dr) * dt;
      }
    }
  }
  m.tracking_rmse_m = std::sqrt(track_sq / run.size());
  m.cross_track_rmse_m = std::sqrt(cross_sq / run.size());
  m.mean_speed_mps = m.duration_s > 0.0 ? m.length_m / m.duration_s : 0.0;
  return m;
}

}  // namespace tandem::core
