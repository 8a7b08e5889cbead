#include "shared/tracking/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include "shared/tracking/assignment.hpp"
#include "shared/tracking/polygon.hpp"

namespace tandem::tracking {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double largest_eigenvalue(const Eigen::Matrix2d& m) {
  const double a = m(0, 0), b = 0.5 * (m(0, 1) + m(1, 0)), d = m(1, 1);
  const double mean = 0.5 * (a + d);
  return mean + std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
}

bool valid(const Measurement& m) {
  if (!m.position_m.allFinite() || !m.covariance_m2.allFinite()) return false;
  const Eigen::Matrix2d& R = m.covariance_m2;
  if (std::abs(R(0, 1) - R(1, 0)) > 1e-9 * (std::abs(R(0, 0)) + std::abs(R(1, 1)) + 1e-12)) return false;
  return R(0, 0) > 0.0 && R(1, 1) > 0.0 && R.determinant() > 0.0;
}

// The measurement and the track's frames where the existence is updated.
double detected(double r, double pd, double pf) { return r * pd / (r * pd + (1.0 - r) * pf); }
double missed(double r, double pd, double pf) { return r * (1.0 - pd) / (r * (1.0 - pd) + (1.0 - r) * (1.0 - pf)); }

}  // namespace

double Track::speed_stddev_mps() const {
  const double s = speed_mps();
  const Eigen::Matrix2d Pv = covariance.bottomRightCorner<2, 2>();
  if (s < 1e-9) return std::sqrt(std::max(0.0, 0.5 * Pv.trace()));
  const Eigen::Vector2d u = velocity_mps / s;
  return std::sqrt(std::max(0.0, u.dot(Pv * u)));
}

std::vector<std::string> MultiTargetTracker::rejection_reasons() {
  return {"out_of_order_time", "non_finite_time", "bad_measurement", "non_finite_region", "implied_speed"};
}

MultiTargetTracker::MultiTargetTracker(const TrackerConfig& config)
    : config_(config), rejections_(rejection_reasons()) {}

void MultiTargetTracker::predict_to(Internal& t, double t_s) const {
  const double dt = t_s - t.state_t_s;
  if (!(dt > 0.0)) return;
  t.filter.predict(dt);
  t.track.existence *= std::exp(-dt / config_.survival_time_constant_s);
  t.state_t_s = t_s;
}

void MultiTargetTracker::push_window(Internal& t, bool hit, int n) {
  t.window.push_back(hit);
  while (static_cast<int>(t.window.size()) > n) t.window.pop_front();
}

void MultiTargetTracker::publish(Internal& t, double now_s) const {
  Track& k = t.track;
  const Eigen::Vector4d x = t.filter.state();
  k.position_m = x.head<2>();
  k.velocity_mps = x.tail<2>();
  k.covariance = t.filter.covariance();
  k.turn_rate_radps = t.filter.turn_rate_radps();
  k.orientation_rad = 0.5 * std::atan2(t.orientation_s, t.orientation_c);
  if (k.orientation_rad >= 0.5 * kPi) k.orientation_rad -= kPi;
  if (k.moving || k.length_m <= 0.0) {
    k.heading_rad = std::atan2(k.velocity_mps.y(), k.velocity_mps.x());
  } else {
    k.heading_rad = k.orientation_rad;
  }
  k.age_s = now_s - k.born_s;
  k.time_since_update_s = now_s - k.last_update_s;
}

bool MultiTargetTracker::travelled(const Internal& t, double now_s) const {
  // A straight line at constant speed through the whole measurements of the
  // window (least squares per axis): it must span the time, be fast enough,
  // cover the distance, and fit (a cluster that jumps between neighbouring
  // blocks, or a block sliding into view, does not), beyond what the
  // changes of the measurements' outline explain (a cluster whose outline
  // changes moves its centroid without the object moving).
  std::vector<Internal::Whole> recent;
  for (const auto& s : t.whole) {
    if (s.t_s < now_s - config_.moving_evidence_window_s) continue;
    if (!recent.empty() && s.t_s - recent.back().t_s > config_.moving_evidence_max_gap_s) recent.clear();
    recent.push_back(s);
  }
  if (recent.size() < 3) return false;
  const double span = recent.back().t_s - recent.front().t_s;
  if (span < config_.moving_evidence_s) return false;
  // The most the window's changes of outline can move a centroid: half
  // the change of its extent (the largest minus the smallest length and
  // width measured).
  double l_lo = std::numeric_limits<double>::infinity(), l_hi = 0.0;
  double w_lo = std::numeric_limits<double>::infinity(), w_hi = 0.0;
  for (const auto& s : recent) {
    if (!s.has_extent) continue;
    l_lo = std::min(l_lo, s.length_m);
    l_hi = std::max(l_hi, s.length_m);
    w_lo = std::min(w_lo, s.width_m);
    w_hi = std::max(w_hi, s.width_m);
  }
  const double outline_shift_m = l_hi >= l_lo ? 0.5 * std::hypot(l_hi - l_lo, w_hi - w_lo) : 0.0;
  double mt = 0.0;
  Eigen::Vector2d mp = Eigen::Vector2d::Zero();
  for (const auto& s : recent) {
    mt += s.t_s / static_cast<double>(recent.size());
    mp += s.position_m / static_cast<double>(recent.size());
  }
  double stt = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (const auto& s : recent) {
    stt += (s.t_s - mt) * (s.t_s - mt);
    stp += (s.t_s - mt) * (s.position_m - mp);
  }
  const Eigen::Vector2d velocity = stp / stt;
  double residual2 = 0.0;
  for (const auto& s : recent) residual2 += (s.position_m - mp - velocity * (s.t_s - mt)).squaredNorm();
  const double rms = std::sqrt(residual2 / static_cast<double>(recent.size()));
  return velocity.norm() >= config_.moving_on_speed_mps &&
         velocity.norm() * span >= config_.moving_evidence_m + outline_shift_m && rms <= config_.moving_evidence_rms_m;
}

