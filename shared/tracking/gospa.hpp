// Scoring a tracker against the truth.
//
// GOSPA, the generalised optimal sub-pattern assignment metric (Rahmathullah,
// Garcia-Fernandez, Svensson, "Generalized optimal sub-pattern assignment
// metric", FUSION 2017), with cut-off c, order p and alpha = 2, between the
// true set X and the estimated set Y of positions:
//   d = ( min over assignments g of [ sum over assigned pairs (i, j) of
//         d(x_i, y_j)^p + (c^p / 2) (|X| + |Y| - 2 |g|) ] )^(1/p)
// where only pairs closer than c may be assigned. It is computed exactly as
// the optimal assignment of the costs min(d^p, c^p) (a pair at c or beyond
// costs the same as one missed plus one false object), then split into its
// parts: localisation (the assigned pairs' d^p), missed (c^p / 2 per true
// object left unassigned) and false (c^p / 2 per estimate left unassigned),
// which sum to d^p.
//
// TrackScorer accumulates frames of truths and estimates (tracks) and
// reports mean GOSPA and its parts, position and velocity RMSE over the
// pairs GOSPA assigned, identity switches (a truth whose assigned track id
// changes from one id to another; frames without a partner in between do not
// break the chain), the time from a truth's first frame to the first frame a
// track is assigned to it, and false tracks (track ids never assigned to any
// truth) per minute of scored time; and, with the objects' moving flags,
// the time from a moving object's first frame to the first frame its
// assigned track is moving, and the objects that never moved but were
// assigned a moving track.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace tandem::tracking {

struct GospaResult {
  double distance = 0.0;      // d (m for p's root of m^p)
  double localisation = 0.0;  // sum over assigned pairs of d^p (m^p)
  double missed = 0.0;        // c^p / 2 per missed true object (m^p)
  double false_part = 0.0;    // c^p / 2 per false estimate (m^p)
  std::size_t assigned = 0, missed_count = 0, false_count = 0;
  std::vector<std::pair<int, int>> pairs;  // (index in X, index in Y), closer than c
};

// Throws std::invalid_argument unless c > 0 and p >= 1.
GospaResult gospa(const std::vector<Eigen::Vector2d>& truth, const std::vector<Eigen::Vector2d>& estimates,
                  double c = 5.0, double p = 2.0);

struct TruthObject {
  std::uint64_t id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  bool moving = false;  // under way at this frame
};

struct EstimatedObject {
  std::uint64_t track_id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  bool moving = false;  // the track's moving flag
};

struct TruthConfirmation {
  std::uint64_t truth_id = 0;
  double first_seen_s = 0.0;                                      // its first frame
  double confirmed_s = std::numeric_limits<double>::quiet_NaN();  // first frame with a track; NaN: never
  double delay_s() const { return confirmed_s - first_seen_s; }
  // Its first frame under way, and the first frame from then on that its
  // assigned track was moving (NaN: never under way / never flagged).
  double first_moving_s = std::numeric_limits<double>::quiet_NaN();
  double flagged_moving_s = std::numeric_limits<double>::quiet_NaN();
  bool ever_moving = false;          // under way in some frame
  bool ever_flagged_moving = false;  // assigned a moving track in some frame
  double moving_delay_s() const { return flagged_moving_s - first_moving_s; }
};

struct TrackScores {
  std::size_t frames = 0;
  double duration_s = 0.0;  // first to last frame
  double mean_gospa_m = 0.0;
  double mean_localisation = 0.0, mean_missed = 0.0, mean_false = 0.0;  // the parts, m^p
  double mean_missed_count = 0.0, mean_false_count = 0.0;
  std::size_t matched_pairs = 0;
  double position_rmse_m = 0.0;  // over the assigned pairs (0 when none)
  double velocity_rmse_mps = 0.0;
  std::size_t identity_switches = 0;
  std::vector<TruthConfirmation> confirmations;  // by truth id
  double mean_confirmation_delay_s = 0.0;        // over the truths with a track
  double max_confirmation_delay_s = 0.0;
  std::size_t truths_never_confirmed = 0;
  std::size_t false_tracks = 0;          // track ids never assigned to a truth
  double false_tracks_per_minute = 0.0;  // false_tracks / duration (0 for a duration of 0)
  // Moving or static: over the truths under way in some frame, the mean and
  // largest time to a moving track and how many never got one; and the
  // truths never under way that were assigned a moving track.
  double mean_moving_delay_s = 0.0;
  double max_moving_delay_s = 0.0;
  std::size_t moving_truths_never_flagged = 0;
  std::size_t static_truths_flagged_moving = 0;
};

class TrackScorer {
 public:
  explicit TrackScorer(double c = 5.0, double p = 2.0);
  // One frame: the truths the sensor could know of, and the tracks reported.
  void add_frame(double t_s, const std::vector<TruthObject>& truth, const std::vector<EstimatedObject>& estimates);
  TrackScores scores() const;

 private:
  double c_, p_;
  std::size_t frames_ = 0;
  double first_t_ = 0.0, last_t_ = 0.0;
  double sum_gospa_ = 0.0, sum_loc_ = 0.0, sum_missed_ = 0.0, sum_false_ = 0.0;
  double sum_missed_count_ = 0.0, sum_false_count_ = 0.0;
  double sum_pos2_ = 0.0, sum_vel2_ = 0.0;
  std::size_t pairs_ = 0, switches_ = 0;
  std::map<std::uint64_t, std::uint64_t> last_track_of_truth_;
  std::map<std::uint64_t, TruthConfirmation> confirmation_;
  std::set<std::uint64_t> tracks_seen_, tracks_assigned_;
};

}  // namespace tandem::tracking
