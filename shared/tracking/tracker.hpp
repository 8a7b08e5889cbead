// A multi-target tracker for the obstacles the UAV's camera and the USV's
// range sensor report: it turns per-cluster measurements (measurements.hpp)
// into tracks with stable ids, velocities and a moving / static flag, so
// that a moving vessel is kept out of the static occupancy map instead of
// being burnt into it as a trail.
//
// Each update(measurements, t, observed_region) is one sensor frame:
//  1. Prediction: every track's filter (motion_filter.hpp: constant velocity,
//     or an IMM of CV and a coordinated turn) is propagated to t; its
//     existence probability decays by the survival probability
//     exp(-dt / survival_time_constant_s).
//  2. Gating: a measurement may go to a track when the Mahalanobis distance
//     d^2 = nu^T S^-1 nu of its innovation is below gate_chi2 (chi-square,
//     2 degrees of freedom: 9.21 is the 99 % gate) and the speed it implies
//     since the track's last update is one a vessel can have (a coasted
//     track's gate grows without bound; no vessel jumps 100 m in 2 s).
//     Pairs refused by the speed alone are counted ("implied_speed").
//  3. Assignment: global nearest neighbour, the optimal one-to-one assignment
//     (assignment.hpp) minimising the sum of d^2 + ln det S over assigned
//     pairs plus a constant for each track and measurement left unpaired
//     (together the cost of a miss and a new object of density
//     new_object_density_per_m2; a pair costing more is never made).
//  4. Update: an assigned track's filter takes its measurement, the extent
//     (length, width, orientation) is smoothed from non-truncated camera
//     clusters, its hits count and its existence rises (detection).
//  5. Misses: a track left without a measurement whose predicted position is
//     inside the observed region (at least region_margin_m from its edge)
//     was missed: its existence falls and its misses in a row count. Outside
//     the region the track is coasted, not penalised: not seen is not gone.
//     Its covariance grows while it coasts.
//  6. Births: a measurement left over starts a tentative track, unless it lay
//     in the gate of a confirmed track that took another measurement in this
//     frame (a fragment of a vessel split into two clusters; counted in
//     UpdateResult::fragments, no track).
//  7. Confirmation: a tentative track is confirmed with confirm_hits hits in
//     its last confirm_window frames in view (frames where it was detected,
//     or predicted inside the observed region); it stays confirmed.
//  8. Deletion: existence below delete_existence, or max_misses_in_view
//     misses in a row, or the position's standard deviation above
//     max_position_stddev_m (lost), or a tentative track that can no longer
//     reach confirm_hits in its window or that went unseen for
//     tentative_max_coast_s.
//  9. Moving or static: a confirmed track becomes moving when its speed
//     exceeds moving_on_speed_mps and moving_speed_sigmas standard deviations
//     of the speed, and its whole (non-truncated) measurements show it
//     travel: over the last moving_evidence_window_s, spanning at least
//     moving_evidence_s, a straight line at constant speed fitted to them
//     (least squares) is faster than moving_on_speed_mps, covers at least
//     moving_evidence_m and fits them within moving_evidence_rms_m (the
//     measurements of the newest run without a gap of moving_evidence_max_gap_s
//     only). It is static
//     again below moving_off_speed_mps (hysteresis: a moored boat or a block
//     never flickers into "moving", a vessel slowing for a moment stays
//     "moving"). The evidence keeps a block that slides into the camera's
//     view (its visible part's centroid moving with the footprint) and a
//     cloud shaken by the UAV's attitude from reading as a vessel under way.
//
// Existence probability r (a track's belief that its object is real), per
// frame: detected r' = r Pd / (r Pd + (1 - r) Pf); missed in view
// r' = r (1 - Pd) / (r (1 - Pd) + (1 - r)(1 - Pf)), with Pd the detection
// probability inside the region and Pf the probability that a measurement
// falls in the gate of a track whose object does not exist; r is kept below
// max_existence so that a long-lived track can still be lost in a few misses.
//
// Not thread-safe: one caller updates and reads (usv_node's map thread).
// Updates must come in time order (an update older than the last one by more
// than time_tolerance_s is refused and counted: "out_of_order_time").
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "shared/core/rejection_counter.hpp"
#include "shared/tracking/measurements.hpp"
#include "shared/tracking/motion_filter.hpp"

namespace tandem::tracking {

struct TrackerConfig {
  MotionConfig motion;  // the filter and its noise (motion_filter.hpp)

