// pid_tuning: how the PID + line-of-sight baseline's default gains were
// chosen. A grid search in closed loop with the simulator's plant (calm
// water) over the heading loop's natural frequency (pole placement on the
// linearised yaw dynamics, zeta = 1: kp = M33 wn^2, kd = 2 wn M33 - d_r), the
// surge gain, the look-ahead distance and the along-track gain.
// The tracker sees the state with the simulator's navigation noise (RTK-grade
// GNSS and IMU), as in the nodes. The score is the mean tracking RMSE over a
// tuning set (the 10 m circle and the figure eight at 1.2 m/s, and the
// optimised trajectory of the paper scenario), among the gain sets whose
// actuator activity (integrated squared thrust rate) is at most the NMPC's
// on the same runs: without that budget the search runs to ever higher gains
// (a noiseless, lag-free comparison a real hull would not allow). The other
// scenarios are left out of tuning and serve as the test set
// (tests/usv_node/optimisation/optimised_tracking_test.cpp).
//   build/bench/control/pid_tuning
// Prints the best ten gain sets and the default's score.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/usv_node/control/closed_loop.hpp"
#include "tests/usv_node/planning/planning_test_support.hpp"
#include "usv_node/control/current_estimator.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/control/reference_generators.hpp"
#include "usv_node/optimisation/trajectory_optimiser.hpp"

using namespace tandem;
using namespace tandem::usv;

