#include "usv_node/control/nmpc_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "shared/core/config_reader.hpp"
#include "tests/usv_node/control/closed_loop.hpp"
#include "usv_node/control/current_estimator.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/control/reference_generators.hpp"

namespace tandem::usv {
namespace {

using test::ClosedLoopResult;
using test::run_closed_loop;

struct Fixture : ::testing::Test {
  core::OtterModel model;
  ReferenceShape shape() const {
    ReferenceShape s;
    s.speed_mps = 1.2;
    s.duration_s = 60.0;
    return s;
  }
  // The NMPC as usv_node runs it: with the current estimator.
  ClosedLoopResult run_nmpc(const Trajectory& ref, const sim::DisturbanceConfig& d = {}, NmpcConfig cfg = NmpcConfig{},
                            CurrentEstimatorConfig ec = CurrentEstimatorConfig{}) {
    NmpcTracker nmpc(model, cfg);
    CurrentEstimator current(model, ec);
    return run_closed_loop(model, ref, test::nmpc_with_current_estimate(nmpc, current, ref), d);
  }
  ClosedLoopResult run_pid(const Trajectory& ref, const sim::DisturbanceConfig& d = {}) {
    PidLosTracker pid(model, PidConfig{});
    return run_closed_loop(
        model, ref, [&](const core::HullState& x, double t) { return pid.step(x, t, ref).tau; }, d);
  }
  static void print(const char* name, const ClosedLoopResult& n, const ClosedLoopResult& p) {
    std::printf("[ref %-12s] NMPC rmse %.4f m max %.4f m | PID rmse %.4f m max %.4f m\n", name, n.rmse_m, n.max_error_m,
                p.rmse_m, p.max_error_m);
  }
};

// The prepared problem's gradient at `v` against central differences
// (within abs_tol + rel_tol |difference| each); returns the largest relative error.
double expect_exact_gradient(NmpcTracker& nmpc, const std::vector<double>& v, double abs_tol, double rel_tol) {
  std::vector<double> g(v.size()), vp;
  nmpc.cost(v.data(), g.data());
  double max_rel = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double h = 1e-4;
    vp = v;
    vp[k] += h;
    const double jp = nmpc.cost(vp.data(), nullptr);
    vp[k] -= 2 * h;
    const double fd = (jp - nmpc.cost(vp.data(), nullptr)) / (2 * h);
    max_rel = std::max(max_rel, std::abs(fd - g[k]) / std::max(1e-6, std::abs(fd) + std::abs(g[k])));
    EXPECT_NEAR(g[k], fd, abs_tol + rel_tol * std::abs(fd)) << "variable " << k;
  }
  return max_rel;
}

TEST_F(Fixture, GradientMatchesFiniteDifferences) {
  NmpcTracker nmpc(model, NmpcConfig{});
  nmpc.set_current_estimate(Eigen::Vector2d(0.2, -0.1));
  const Trajectory ref = make_figure_eight_reference(model, shape(), 10.0, 3.0);
  core::HullState x = test::reference_state(sample_trajectory(ref, 12.0));
  x(0) += 0.4;
  x(1) -= 0.3;
  x(2) += 0.2;
  x(3) -= 0.1;
  x(5) += 0.05;
  nmpc.prepare(x, 12.0, ref, core::HullControl(40.0, -5.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> th(-40.0, 90.0);
  std::vector<double> v(static_cast<std::size_t>(nmpc.num_variables()));
  for (auto& e : v) e = th(rng);
  ASSERT_TRUE(std::isfinite(nmpc.cost(v.data(), nullptr)));
  std::printf("max relative gradient error %.3g\n", expect_exact_gradient(nmpc, v, 1e-6, 1e-5));
}

TEST_F(Fixture, ReadsConfigFromYaml) {
  auto reader = core::ConfigReader::from_string(
      "nmpc:\n  horizon_steps: 20\n  algorithm: lbfgs\n  state_weights: [1, 1, 1, 1, 1, 1]\n", "test.yaml");
  auto section = reader.section("nmpc");
  NmpcConfig cfg;
  read_nmpc_config(section, cfg);
  reader.finish();
  EXPECT_EQ(cfg.horizon_steps, 20);
  EXPECT_EQ(cfg.algorithm, "lbfgs");
  auto bad = core::ConfigReader::from_string("nmpc:\n  state_weights: [1, 2]\n", "bad.yaml");
  auto bad_section = bad.section("nmpc");
  EXPECT_THROW(read_nmpc_config(bad_section, cfg), core::ConfigError);
  NmpcConfig wrong;
  wrong.algorithm = "newton";
  EXPECT_THROW(NmpcTracker(model, wrong), std::invalid_argument);
}

TEST_F(Fixture, TracksStraightCircleAndFigureEightInCalmWater) {
  const Trajectory straight = make_straight_reference(model, [&] {
    auto s = shape();
    s.speed_mps = 1.5;
    return s;
  }());
  const Trajectory circle = make_circle_reference(model, shape(), 10.0);
  const Trajectory eight = make_figure_eight_reference(model, shape(), 10.0, 3.0);
  struct Case {
    const char* name;
    const Trajectory* ref;
  };
  for (const Case& c : {Case{"straight", &straight}, Case{"circle10", &circle}, Case{"figure8", &eight}}) {
    const ClosedLoopResult n = run_nmpc(*c.ref);
    const ClosedLoopResult p = run_pid(*c.ref);
    print(c.name, n, p);
    EXPECT_TRUE(n.finite) << c.name;
    EXPECT_LE(n.rmse_m, 0.05) << c.name;
    EXPECT_TRUE(p.finite) << c.name;
    EXPECT_LE(p.rmse_m, 0.5) << c.name << ": the PID baseline works";
    if (std::string(c.name) != "straight") {
      EXPECT_GT(p.rmse_m, n.rmse_m) << c.name << ": NMPC beats PID";
    } else {
      EXPECT_GE(p.rmse_m + 1e-3, n.rmse_m) << c.name;
    }
  }
}

TEST_F(Fixture, TracksInACurrentWithItsEstimate) {
  sim::DisturbanceConfig d;
  d.current.mean_world_mps = Eigen::Vector2d(0.3 * std::cos(0.7), 0.3 * std::sin(0.7));
  const Trajectory circle = make_circle_reference(model, shape(), 10.0);
  const Trajectory eight = make_figure_eight_reference(model, shape(), 10.0, 3.0);
  NmpcConfig unadapted;
  unadapted.adapt_reference_to_current = false;
  CurrentEstimatorConfig off;
  off.enabled = false;
  for (const Trajectory* ref : {&circle, &eight}) {
    const ClosedLoopResult n = run_nmpc(*ref, d);
    const ClosedLoopResult p = run_pid(*ref, d);
    print("current0.3", n, p);
    EXPECT_TRUE(n.finite);
    EXPECT_LE(n.rmse_m, 0.15);
    EXPECT_LE(n.final_error_m, 0.2) << "the current estimate removes most of the offset";
    // Without the reference adapted to the current (the hull holds the
    // calm-water heading and sails beside the track), and without the estimate.
    const ClosedLoopResult beside = run_nmpc(*ref, d, unadapted);
    const ClosedLoopResult blind = run_nmpc(*ref, d, NmpcConfig{}, off);
    std::printf("  not adapted: rmse %.4f m; no estimate: rmse %.4f m\n", beside.rmse_m, blind.rmse_m);
    EXPECT_GT(beside.rmse_m, 1.5 * n.rmse_m);
    EXPECT_GT(blind.rmse_m, 2.0 * n.rmse_m);
  }
}

TEST_F(Fixture, CurrentEstimatorFindsTheCurrentAndStaysNearZeroInCalmWater) {
  const Trajectory eight = make_figure_eight_reference(model, shape(), 10.0, 3.0);
  const auto final_estimate = [&](const sim::DisturbanceConfig& d) {
    NmpcTracker nmpc(model, NmpcConfig{});
    CurrentEstimator current(model, CurrentEstimatorConfig{});
    sim::NavigationNoise noise;  // the simulator's navigation noise
    double worst = 0.0;
    run_closed_loop(
        model, eight,
        [&](const core::HullState& x, double t) {
          current.observe(x, t);
          if (t > 10.0) worst = std::max(worst, (current.estimate() - d.current.mean_world_mps).norm());
          nmpc.set_current_estimate(current.estimate());
          const core::HullControl tau = nmpc.step(x, t, eight).tau;
          current.apply(tau);
          return tau;
        },
        d, 0.1, 3.0, &noise);
    return worst;
  };
  sim::DisturbanceConfig drift;
  drift.current.mean_world_mps = Eigen::Vector2d(-0.2, 0.25);
  const double in_current = final_estimate(drift);
  const double in_calm = final_estimate({});
  std::printf("worst estimate error after 10 s: 0.32 m/s current %.3f m/s, calm water %.3f m/s\n", in_current, in_calm);
  EXPECT_LT(in_current, 0.08);
  EXPECT_LT(in_calm, 0.08);
}

TEST(CurrentEstimator, ReadsItsConfigAndForgetsHistoryOverAGap) {
  auto reader = core::ConfigReader::from_string("current_estimator:\n  window_s: 1.5\n  gain: 0.2\n", "t.yaml");
  auto section = reader.section("current_estimator");
  CurrentEstimatorConfig c;
  read_current_estimator_config(section, c);
  reader.finish();
  EXPECT_DOUBLE_EQ(c.window_s, 1.5);
  EXPECT_DOUBLE_EQ(c.gain, 0.2);
  auto bad = core::ConfigReader::from_string("current_estimator:\n  step_s: 5\n", "bad.yaml");
  auto bad_section = bad.section("current_estimator");
  EXPECT_THROW(read_current_estimator_config(bad_section, c), core::ConfigError);
  // A hull drifting at 0.3 m/s east with zero thrust: the estimate follows;
  // a gap restarts the window but keeps the estimate.
  core::OtterModel model;
  CurrentEstimator est(model, CurrentEstimatorConfig{});
  core::HullState x = core::HullState::Zero();
  x(4) = 0.3;  // heading north, drifting sideways with the water
  for (int i = 0; i <= 60; ++i) {
    core::HullState xi = x;
    xi(1) = 0.3 * 0.1 * i;
    est.observe(xi, 0.1 * i);
    est.apply(core::HullControl::Zero());
  }
  EXPECT_NEAR(est.estimate().x(), 0.0, 0.02);
  EXPECT_NEAR(est.estimate().y(), 0.3, 0.02);
  const Eigen::Vector2d kept = est.estimate();
  est.observe(x, 100.0);  // after a gap: no update, history restarted
  EXPECT_EQ(est.estimate(), kept);
  est.reset();
  EXPECT_EQ(est.estimate(), Eigen::Vector2d::Zero());
}

TEST_F(Fixture, SharpCornerDegradesGracefully) {
  auto s = shape();
  s.speed_mps = 1.5;
  s.duration_s = 40.0;
  const Trajectory corner = make_corner_reference(model, s, 10.0, 1.5707963);
  const ClosedLoopResult n = run_nmpc(corner);
  const ClosedLoopResult p = run_pid(corner);
  print("corner90", n, p);
  EXPECT_TRUE(n.finite);
  EXPECT_LE(n.max_error_m, 6.0);
  EXPECT_LE(n.final_error_m, 0.3) << "re-converges after the corner";
  const double tau_u_max = 2.0 * model.max_thrust_n() + 1e-6;
  EXPECT_LE(n.max_abs_tau_u_n, tau_u_max);
}

TEST_F(Fixture, TimeGuardStopsTheSolver) {
  // NLopt's LD_LBFGS was seen to take 0.4-5 ms to return after a forced stop
  // at this 20 us budget (one evaluation done); SLSQP and MMA return at once.
  for (const char* alg : {"slsqp", "mma", "lbfgs"}) {
    NmpcConfig cfg;
    cfg.algorithm = alg;
    cfg.max_solve_time_s = 2e-5;
    cfg.max_evaluations = 100000;
    cfg.relative_tolerance = 0.0;
    NmpcTracker nmpc(model, cfg);
    const Trajectory circle = make_circle_reference(model, shape(), 10.0);
    core::HullState x = test::reference_state(circle.front());
    x(1) += 1.0;
    for (int k = 0; k < 5; ++k) {
      const NmpcOutput o = nmpc.step(x, 0.1 * k, circle);
      EXPECT_EQ(o.status, NmpcStatus::kTimeLimit) << alg;
      // The guard stops the solver after a handful of evaluations (run to
      // convergence it takes hundreds); the wall-time bound is loose on
      // purpose (a build beside it stretched one solve to 58 ms): this
      // machine is shared, the figures are in nmpc_bench.
      EXPECT_LE(o.evaluations, 5) << alg;
      EXPECT_LT(o.solve_time_s, 0.25) << alg << ": " << o.evaluations << " evaluations";
      EXPECT_TRUE(o.tau.allFinite());
    }
  }
}

TEST_F(Fixture, RepeatedFailuresFallBackToHoldHeadingSlowDownAndStop) {
  NmpcTracker nmpc(model, NmpcConfig{});
  const Trajectory straight = make_straight_reference(model, shape());
  core::HullState bad = core::HullState::Constant(std::numeric_limits<double>::quiet_NaN());
  core::HullState good = test::reference_state(straight.front());
  EXPECT_NE(nmpc.step(good, 0.0, straight).status, NmpcStatus::kSolverFailure);
  EXPECT_EQ(nmpc.step(bad, 0.1, straight).status, NmpcStatus::kSolverFailure);
  EXPECT_EQ(nmpc.step(bad, 0.2, straight).status, NmpcStatus::kSolverFailure);
  const NmpcOutput stop = nmpc.step(bad, 0.3, straight);
  EXPECT_EQ(stop.status, NmpcStatus::kStopped);
  EXPECT_EQ(stop.tau, core::HullControl::Zero());
  // In the fallback: brakes and holds the heading, then stops.
  sim::HullPlantConfig pc;
  pc.initial_state = good;
  sim::HullPlant plant(model, pc);
  plant.reset(good);
  NmpcStatus last = NmpcStatus::kConverged;
  for (int k = 0; k < 300; ++k) {
    const NmpcOutput o = nmpc.step(plant.state(), 0.4 + 0.1 * k, straight);
    last = o.status;
    EXPECT_TRUE(o.status == NmpcStatus::kFallback || o.status == NmpcStatus::kStopped);
    if (k == 0) {
      EXPECT_LT(o.tau(0), 0.0);
    }
    plant.command(o.tau, plant.time_s() + 0.2);
    plant.advance(0.1);
  }
  EXPECT_EQ(last, NmpcStatus::kStopped);
  EXPECT_LT(std::abs(plant.state()(3)), 0.1);
  EXPECT_LT(std::abs(wrap_angle(plant.state()(2) - good(2))), 0.1);
  nmpc.reset();
  EXPECT_NE(nmpc.step(good, 0.0, straight).status, NmpcStatus::kFallback);
}

// A vessel crosses the straight reference from starboard where the hull
// will be at 20 s (a plan made before it turned onto that course): the
// tracker alone, told of it, keeps further off its keep-out than the one
// that is not, and its gradient with the traffic term is still exact.
TEST_F(Fixture, KeepsOffAVesselCrossingThePlanWhileTheNextPlanIsMade) {
  const Trajectory straight = make_straight_reference(model, [&] {
    auto s = shape();
    s.speed_mps = 1.5;
    s.duration_s = 40.0;
    return s;
  }());
  const TrajectoryPoint meet = sample_trajectory(straight, 20.0);
  TrafficConfig tc;
  tc.margin_m = 1.0;
  tc.sigmas = 0.0;
  Traffic traffic(tc, /*hull_radius_m=*/1.0);
  PredictedVessel vessel;
  vessel.radius_m = 0.5;
  // From starboard towards port: -y when heading north (+x).
  const double heading = straight.front().psi_rad;
  const Eigen::Vector2d port(std::sin(heading), -std::cos(heading));
  vessel.velocity_mps = 1.0 * port;
  vessel.position_m = Eigen::Vector2d(meet.x_m, meet.y_m) - 20.0 * vessel.velocity_mps;
  traffic.set({vessel});

  // The gradient, with the hull near the vessel's keep-out.
  {
    NmpcTracker nmpc(model, NmpcConfig{});
    nmpc.set_traffic(&traffic, 19.0);
    core::HullState x = test::reference_state(sample_trajectory(straight, 19.0));
    nmpc.prepare(x, 19.0, straight, core::HullControl(40.0, 0.0));
    const std::vector<double> v(static_cast<std::size_t>(nmpc.num_variables()), 35.0);
    NmpcTracker blind(model, NmpcConfig{});
    blind.prepare(x, 19.0, straight, core::HullControl(40.0, 0.0));
    ASSERT_GT(nmpc.cost(v.data(), nullptr), blind.cost(v.data(), nullptr) + 1.0) << "the traffic term is active";
    expect_exact_gradient(nmpc, v, 1e-5, 1e-4);
  }

  const auto closest = [&](bool told) {
    NmpcTracker nmpc(model, NmpcConfig{});
    double worst = std::numeric_limits<double>::infinity();
    run_closed_loop(model, straight, [&](const core::HullState& x, double t) {
      worst = std::min(worst, traffic.margin_m(x.head<2>(), t));
      nmpc.set_traffic(told ? &traffic : nullptr, t);
      return nmpc.step(x, t, straight).tau;
    });
    return worst;
  };
  const double blind = closest(false);
  const double told = closest(true);
  std::printf("smallest margin to the vessel's keep-out: %.2f m without it, %.2f m with it\n", blind, told);
  EXPECT_LT(blind, -1.5) << "the plan sails into the vessel";
  EXPECT_GT(told, blind + 1.0);
}

TEST_F(Fixture, EmptyReferenceThrows) {
  NmpcTracker nmpc(model, NmpcConfig{});
  EXPECT_THROW(nmpc.step(core::HullState::Zero(), 0.0, Trajectory{}), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::usv