  // Gating.
  double gate_chi2 = 9.21;      // d^2 threshold, chi-square 2 dof at 99 %
  double max_speed_mps = 15.0;  // no vessel here is faster (the Otter: 3 m/s, a ferry: 10 m/s)
  // The density of new objects (and clutter), per m^2, against which a
  // pair's likelihood is weighed: a measurement goes to a track only when
  // Pd N(z; z_pred, S) > (1 - Pd) beta, i.e. d^2 + ln det S below
  // -2 ln(1 - Pd) - 2 ln beta - 2 ln(2 pi) + 2 ln Pd (19.1 with the
  // defaults). Inside the chi-square gate this only matters for a track
  // coasted so long that its S is huge (position sigma above about 20 m): it
  // no longer takes a new object far from its prediction. One new object per
  // hectare.
  double new_object_density_per_m2 = 1e-4;

  // Confirmation: M of N frames in view.
  int confirm_hits = 3;
  int confirm_window = 5;

  // Existence.
  double detection_probability = 0.9;    // Pd inside the observed region (the camera misses little)
  double false_alarm_probability = 0.1;  // Pf: a measurement in the gate of a track that is not there
  double birth_existence = 0.5;          // a new tentative track: as likely real as not
  double max_existence = 0.999;
  // Outside the region a track's existence only decays, with this time
  // constant: a track out of view for 10 min falls from 0.999 to about 0.37.
  double survival_time_constant_s = 600.0;

  // Deletion.
  double delete_existence = 0.05;
  int max_misses_in_view = 5;  // misses in a row inside the region
  // Lost: the position's standard deviation (the square root of the
  // covariance's largest eigenvalue) above this; with the default noise a
  // track that stopped being measured gets there after about 50 s.
  double max_position_stddev_m = 50.0;
  double tentative_max_coast_s = 3.0;  // a tentative track not seen this long is dropped
  double region_margin_m = 1.0;        // "inside the region": at least this far inside its edge

  // Moving or static (confirmed tracks only).
  double moving_on_speed_mps = 0.4;
  double moving_off_speed_mps = 0.25;
  double moving_speed_sigmas = 2.0;       // and speed > k sigma_speed to become moving
  double moving_evidence_window_s = 6.0;  // and its whole measurements over this window ...
  double moving_evidence_s = 2.0;         // ... spanning at least this ...
  double moving_evidence_m = 1.5;         // ... travelled this far on a straight line ...
  double moving_evidence_rms_m = 1.5;     // ... that fits them this well; the distance
  // comes on top of half the change of the measured extent in the window
  // (the largest minus the smallest length and width): a cluster whose
  // outline changes (the network's mask of a block as the view changes, a
  // block merged with what lies beside it and parted again) moves its
  // centroid by up to that much without the object moving.
  // The evidence is the newest run of whole measurements no further apart
  // than this: a track that took clusters seconds apart (coasted out of
  // view with a wide gate, then given a block's cluster) may have joined
  // two objects, and a line through them is no travel.
  double moving_evidence_max_gap_s = 1.5;

  // Extent smoothing: new = (1 - a) old + a measured, from non-truncated camera clusters.
  double extent_smoothing = 0.3;

  double time_tolerance_s = 1e-6;  // updates may repeat a time; earlier ones are refused
};

struct Track {
  std::uint64_t id = 0;  // stable for the track's life, never reused (1, 2, ...)
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  // Heading: the velocity's direction (atan2(vy, vx)) while moving, else the
  // extent's orientation (an axis, in [-pi/2, pi/2)).
  double heading_rad = 0.0;
  double turn_rate_radps = 0.0;  // IMM's estimate (0 with the CV filter)
  double length_m = 0.0;         // smoothed extent; 0 until a camera cluster measured it
  double width_m = 0.0;
  double orientation_rad = 0.0;                              // of the extent's major axis, in [-pi/2, pi/2)
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  // of [x, y, vx, vy]
  double existence = 0.0;                                    // probability that the object is real
  double born_s = 0.0;                                       // time of the first measurement
  double age_s = 0.0;                                        // since born_s, at the last update of the tracker
  double last_update_s = 0.0;                                // time of the last measurement
  double time_since_update_s = 0.0;                          // at the last update of the tracker
  int hits = 0;                                              // measurements taken
  int misses_in_a_row = 0;                                   // in view, not detected
  bool confirmed = false;
  bool moving = false;
  std::uint32_t sources = 0;  // bit set of source_bit(Source) of the measurements taken