UpdateResult MultiTargetTracker::update(const std::vector<Measurement>& measurements, double t_s,
                                        const std::vector<Eigen::Vector2d>& observed_region) {
  UpdateResult result;
  result.measurements.resize(measurements.size());
  if (!std::isfinite(t_s)) {
    rejections_.count("non_finite_time");
    result.refused = true;
    return result;
  }
  if (started_ && t_s < last_t_s_ - config_.time_tolerance_s) {
    rejections_.count("out_of_order_time");
    result.refused = true;
    return result;
  }
  const double now = started_ ? std::max(t_s, last_t_s_) : t_s;
  started_ = true;
  last_t_s_ = now;

  const std::vector<Eigen::Vector2d> no_region;
  const std::vector<Eigen::Vector2d>* region = &observed_region;
  if (!all_finite(observed_region)) {
    rejections_.count("non_finite_region");
    region = &no_region;
  }
  std::vector<std::size_t> used;  // indices of the valid measurements
  used.reserve(measurements.size());
  for (std::size_t j = 0; j < measurements.size(); ++j) {
    if (valid(measurements[j])) {
      used.push_back(j);
    } else {
      rejections_.count("bad_measurement");
    }
  }

  for (auto& t : internal_) predict_to(t, now);

  // Gating: d^2 of each pair inside the gate and of a speed a vessel has;
  // its cost d^2 + ln det S (twice the negative log-likelihood, less a
  // constant) when that is below what leaving both unpaired costs.
  const std::size_t nt = internal_.size(), nm = used.size();
  const double pd = std::clamp(config_.detection_probability, 1e-6, 1.0 - 1e-6);
  const double pf = config_.false_alarm_probability;
  const double unpaired_cost = -2.0 * std::log(1.0 - pd) - 2.0 * std::log(config_.new_object_density_per_m2) -
                               2.0 * std::log(2.0 * kPi) + 2.0 * std::log(pd);
  Eigen::MatrixXd pair_cost =
      Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(nt), static_cast<Eigen::Index>(nm), kInf);
  Eigen::MatrixXd pair_d2 = pair_cost;
  bool any_pair = false;
  for (std::size_t i = 0; i < nt; ++i) {
    const Internal& t = internal_[i];
    const double since_update = now - t.track.last_update_s;
    for (std::size_t k = 0; k < nm; ++k) {
      const Measurement& m = measurements[used[k]];
      Eigen::Vector2d nu;
      Eigen::Matrix2d S;
      t.filter.innovation(m.position_m, m.covariance_m2, nu, S);
      const Eigen::LLT<Eigen::Matrix2d> llt(S);
      if (llt.info() != Eigen::Success) continue;
      const double d2 = nu.dot(llt.solve(nu));
      if (!(d2 < config_.gate_chi2)) continue;
      if (since_update > 0.0) {
        // The distance beyond what the noise explains (3 sigma), over the time since the last update.
        const double sigma = std::sqrt(largest_eigenvalue(m.covariance_m2) + t.last_position_var_m2);
        const double excess = std::max(0.0, (m.position_m - t.last_position_m).norm() - 3.0 * sigma);
        if (excess / since_update > config_.max_speed_mps) {
          rejections_.count("implied_speed");
          continue;
        }
      }
      const Eigen::Matrix2d L = llt.matrixL();
      const double log_det = 2.0 * (std::log(L(0, 0)) + std::log(L(1, 1)));
      pair_d2(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = d2;
      if (d2 + log_det < unpaired_cost) {
        pair_cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = d2 + log_det;
        any_pair = true;
      }
    }
  }

  // Assignment over [pairs | track misses; measurement births | 0]: a miss
  // and a birth together cost unpaired_cost, above every feasible pair's
  // cost, so that an uncontested pair is always taken and contested ones are
  // decided by d^2 + ln det S. An infeasible pair costs more than a miss and
  // a birth together, so no optimal assignment takes it.
  std::vector<int> track_meas(nt, -1);
  std::vector<int> meas_track(nm, -1);
  if (nt > 0 && nm > 0 && any_pair) {
    const double miss_cost = unpaired_cost;
    const double forbidden = miss_cost + 1000.0;
    const Eigen::Index n = static_cast<Eigen::Index>(nt + nm);
    Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n, n, forbidden);
    c.topLeftCorner(static_cast<Eigen::Index>(nt), static_cast<Eigen::Index>(nm)) =
        pair_cost.unaryExpr([forbidden](double v) { return std::isfinite(v) ? v : forbidden; });
    for (std::size_t i = 0; i < nt; ++i) {
      c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(nm + i)) = miss_cost;
    }
    for (std::size_t k = 0; k < nm; ++k) c(static_cast<Eigen::Index>(nt + k), static_cast<Eigen::Index>(k)) = 0.0;
    c.bottomRightCorner(static_cast<Eigen::Index>(nm), static_cast<Eigen::Index>(nt)).setZero();
    const AssignmentResult a = solve_assignment(c);
    for (std::size_t i = 0; i < nt; ++i) {
      const int k = a.row_to_col[i];
      if (k >= 0 && static_cast<std::size_t>(k) < nm && std::isfinite(pair_cost(static_cast<Eigen::Index>(i), k))) {
        track_meas[i] = k;
        meas_track[static_cast<std::size_t>(k)] = static_cast<int>(i);
      }
    }
  }

  for (std::size_t i = 0; i < nt; ++i) {
    Internal& t = internal_[i];
    Track& k = t.track;
    if (track_meas[i] >= 0) {
      const std::size_t j = used[static_cast<std::size_t>(track_meas[i])];
      const Measurement& m = measurements[j];
      t.filter.update(m.position_m, m.covariance_m2);
      if (!m.truncated) {
        t.whole.push_back({now, m.position_m, m.has_extent, m.length_m, m.width_m});
        while (!t.whole.empty() && t.whole.front().t_s < now - config_.moving_evidence_window_s) {
          t.whole.pop_front();
        }
      }
      t.last_position_m = t.filter.state().head<2>();
      t.last_position_var_m2 = largest_eigenvalue(t.filter.covariance().topLeftCorner<2, 2>());
      k.last_update_s = now;
      ++k.hits;
      k.misses_in_a_row = 0;
      k.sources |= source_bit(m.source);
      k.existence = std::min(config_.max_existence, detected(k.existence, pd, pf));
      push_window(t, true, config_.confirm_window);
      if (m.has_extent) {
        const double a = (t.has_extent && !m.truncated) ? config_.extent_smoothing : 1.0;
        if (!m.truncated || !t.has_extent) {
          const double c2 = std::cos(2.0 * m.orientation_rad), s2 = std::sin(2.0 * m.orientation_rad);
          if (!m.truncated) {
            k.length_m = (1.0 - a) * k.length_m + a * m.length_m;
            k.width_m = (1.0 - a) * k.width_m + a * m.width_m;
            t.orientation_c = (1.0 - a) * t.orientation_c + a * c2;
            t.orientation_s = (1.0 - a) * t.orientation_s + a * s2;
            t.has_extent = true;
          } else {  // a lower bound until the whole object is seen
            k.length_m = std::max(k.length_m, m.length_m);
            k.width_m = std::max(k.width_m, m.width_m);
            t.orientation_c = c2;
            t.orientation_s = s2;
          }
        }
      }
      result.measurements[j] = {UpdateResult::Outcome::kAssigned, k.id};
      ++result.assigned;
    } else {
      const Eigen::Vector2d p = t.filter.state().head<2>();
      const bool in_view = inside_polygon(*region, p) && distance_to_boundary(*region, p) >= config_.region_margin_m;
      if (in_view) {
        ++k.misses_in_a_row;
        k.existence = missed(k.existence, pd, pf);
        push_window(t, false, config_.confirm_window);
        ++result.missed;
      } else {
        ++result.coasted;
      }
    }
    if (!k.confirmed) {
      const int hits = static_cast<int>(std::count(t.window.begin(), t.window.end(), true));
      if (hits >= config_.confirm_hits) {
        k.confirmed = true;
        ++confirmed_count_;
      }
    }
  }

  // Births, and fragments: a measurement left over in the gate of a
  // confirmed track that took another one in this frame.
  for (std::size_t kk = 0; kk < nm; ++kk) {
    if (meas_track[kk] >= 0) continue;
    const std::size_t j = used[kk];
    const Measurement& m = measurements[j];
    double best = std::numeric_limits<double>::infinity();
    std::uint64_t fragment_of = 0;
    for (std::size_t i = 0; i < nt; ++i) {
      const double d2 = pair_d2(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(kk));
      if (internal_[i].track.confirmed && track_meas[i] >= 0 && d2 < best) {
        best = d2;
        fragment_of = internal_[i].track.id;
      }
    }
    if (fragment_of != 0) {
      result.measurements[j] = {UpdateResult::Outcome::kFragment, fragment_of};
      ++result.fragments;
      continue;
    }
    Internal t;
    t.filter = MotionFilter(config_.motion, m.position_m, m.covariance_m2);
    t.state_t_s = now;
    t.last_position_m = m.position_m;
    t.last_position_var_m2 = largest_eigenvalue(m.covariance_m2);
    Track& k = t.track;
    k.id = next_id_++;
    k.born_s = k.last_update_s = now;
    k.hits = 1;
    k.existence = config_.birth_existence;
    k.sources = source_bit(m.source);
    push_window(t, true, config_.confirm_window);
    if (m.has_extent) {
      k.length_m = m.length_m;
      k.width_m = m.width_m;
      t.orientation_c = std::cos(2.0 * m.orientation_rad);
      t.orientation_s = std::sin(2.0 * m.orientation_rad);
      t.has_extent = !m.truncated;
    }
    if (config_.confirm_hits <= 1) {
      k.confirmed = true;
      ++confirmed_count_;
    }
    result.measurements[j] = {UpdateResult::Outcome::kStartedTrack, k.id};
    ++result.started;
    internal_.push_back(std::move(t));
  }

  // Deletion.
  const double max_var = config_.max_position_stddev_m * config_.max_position_stddev_m;
  const auto doomed = [&](const Internal& t) {
    const Track& k = t.track;
    if (k.existence < config_.delete_existence) return true;
    if (k.misses_in_a_row >= config_.max_misses_in_view) return true;
    if (largest_eigenvalue(t.filter.covariance().topLeftCorner<2, 2>()) > max_var) return true;
    if (!k.confirmed) {
      const int hits = static_cast<int>(std::count(t.window.begin(), t.window.end(), true));
      const int left = config_.confirm_window - static_cast<int>(t.window.size());
      if (hits + left < config_.confirm_hits) return true;
      if (now - k.last_update_s > config_.tentative_max_coast_s) return true;
    }
    return false;
  };
  const std::size_t before = internal_.size();
  internal_.erase(std::remove_if(internal_.begin(), internal_.end(), doomed), internal_.end());
  result.deleted = before - internal_.size();
  deleted_count_ += result.deleted;

  // Moving or static, then the published tracks.
  tracks_.clear();
  tracks_.reserve(internal_.size());
  for (auto& t : internal_) {
    publish(t, now);
    Track& k = t.track;
    if (k.confirmed) {
      const double v = k.speed_mps();
      const double sv = k.speed_stddev_mps();
      const bool on = v > config_.moving_on_speed_mps && v > config_.moving_speed_sigmas * sv && travelled(t, now);
      if (!k.moving && on) {
        k.moving = true;
      } else if (k.moving && v < config_.moving_off_speed_mps) {
        k.moving = false;
      }
      publish(t, now);  // the heading follows the flag
    }
    tracks_.push_back(k);
  }
  return result;
}

