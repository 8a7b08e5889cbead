#include "usv_node/planning/motion_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::usv {

namespace {
// Bisection steps of the tightest feasible curvature (1e-6 of its bracket).
constexpr int kCurvatureBisections = 40;
constexpr double kMaxCurvature1pm = 10.0;  // 0.1 m radius: beyond any hull

// The steady motion at (speed, curvature, direction), or nothing when the
// propellers cannot make it (no balance, or a yaw moment beyond the limit).
bool feasible(const core::OtterModel& model, const SteadyStateSolver& solver, double fraction, double speed_mps,
              double curvature_1pm, Direction direction, SteadyMotion* out) {
  try {
    const SteadyMotion m = solver.solve(speed_mps, curvature_1pm, direction);
    if (std::abs(m.tau_r_nm) > fraction * max_yaw_moment_nm(model, m.tau_u_n) + 1e-9) return false;
    if (out) *out = m;
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

// The largest curvature the hull sails steadily at that speed and direction.
double tightest_curvature(const core::OtterModel& model, const SteadyStateSolver& solver, double fraction,
                          double speed_mps, Direction direction) {
  double lo = 0.0, hi = kMaxCurvature1pm;
  if (!feasible(model, solver, fraction, speed_mps, lo, direction, nullptr)) return 0.0;
  for (int i = 0; i < kCurvatureBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (feasible(model, solver, fraction, speed_mps, mid, direction, nullptr) ? lo : hi) = mid;
  }
  return lo;
}

double energy_per_m(const SteadyMotion& m) {
  const double speed = m.speed_mps();
  return speed > 0.0 ? (std::abs(m.tau_u_n * m.surge_mps) + std::abs(m.tau_r_nm * m.yaw_rate_radps)) / speed : 0.0;
}
}  // namespace

double HullRepertoire::energy_ratio(Manoeuvre m) const {
  double ratio = 1.0;
  if (m == Manoeuvre::kCruise || !(cruise_energy_per_m_j > 0.0)) return ratio;
  bool any = false;
  for (const RepertoireMotion& motion : motions) {
    if (motion.manoeuvre != m) continue;
    ratio = any ? std::max(ratio, motion.energy_per_m_j / cruise_energy_per_m_j)
                : motion.energy_per_m_j / cruise_energy_per_m_j;
    any = true;
  }
  return ratio;
}

HullRepertoire derive_repertoire(const core::OtterModel& model, const PlannerConfig& config,
                                 const SteadyMotion& design_turn) {
  const LatticeConfig& lattice = config.lattice;
  const TrajectoryConfig& t = config.trajectory;
  const SteadyStateSolver solver(model, t.max_sideslip_rad, t.solver_iterations);
  const double fraction = config.turn.yaw_moment_fraction;
  // The trajectory builder keeps the course rate this far below the turn-rate limit.
  const double rate_limit = (1.0 - t.yaw_rate_headroom) * std::abs(design_turn.yaw_rate_radps);
  const double bin = kTwoPi / lattice.heading_bins;

  HullRepertoire rep;
  SteadyMotion m;
  feasible(model, solver, 1.0, config.planning_speed_mps, 0.0, Direction::kForward, &m);
  rep.cruise_energy_per_m_j = energy_per_m(m);

  auto add_turn = [&](Manoeuvre kind, Direction d, double nominal_speed, double curvature, double length) {
    const double speed = std::min(nominal_speed, rate_limit / curvature);
    if (!feasible(model, solver, fraction, speed, curvature, d, &m)) return false;
    rep.motions.push_back({kind, d, curvature, length, speed, energy_per_m(m)});
    return true;
  };
  if (lattice.slow_turn_speed_mps > 0.0) {
    const double k = tightest_curvature(model, solver, fraction, lattice.slow_turn_speed_mps, Direction::kForward);
    if (k > 0.0)
      add_turn(Manoeuvre::kSlowTurn, Direction::kForward, lattice.slow_turn_speed_mps, k, lattice.step_length_m);
  }
  if (lattice.slow_ahead_speed_mps > 0.0 &&
      feasible(model, solver, 1.0, lattice.slow_ahead_speed_mps, 0.0, Direction::kForward, &m)) {
    rep.motions.push_back({Manoeuvre::kSlowAhead, Direction::kForward, 0.0, lattice.step_length_m,
                           lattice.slow_ahead_speed_mps, energy_per_m(m)});
  }
  if (lattice.pivot_radius_m > 0.0) {
    const double k = 1.0 / lattice.pivot_radius_m;
    if (!add_turn(Manoeuvre::kPivot, Direction::kForward, config.planning_speed_mps, k, lattice.pivot_bins * bin / k)) {
      throw std::invalid_argument("lattice.pivot_radius_m: the hull cannot turn steadily on a " +
                                  std::to_string(lattice.pivot_radius_m) + " m radius");
    }
  }
  if (lattice.astern) {
    const double speed = t.reverse_speed_mps;
    if (feasible(model, solver, fraction, speed, 0.0, Direction::kReverse, &m)) {
      rep.motions.push_back(
          {Manoeuvre::kAstern, Direction::kReverse, 0.0, lattice.step_length_m, speed, energy_per_m(m)});
    }
    const double k = tightest_curvature(model, solver, fraction, speed, Direction::kReverse);
    if (k > 0.0) add_turn(Manoeuvre::kAstern, Direction::kReverse, speed, k, lattice.step_length_m);
  }
  return rep;
}

MotionPrimitiveSet::MotionPrimitiveSet(double turning_radius_m, const LatticeConfig& config, bool allow_reverse,
                                       const HullRepertoire& repertoire)
    : heading_bins_(config.heading_bins), bin_width_rad_(kTwoPi / config.heading_bins) {
  if (!(turning_radius_m > 0.0) || config.heading_bins < 1 || !(config.step_length_m > 0.0)) {
    throw std::invalid_argument("MotionPrimitiveSet: radius, heading bins and step must be positive");
  }
  const int tight_bins =
      std::max(1, static_cast<int>(std::lround(config.step_length_m / (turning_radius_m * bin_width_rad_))));
  step_m_ = tight_bins * bin_width_rad_ * turning_radius_m;
  const double tight_rate = 1.0 / turning_radius_m;
  const double gentle_rate = bin_width_rad_ / step_m_;

  std::vector<MotionPrimitive> ahead;
  ahead.push_back({step_m_, 0.0, Direction::kForward, 0, 0.0, Manoeuvre::kCruise});
  ahead.push_back({step_m_, tight_rate, Direction::kForward, tight_bins, 0.0, Manoeuvre::kCruise});
  ahead.push_back({step_m_, -tight_rate, Direction::kForward, -tight_bins, 0.0, Manoeuvre::kCruise});
  if (config.gentle_turns && tight_bins >= 2) {
    ahead.push_back({step_m_, gentle_rate, Direction::kForward, 1, 0.0, Manoeuvre::kCruise});
    ahead.push_back({step_m_, -gentle_rate, Direction::kForward, -1, 0.0, Manoeuvre::kCruise});
  }
  primitives_ = ahead;
  if (allow_reverse) {
    for (MotionPrimitive p : ahead) {
      p.direction = Direction::kReverse;
      p.manoeuvre = Manoeuvre::kAstern;
      primitives_.push_back(p);
    }
  }
  for (const RepertoireMotion& r : repertoire.motions) {
    if (r.heading_rate_1pm <= 0.0) {
      primitives_.push_back({r.length_m, 0.0, r.direction, 0, r.speed_mps, r.manoeuvre});
      continue;
    }
    // A whole number of bins at exactly the motion's curvature.
    const int bins = std::max(1, static_cast<int>(std::lround(r.length_m * r.heading_rate_1pm / bin_width_rad_)));
    const double length = bins * bin_width_rad_ / r.heading_rate_1pm;
    // Astern, a positive heading rate still turns the bow to starboard.
    primitives_.push_back({length, r.heading_rate_1pm, r.direction, bins, r.speed_mps, r.manoeuvre});
    primitives_.push_back({length, -r.heading_rate_1pm, r.direction, -bins, r.speed_mps, r.manoeuvre});
  }
}

std::vector<double> MotionPrimitiveSet::heading_rates() const {
  std::vector<double> rates;
  for (const auto& p : primitives_) rates.push_back(p.heading_rate_1pm);
  std::sort(rates.begin(), rates.end());
  rates.erase(std::unique(rates.begin(), rates.end()), rates.end());
  return rates;
}

}  // namespace tandem::usv
