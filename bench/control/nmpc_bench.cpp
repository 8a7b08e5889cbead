// NMPC solve-time distribution and tracking quality against a solver run to
// convergence, in closed loop with the simulator's plant on the figure eight
// (10 m loops, 1.2 m/s), 60 s = ~570 calls per configuration.
//   build-ctl/bench/control/nmpc_bench
// Prints one row per configuration: median / p99 / max solve time, the
// tracking RMSE and max error, and the statuses.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/hull_plant.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/control/reference_generators.hpp"
#include "usv_node/control/reference_sampler.hpp"

namespace {

using namespace tandem;
using namespace tandem::usv;

struct Row {
  double median_ms, p99_ms, max_ms, rmse_m, max_err_m;
  int status_counts[6];
};

template <class Control>
Row run(const core::OtterModel& model, const Trajectory& ref, Control&& control) {
  sim::HullPlantConfig cfg;
  const TrajectoryPoint& p0 = ref.front();
  cfg.initial_state << p0.x_m, p0.y_m, p0.psi_rad, p0.u_mps, p0.v_mps, p0.r_radps;
  sim::HullPlant plant(model, cfg);
  plant.reset(cfg.initial_state);
  std::vector<double> times;
  Row row{};
  double sq = 0.0;
  int n = 0;
  for (double t = 0.0; t <= ref.back().t_s - 3.0; t += 0.1) {
    const TrajectoryPoint p = sample_trajectory(ref, t);
    const double e = std::hypot(plant.state()(0) - p.x_m, plant.state()(1) - p.y_m);
    sq += e * e;
    ++n;
    row.max_err_m = std::max(row.max_err_m, e);
    double solve_s = 0.0;
    int status = 0;
    const core::HullControl tau = control(plant.state(), t, solve_s, status);
    times.push_back(solve_s);
    ++row.status_counts[status];
    plant.command(tau, t + 0.2);
    plant.advance(0.1);
  }
  std::sort(times.begin(), times.end());
  row.median_ms = times[times.size() / 2] * 1e3;
  row.p99_ms = times[times.size() * 99 / 100] * 1e3;
  row.max_ms = times.back() * 1e3;
  row.rmse_m = std::sqrt(sq / n);
  return row;
}

void print(const std::string& name, const Row& r) {
  std::printf("%-34s %8.3f %8.3f %8.3f %9.4f %9.4f   %d/%d/%d/%d/%d/%d\n", name.c_str(), r.median_ms, r.p99_ms,
              r.max_ms, r.rmse_m, r.max_err_m, r.status_counts[0], r.status_counts[1], r.status_counts[2],
              r.status_counts[3], r.status_counts[4], r.status_counts[5]);
}

}  // namespace

int main() {
  const core::OtterModel model;
  ReferenceShape shape;
  shape.speed_mps = 1.2;
  shape.duration_s = 60.0;
  const Trajectory ref = make_figure_eight_reference(model, shape, 10.0, 3.0);
  std::printf("%-34s %8s %8s %8s %9s %9s   %s\n", "configuration", "med ms", "p99 ms", "max ms", "rmse m", "max m",
              "conv/iter/time/fail/fallback/stop");
  for (const char* alg : {"lbfgs", "slsqp", "mma"}) {
    for (bool converged : {false, true}) {
      NmpcConfig cfg;
      cfg.algorithm = alg;
      if (converged) {  // run to convergence: no evaluation or time limit, tight tolerance
        cfg.max_evaluations = 100000;
        cfg.max_solve_time_s = 10.0;
        cfg.relative_tolerance = 1e-10;
      }
      NmpcTracker nmpc(model, cfg);
      const Row r = run(model, ref, [&](const core::HullState& x, double t, double& s, int& st) {
        const NmpcOutput o = nmpc.step(x, t, ref);
        s = o.solve_time_s;
        st = static_cast<int>(o.status);
        return o.tau;
      });
      print(std::string("nmpc ") + alg + (converged ? " converged" : " default (real-time)"), r);
    }
  }
  PidLosTracker pid(model, PidConfig{});
  const Row r = run(model, ref, [&](const core::HullState& x, double t, double& s, int& st) {
    s = 0.0;
    st = 0;
    return pid.step(x, t, ref).tau;
  });
  print("pid+los (GOP+LP baseline)", r);
  return 0;
}