void MultiTargetTracker::reset() {
  deleted_count_ += internal_.size();
  internal_.clear();
  tracks_.clear();
  started_ = false;
  last_t_s_ = -1e300;
}

std::vector<Track> MultiTargetTracker::confirmed_tracks() const {
  std::vector<Track> out;
  for (const auto& k : tracks_) {
    if (k.confirmed) out.push_back(k);
  }
  return out;
}

std::vector<Track> MultiTargetTracker::predicted(double t_s) const {
  std::vector<Track> out;
  out.reserve(internal_.size());
  for (Internal t : internal_) {
    predict_to(t, std::max(t_s, t.state_t_s));
    publish(t, std::max(t_s, last_t_s_));
    out.push_back(t.track);
  }
  return out;
}

std::vector<std::uint32_t> MultiTargetTracker::moving_cluster_ids(const std::vector<Measurement>& measurements,
                                                                  const UpdateResult& result) const {
  std::vector<std::uint32_t> ids;
  const std::size_t n = std::min(measurements.size(), result.measurements.size());
  for (std::size_t j = 0; j < n; ++j) {
    const auto& e = result.measurements[j];
    if (e.outcome != UpdateResult::Outcome::kAssigned && e.outcome != UpdateResult::Outcome::kFragment) continue;
    for (const auto& k : tracks_) {
      if (k.id == e.track_id) {
        if (k.confirmed && k.moving) ids.push_back(measurements[j].cluster_id);
        break;
      }
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace tandem::tracking