namespace {

struct Scored {
  PidConfig config;
  double wn = 0.0;
  double mean_rmse_m = 0.0;
  double worst_max_m = 0.0;
  double thrust_rate_sq_n2ps = 0.0;  // summed over the tuning set
};

const sim::NavigationNoise kRtkNoise{};
const sim::NavigationNoise* noise = &kRtkNoise;

void add(Scored& s, const test::ClosedLoopResult& r, std::size_t n) {
  s.mean_rmse_m += (r.finite ? r.rmse_m : 1e3) / static_cast<double>(n);
  s.worst_max_m = std::max(s.worst_max_m, r.finite ? r.max_error_m : 1e3);
  s.thrust_rate_sq_n2ps += r.thrust_rate_sq_n2ps;
}

Scored score(const core::OtterModel& model, const std::vector<Trajectory>& refs, const PidConfig& config) {
  Scored s;
  s.config = config;
  for (const Trajectory& ref : refs) {
    PidLosTracker pid(model, config);
    add(s,
        test::run_closed_loop(
            model, ref, [&](const core::HullState& x, double t) { return pid.step(x, t, ref).tau; }, {}, 0.1, 3.0,
            noise),
        refs.size());
  }
  return s;
}

Scored score_nmpc(const core::OtterModel& model, const std::vector<Trajectory>& refs,
                  const CurrentEstimatorConfig& estimator = {}, const sim::DisturbanceConfig& disturbances = {}) {
  Scored s;
  for (const Trajectory& ref : refs) {
    NmpcTracker nmpc(model, NmpcConfig{});
    CurrentEstimator current(model, estimator);
    add(s,
        test::run_closed_loop(model, ref, test::nmpc_with_current_estimate(nmpc, current, ref), disturbances, 0.1, 3.0,
                              noise),
        refs.size());
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--no-noise") noise = nullptr;
  core::OtterModel model;
  std::vector<Trajectory> refs;
  ReferenceShape shape;
  shape.speed_mps = 1.2;
  shape.duration_s = 60.0;
  refs.push_back(make_circle_reference(model, shape, 10.0));
  refs.push_back(make_figure_eight_reference(model, shape, 10.0, 3.0));
  Trajectory paper_plan;  // the planner's trajectory of the paper scenario (before optimisation)
  {
    const test::ScenarioMap map("paper");
    const PlannerConfig pc;
    PathPlanner planner(map.field, model, pc);
    PlanRequest request = map.request();
    request.time_budget_s = 2.0;
    const PlanResult plan = planner.plan(request);
    if (!plan.ok()) {
      std::fprintf(stderr, "paper: planning failed: %s\n", plan.reason.c_str());
      return 1;
    }
    TrajectoryOptimiser optimiser(model, OptimiserConfig{});
    const OptimiserResult opt = optimiser.optimise(plan.trajectory, test::reference_state(plan.trajectory.front()),
                                                   &map.field, pc.footprint.inflation_radius_m());
    refs.push_back(opt.ok() ? opt.trajectory : plan.trajectory);
    paper_plan = plan.trajectory;
  }

  const double m33 = model.params().mass_matrix(2, 2);
  const double d_r = model.params().linear_damping(2);
  std::vector<Scored> results;
  for (double wn : {0.6, 0.8, 1.0, 1.2, 1.6, 2.0, 3.0}) {
    for (double surge_kp : {50.0, 100.0, 150.0, 250.0, 400.0}) {
      for (double lookahead : {2.0, 3.0, 5.0, 8.0}) {
        for (double along : {0.2, 0.5, 1.0, 2.0}) {
          PidConfig c;
          c.heading_kp_nm_per_rad = m33 * wn * wn;
          c.heading_kd_nms_per_rad = std::max(0.0, 2.0 * wn * m33 - d_r);
          c.surge_kp_n_per_mps = surge_kp;
          c.lookahead_m = lookahead;
          c.along_track_gain_1ps = along;
          Scored s = score(model, refs, c);
          s.wn = wn;
          results.push_back(s);
        }
      }
    }
  }
  // How rough the feed-forward itself is (what the PID applies as it is).
  auto feed_forward_rate = [&model](const Trajectory& ref) {
    double rate = 0.0;
    core::PropellerThrusts prev{0, 0};
    for (double t = 0.0; t <= ref.back().t_s - 3.0; t += 0.1) {
      const TrajectoryPoint q = sample_trajectory(ref, t);
      const core::PropellerThrusts th = model.thrusts_from_tau({q.tau_u_n, q.tau_r_nm});
      if (t > 0) rate += (std::pow(th.port_n - prev.port_n, 2) + std::pow(th.starboard_n - prev.starboard_n, 2)) / 0.1;
      prev = th;
    }
    return rate;
  };
  std::printf("feed-forward thrust rate^2 of the paper crossing: planner's %.3g, optimised %.3g N^2/s\n",
              feed_forward_rate(paper_plan), feed_forward_rate(refs.back()));
  const Scored nmpc = score_nmpc(model, refs);
  sim::DisturbanceConfig current;
  current.current.mean_world_mps = Eigen::Vector2d(0.3 * std::cos(0.7), 0.3 * std::sin(0.7));
  for (double g : {0.3, 0.1, 0.05, 0.0}) {
    CurrentEstimatorConfig ec;
    ec.gain = g;
    const Scored calm = score_nmpc(model, refs, ec);
    const Scored drift = score_nmpc(model, refs, ec, current);
    std::printf(
        "NMPC, current estimator gain %.2f: calm mean RMSE %.4f m (worst max %.4f m); 0.3 m/s current %.4f m (%.4f "
        "m)\n",
        g, calm.mean_rmse_m, calm.worst_max_m, drift.mean_rmse_m, drift.worst_max_m);
  }
  const double budget = nmpc.thrust_rate_sq_n2ps;
  std::sort(results.begin(), results.end(), [budget](const Scored& a, const Scored& b) {
    const bool a_in = a.thrust_rate_sq_n2ps <= budget;
    const bool b_in = b.thrust_rate_sq_n2ps <= budget;
    if (a_in != b_in) return a_in;
    return a.mean_rmse_m < b.mean_rmse_m;
  });
  std::printf(
      "| wn rad/s | heading kp | heading kd | surge kp | look-ahead m | along gain 1/s | mean RMSE m | worst max m | "
      "thrust rate^2 N^2/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < std::min<std::size_t>(10, results.size()); ++i) {
    const Scored& s = results[i];
    std::printf("| %.1f | %.1f | %.1f | %.0f | %.1f | %.1f | %.4f | %.4f | %.3g |\n", s.wn,
                s.config.heading_kp_nm_per_rad, s.config.heading_kd_nms_per_rad, s.config.surge_kp_n_per_mps,
                s.config.lookahead_m, s.config.along_track_gain_1ps, s.mean_rmse_m, s.worst_max_m,
                s.thrust_rate_sq_n2ps);
  }
  const Scored d = score(model, refs, PidConfig{});
  std::printf("\nBest PID per actuator-activity cap (multiples of the NMPC's):\n");
  for (double cap : {1.5, 2.0, 3.0, 5.0, 1e9}) {  // 2x: the rule the defaults follow
    const Scored* best = nullptr;
    for (const Scored& r : results) {
      if (r.thrust_rate_sq_n2ps <= cap * budget && (best == nullptr || r.mean_rmse_m < best->mean_rmse_m)) best = &r;
    }
    if (best == nullptr) {
      std::printf("  cap %gx: none\n", cap);
    } else {
      std::printf(
          "  cap %gx: wn %.1f surge kp %.0f look-ahead %.1f along %.1f: mean RMSE %.4f m, worst max %.4f m, activity "
          "%.2fx\n",
          cap, best->wn, best->config.surge_kp_n_per_mps, best->config.lookahead_m, best->config.along_track_gain_1ps,
          best->mean_rmse_m, best->worst_max_m, best->thrust_rate_sq_n2ps / budget);
    }
  }
  std::printf("\nNMPC (default): mean RMSE %.4f m, worst max %.4f m, thrust rate^2 %.3g N^2/s (the budget)\n",
              nmpc.mean_rmse_m, nmpc.worst_max_m, nmpc.thrust_rate_sq_n2ps);
  std::printf(
      "PID (default PidConfig): mean RMSE %.4f m, worst max %.4f m, thrust rate^2 %.3g N^2/s (%zu gain sets "
      "searched)\n",
      d.mean_rmse_m, d.worst_max_m, d.thrust_rate_sq_n2ps, results.size());
  return 0;
}
