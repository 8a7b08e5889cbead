// The figures every experiment reports, computed one way for all of them.
//
// A run is a series of samples of what happened (time, true pose and speed,
// applied control, power, clearance) plus the reference it followed:
//  - tracking error: distance to the reference position at the same time
//    (the time-parameterised X_ref), RMSE and maximum;
//  - cross-track error: distance to the nearest point of the reference path
//    (the path as a polyline, time ignored), RMSE and maximum;
//  - path length sailed, mean speed (length / duration), duration;
//  - energy: integral of propulsion power (trapezoidal);
//  - minimum clearance to the true obstacles;
//  - smoothness: integral of the squared control rate, (d tau_u/dt)^2 +
//    (d tau_r/dt)^2, over the run (N^2/s + (N m)^2/s);
//  - control computation time per call: mean and 99th percentile.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace tandem::core {

struct RunSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double speed_mps = 0.0;
  double tau_u_n = 0.0;
  double tau_r_nm = 0.0;
  double power_w = 0.0;
  double clearance_m = 0.0;
};

struct ReferenceSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct RunMetrics {
  double duration_s = 0.0;
  double length_m = 0.0;
  double mean_speed_mps = 0.0;
  double tracking_rmse_m = 0.0;
  double tracking_max_m = 0.0;
  double cross_track_rmse_m = 0.0;
  double cross_track_max_m = 0.0;
  double energy_j = 0.0;
  double min_clearance_m = 0.0;
  double smoothness = 0.0;
  double control_time_mean_s = 0.0;
  double control_time_p99_s = 0.0;
};

// The reference position at time t: linear interpolation, held at the ends.
Eigen::Vector2d reference_at(const std::vector<ReferenceSample>& reference, double t_s);
// Distance from p to the polyline through the reference positions.
double distance_to_path(const std::vector<ReferenceSample>& reference, const Eigen::Vector2d& p);
// p-th percentile (0..100) by linear interpolation between order statistics.
double percentile(std::vector<double> values, double p);

RunMetrics compute_metrics(const std::vector<RunSample>& run, const std::vector<ReferenceSample>& reference,
                           const std::vector<double>& control_times_s);

}  // namespace tandem::core
