#include "shared/core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::core {
namespace {

// A straight reference at 1 m/s along x; the run sails it 0.1 m to the side
// and 0.2 m behind.
TEST(Metrics, TrackingAndCrossTrackErrorsAreToldApart) {
  std::vector<ReferenceSample> ref;
  std::vector<RunSample> run;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    ref.push_back({t, t, 0.0});
    RunSample s;
    s.t_s = t;
    s.x_m = t - 0.2;
    s.y_m = 0.1;
    s.power_w = 100.0;
    s.clearance_m = 5.0 - 0.01 * i;
    s.tau_u_n = 10.0 * t;  // a ramp: control rate 10 N/s
    run.push_back(s);
  }
  const RunMetrics m = compute_metrics(run, ref, {0.001, 0.002, 0.003});
  // Sideways only, but for the first two samples, which sit behind the path's start.
  EXPECT_NEAR(m.cross_track_rmse_m, 0.1, 5e-3);
  EXPECT_LT(m.cross_track_rmse_m, m.tracking_rmse_m - 0.1);
  EXPECT_NEAR(m.tracking_rmse_m, std::hypot(0.1, 0.2), 1e-3);
  EXPECT_NEAR(m.tracking_max_m, std::hypot(0.1, 0.2), 1e-9);
  EXPECT_NEAR(m.length_m, 10.0, 1e-9);
  EXPECT_NEAR(m.mean_speed_mps, 1.0, 1e-9);
  EXPECT_NEAR(m.energy_j, 1000.0, 1e-6);  // 100 W for 10 s
  EXPECT_NEAR(m.min_clearance_m, 4.0, 1e-9);
  EXPECT_NEAR(m.smoothness, 100.0 * 10.0, 1e-6);  // (10 N/s)^2 for 10 s
  EXPECT_NEAR(m.control_time_mean_s, 0.002, 1e-12);
  EXPECT_NEAR(m.control_time_p99_s, 0.00298, 1e-9);
}

TEST(Metrics, ReferenceIsInterpolatedAndHeldAtTheEnds) {
  const std::vector<ReferenceSample> ref{{0.0, 0.0, 0.0}, {1.0, 2.0, 0.0}};
  EXPECT_NEAR(reference_at(ref, 0.5).x(), 1.0, 1e-12);
  EXPECT_NEAR(reference_at(ref, 5.0).x(), 2.0, 1e-12);
  EXPECT_NEAR(reference_at(ref, -1.0).x(), 0.0, 1e-12);
  EXPECT_NEAR(distance_to_path(ref, Eigen::Vector2d(1.0, 3.0)), 3.0, 1e-12);
  EXPECT_NEAR(percentile({1, 2, 3, 4}, 50.0), 2.5, 1e-12);
}

}  // namespace
}  // namespace tandem::core
