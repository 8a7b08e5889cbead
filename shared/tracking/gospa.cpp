#include "shared/tracking/gospa.hpp"

#include <cmath>
#include <stdexcept>

#include "shared/tracking/assignment.hpp"

namespace tandem::tracking {

GospaResult gospa(const std::vector<Eigen::Vector2d>& truth, const std::vector<Eigen::Vector2d>& estimates, double c,
                  double p) {
  if (!(c > 0.0) || !(p >= 1.0)) throw std::invalid_argument("gospa: needs c > 0 and p >= 1");
  GospaResult r;
  const double cp = std::pow(c, p);
  const std::size_t nx = truth.size(), ny = estimates.size();
  if (nx > 0 && ny > 0) {
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(nx), static_cast<Eigen::Index>(ny));
    for (std::size_t i = 0; i < nx; ++i) {
      for (std::size_t j = 0; j < ny; ++j) {
        const double d = (truth[i] - estimates[j]).norm();
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = std::min(std::pow(d, p), cp);
      }
    }
    const AssignmentResult a = solve_assignment(cost);
    for (std::size_t i = 0; i < nx; ++i) {
      const int j = a.row_to_col[i];
      if (j < 0) continue;
      const double d = (truth[i] - estimates[static_cast<std::size_t>(j)]).norm();
      if (d < c) {
        r.localisation += std::pow(d, p);
        r.pairs.emplace_back(static_cast<int>(i), j);
      }
    }
  }
  r.assigned = r.pairs.size();
  r.missed_count = nx - r.assigned;
  r.false_count = ny - r.assigned;
  r.missed = 0.5 * cp * static_cast<double>(r.missed_count);
  r.false_part = 0.5 * cp * static_cast<double>(r.false_count);
  r.distance = std::pow(r.localisation + r.missed + r.false_part, 1.0 / p);
  return r;
}

TrackScorer::TrackScorer(double c, double p) : c_(c), p_(p) {
  if (!(c > 0.0) || !(p >= 1.0)) throw std::invalid_argument("TrackScorer: needs c > 0 and p >= 1");
}

void TrackScorer::add_frame(double t_s, const std::vector<TruthObject>& truth,
                            const std::vector<EstimatedObject>& estimates) {
  if (frames_ == 0) first_t_ = t_s;
  last_t_ = t_s;
  ++frames_;
  std::vector<Eigen::Vector2d> x, y;
  x.reserve(truth.size());
  y.reserve(estimates.size());
  for (const auto& o : truth) {
    x.push_back(o.position_m);
    const auto [it, inserted] = confirmation_.try_emplace(o.id);
    TruthConfirmation& conf = it->second;
    if (inserted) {
      conf.truth_id = o.id;
      conf.first_seen_s = t_s;
    }
    if (o.moving && !conf.ever_moving) {
      conf.ever_moving = true;
      conf.first_moving_s = t_s;
    }
  }
  for (const auto& e : estimates) {
    y.push_back(e.position_m);
    tracks_seen_.insert(e.track_id);
  }
  const GospaResult g = gospa(x, y, c_, p_);
  sum_gospa_ += g.distance;
  sum_loc_ += g.localisation;
  sum_missed_ += g.missed;
  sum_false_ += g.false_part;
  sum_missed_count_ += static_cast<double>(g.missed_count);
  sum_false_count_ += static_cast<double>(g.false_count);
  for (const auto& [i, j] : g.pairs) {
    const TruthObject& o = truth[static_cast<std::size_t>(i)];
    const EstimatedObject& e = estimates[static_cast<std::size_t>(j)];
    sum_pos2_ += (o.position_m - e.position_m).squaredNorm();
    sum_vel2_ += (o.velocity_mps - e.velocity_mps).squaredNorm();
    ++pairs_;
    tracks_assigned_.insert(e.track_id);
    const auto [it, first] = last_track_of_truth_.try_emplace(o.id, e.track_id);
    if (!first && it->second != e.track_id) {
      ++switches_;
      it->second = e.track_id;
    }
    TruthConfirmation& conf = confirmation_[o.id];
    if (std::isnan(conf.confirmed_s)) conf.confirmed_s = t_s;
    if (e.moving) {
      conf.ever_flagged_moving = true;
      if (conf.ever_moving && std::isnan(conf.flagged_moving_s)) conf.flagged_moving_s = t_s;
    }
  }
}

TrackScores TrackScorer::scores() const {
  TrackScores s;
  s.frames = frames_;
  s.duration_s = frames_ > 0 ? last_t_ - first_t_ : 0.0;
  if (frames_ > 0) {
    const double n = static_cast<double>(frames_);
    s.mean_gospa_m = sum_gospa_ / n;
    s.mean_localisation = sum_loc_ / n;
    s.mean_missed = sum_missed_ / n;
    s.mean_false = sum_false_ / n;
    s.mean_missed_count = sum_missed_count_ / n;
    s.mean_false_count = sum_false_count_ / n;
  }
  s.matched_pairs = pairs_;
  if (pairs_ > 0) {
    s.position_rmse_m = std::sqrt(sum_pos2_ / static_cast<double>(pairs_));
    s.velocity_rmse_mps = std::sqrt(sum_vel2_ / static_cast<double>(pairs_));
  }
  s.identity_switches = switches_;
  double sum_delay = 0.0;
  std::size_t confirmed = 0;
  for (const auto& [id, conf] : confirmation_) {
    s.confirmations.push_back(conf);
    if (std::isnan(conf.confirmed_s)) {
      ++s.truths_never_confirmed;
    } else {
      sum_delay += conf.delay_s();
      s.max_confirmation_delay_s = std::max(s.max_confirmation_delay_s, conf.delay_s());
      ++confirmed;
    }
  }
  if (confirmed > 0) s.mean_confirmation_delay_s = sum_delay / static_cast<double>(confirmed);
  double sum_moving = 0.0;
  std::size_t flagged = 0;
  for (const auto& [id, conf] : confirmation_) {
    if (!conf.ever_moving) {
      if (conf.ever_flagged_moving) ++s.static_truths_flagged_moving;
    } else if (std::isnan(conf.flagged_moving_s)) {
      ++s.moving_truths_never_flagged;
    } else {
      sum_moving += conf.moving_delay_s();
      s.max_moving_delay_s = std::max(s.max_moving_delay_s, conf.moving_delay_s());
      ++flagged;
    }
  }
  if (flagged > 0) s.mean_moving_delay_s = sum_moving / static_cast<double>(flagged);
  for (const auto id : tracks_seen_) {
    if (tracks_assigned_.count(id) == 0) ++s.false_tracks;
  }
  if (s.duration_s > 0.0) s.false_tracks_per_minute = static_cast<double>(s.false_tracks) / (s.duration_s / 60.0);
  return s;
}

}  // namespace tandem::tracking