  double speed_mps() const { return velocity_mps.norm(); }
  // The speed's standard deviation (the velocity covariance along the velocity).
  double speed_stddev_mps() const;
  bool seen_by(Source s) const { return (sources & source_bit(s)) != 0; }
};

// What one update did with each measurement.
struct UpdateResult {
  enum class Outcome : std::uint8_t {
    kAssigned,      // taken by track_id
    kStartedTrack,  // started the tentative track track_id
    kFragment,      // left over in the gate of confirmed track track_id (which took another): no new track
    kRefused,       // not finite, or the whole update was refused (track_id 0)
  };
  struct Entry {
    Outcome outcome = Outcome::kRefused;
    std::uint64_t track_id = 0;
  };
  std::vector<Entry> measurements;  // one per measurement given, in order
  bool refused = false;             // the whole update (its time)
  std::size_t assigned = 0, started = 0, fragments = 0, missed = 0, coasted = 0, deleted = 0;
};

class MultiTargetTracker {
 public:
  explicit MultiTargetTracker(const TrackerConfig& config = TrackerConfig{});

  // One frame at t_s: `measurements` (all from one sensor frame; their own
  // t_s is not used) and the polygon where the sensor could see
  // (empty: unknown; no track is then missed).
  UpdateResult update(const std::vector<Measurement>& measurements, double t_s,
                      const std::vector<Eigen::Vector2d>& observed_region);

  // The live tracks (tentative and confirmed), at the last update's time.
  const std::vector<Track>& tracks() const { return tracks_; }
  // The confirmed ones only.
  std::vector<Track> confirmed_tracks() const;
  // The tracks predicted to t_s (>= the last update's time), the tracker unchanged.
  std::vector<Track> predicted(double t_s) const;
  double last_update_s() const { return last_t_s_; }
  // Drops every track and forgets the last time (a new mission); ids keep
  // counting (never reused), the refusal counts stay.
  void reset();

  // Refusals: "out_of_order_time", "non_finite_time", "bad_measurement" (not
  // finite, or a covariance not symmetric positive definite; dropped),
  // "non_finite_region" (the region is then ignored, the measurements kept),
  // "implied_speed" (a pair in the gate implying a speed above max_speed_mps).
  const core::RejectionCounter& rejections() const { return rejections_; }
  static std::vector<std::string> rejection_reasons();
  // Tracks ever started, confirmed, deleted.
  std::uint64_t tracks_started() const { return next_id_ - 1; }
  std::uint64_t tracks_confirmed() const { return confirmed_count_; }
  std::uint64_t tracks_deleted() const { return deleted_count_; }

  const TrackerConfig& config() const { return config_; }

  // The cluster ids of `measurements` (the ones just given to update(), with
  // its result) that went to a moving confirmed track, as an assignment or
  // as a fragment in its gate: the integrator keeps their points out of the
  // static map. Sorted, without repeats.
  std::vector<std::uint32_t> moving_cluster_ids(const std::vector<Measurement>& measurements,
                                                const UpdateResult& result) const;

 private:
  struct Internal {
    Track track;
    MotionFilter filter;
    double state_t_s = 0.0;  // the filter's time
    Eigen::Vector2d last_position_m = Eigen::Vector2d::Zero();
    double last_position_var_m2 = 0.0;  // largest eigenvalue of the position covariance after the last update
    std::deque<bool> window;            // last confirm_window frames in view: detected or not
    double orientation_c = 0.0, orientation_s = 0.0;  // smoothed (cos 2theta, sin 2theta)
    struct Whole {                                    // one of its non-truncated measurements
      double t_s = 0.0;
      Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
      bool has_extent = false;
      double length_m = 0.0, width_m = 0.0;
    };
    std::deque<Whole> whole;
    bool has_extent = false;
  };
  void publish(Internal& t, double now_s) const;
  // Whether t's whole measurements show it travel (the moving evidence).
  bool travelled(const Internal& t, double now_s) const;
  void predict_to(Internal& t, double t_s) const;
  static void push_window(Internal& t, bool hit, int n);

  TrackerConfig config_;
  std::vector<Internal> internal_;
  std::vector<Track> tracks_;
  core::RejectionCounter rejections_;
  std::uint64_t next_id_ = 1;
  std::uint64_t confirmed_count_ = 0;
  std::uint64_t deleted_count_ = 0;
  double last_t_s_ = -1e300;
  bool started_ = false;
};

}  // namespace tandem::tracking
