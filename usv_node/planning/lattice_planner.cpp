#include "usv_node/planning/lattice_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "usv_node/planning/dubins_curve.hpp"
#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
// A quarter turn at radius R is the shortest curve between its ends, in the
// Dubins and the Reeds-Shepp space alike: its length tells the space's radius.
constexpr double kRadiusCheckTolerance = 1e-6;

bool finite(const Pose2& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.psi_rad); }

std::string format_m(double v) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << v << " m";
  return s.str();
}

std::string where(const Pose2& p) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << "(" << p.x_m << ", " << p.y_m << ")";
  return s.str();
}

// "; with 6.0 m astern, 1.6 m pivot" for the parts of a path beyond the cruise set.
std::string manoeuvres(const Path& path) {
  std::string out;
  for (Manoeuvre m : {Manoeuvre::kSlowAhead, Manoeuvre::kSlowTurn, Manoeuvre::kPivot, Manoeuvre::kAstern}) {
    const double length = path.length_of(m);
    if (length <= 0.0) continue;
    out += (out.empty() ? "; with " : ", ") + format_m(length) + " " + to_string(m);
  }
  return out;
}

// What the lattice offers from a start: "ahead, pivot or astern".
std::string repertoire_words(const MotionPrimitiveSet& set) {
  bool pivot = false, astern = false;
  for (const MotionPrimitive& p : set.primitives()) {
    pivot = pivot || p.manoeuvre == Manoeuvre::kPivot;
    astern = astern || p.direction == Direction::kReverse;
  }
  if (pivot && astern) return "ahead, pivot or astern";
  if (pivot) return "ahead or pivot";
  if (astern) return "ahead or astern";
  return "ahead";
}

void check_space(const ob::SpaceInformation& si, MotionModelKind kind, double radius_m) {
  const ob::StateSpacePtr& space = si.getStateSpace();
  const auto* dubins = dynamic_cast<const RobustDubinsStateSpace*>(space.get());
  const bool reeds_shepp = dynamic_cast<const ob::ReedsSheppStateSpace*>(space.get()) != nullptr;
  if ((kind == MotionModelKind::kDubins && !dubins) || (kind == MotionModelKind::kReedsShepp && !reeds_shepp)) {
    throw std::invalid_argument(std::string("LatticePlanner: the state space is not the ") + to_string(kind) +
                                " space the configuration asks for (make_space_information() makes it)");
  }
  if (dubins) {
    if (std::abs(dubins->turning_radius_m() - radius_m) > kRadiusCheckTolerance * (1.0 + radius_m)) {
      throw std::invalid_argument("LatticePlanner: the state space's turning radius is not " +
                                  std::to_string(radius_m) + " m");
    }
    return;
  }
  ob::State* a = space->allocState();
  ob::State* b = space->allocState();
  to_state(Pose2{0.0, 0.0, 0.0}, a);
  to_state(Pose2{radius_m, radius_m, 0.5 * kPi}, b);
  const double quarter = space->distance(a, b);
  space->freeState(a);
  space->freeState(b);
  if (std::abs(quarter - 0.5 * kPi * radius_m) > kRadiusCheckTolerance * (1.0 + radius_m)) {
    throw std::invalid_argument("LatticePlanner: the state space's turning radius is not " + std::to_string(radius_m) +
                                " m");
  }
}
}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kAlreadyAtGoal:
      return "already at goal";
    case PlanStatus::kStartOutsideMap:
      return "start outside map";
    case PlanStatus::kStartInCollision:
      return "start in collision";
    case PlanStatus::kGoalOutsideMap:
      return "goal outside map";
    case PlanStatus::kGoalInCollision:
      return "goal in collision";
    case PlanStatus::kTimeBudgetExceeded:
      return "time budget exceeded";
    case PlanStatus::kNoPathExists:
      return "no path exists";
    case PlanStatus::kNodeLimitReached:
      return "node limit reached";
    case PlanStatus::kInvalidRequest:
      return "invalid request";
  }
  return "unknown";
}

bool is_partial(PlanStatus status) {
  return status == PlanStatus::kTimeBudgetExceeded || status == PlanStatus::kNoPathExists ||
         status == PlanStatus::kNodeLimitReached;
}

LatticePlanner::LatticePlanner(const ob::SpaceInformationPtr& si, const PlannerConfig& config, double turning_radius_m,
                               const HullRepertoire& repertoire)
    : ob::Planner(si, "TandemLattice"),
      config_(config),
      radius_m_(turning_radius_m),
      checker_(collision_checker_of(*si)),
      primitives_(turning_radius_m, config.lattice, config.motion_model == MotionModelKind::kReedsShepp, repertoire),
      cost_(config.penalties, config.planning_speed_mps, config.trajectory.reverse_speed_mps,
            {1.0, repertoire.energy_ratio(Manoeuvre::kSlowTurn), repertoire.energy_ratio(Manoeuvre::kPivot),
             repertoire.energy_ratio(Manoeuvre::kAstern), repertoire.energy_ratio(Manoeuvre::kSlowAhead)}),
      nonholonomic_heuristic_(si->getStateSpace(), config.motion_model, turning_radius_m),
      obstacle_heuristic_(config.heuristic, config.penalties),
      analytic_(si->getStateSpace(), config.motion_model, turning_radius_m, config.search),
      search_(checker_.geometry(), primitives_, config.lattice, config.search, cost_),
      shortcutter_(si->getStateSpace(), config.motion_model, turning_radius_m, cost_) {
  validate(config);
  check_space(*si, config.motion_model, turning_radius_m);
  specs_.approximateSolutions = true;
  specs_.directed = true;
  specs_.optimizingPaths = false;
}

LatticePlanner::~LatticePlanner() { free_data_states(); }

void LatticePlanner::clear() {
  ob::Planner::clear();
  free_data_states();
  report_ = LatticeSolveReport{};
}

void LatticePlanner::map_changed() { obstacle_heuristic_.invalidate(); }

double LatticePlanner::heuristic(const Pose2& pose, const PlanGoal& goal) {
  obstacle_heuristic_.prepare(checker_, goal);
  nonholonomic_heuristic_.set_goal(goal);
  return SearchHeuristic(nonholonomic_heuristic_, obstacle_heuristic_).cost_to_go(pose);
}

bool LatticePlanner::read_goal(PlanGoal& goal) {
  const ob::GoalPtr& g = pdef_->getGoal();
  if (const auto* region = dynamic_cast<const PoseGoalRegion*>(g.get())) {
    goal = region->goal();
    return true;
  }
  if (const auto* state = dynamic_cast<const ob::GoalState*>(g.get())) {
    goal.pose = to_pose(state->getState());
    goal.heading_free = false;
    goal.tolerance_m = state->getThreshold();
    goal.heading_tolerance_rad = state->getThreshold() / radius_m_;
    return true;
  }
  return false;
}

bool LatticePlanner::check_request(const Pose2& start, const PlanGoal& goal,
                                   const GridCollisionChecker& start_checker) {
  auto fail = [&](PlanStatus status, const std::string& reason) {
    report_.status = status;
    report_.reason = reason;
    return false;
  };
  if (!finite(start) || !finite(goal.pose) || !std::isfinite(goal.tolerance_m) || goal.tolerance_m < 0.0) {
    return fail(PlanStatus::kInvalidRequest, "start or goal is not a finite pose with a tolerance >= 0");
  }
  const double radius = start_checker.inflation_radius_m();
  if (!start_checker.inside(start.x_m, start.y_m)) {
    return fail(PlanStatus::kStartOutsideMap, "the start " + where(start) + " lies outside the map");
  }
  if (!checker_.inside(goal.pose.x_m, goal.pose.y_m)) {
    return fail(PlanStatus::kGoalOutsideMap, "the goal " + where(goal.pose) + " lies outside the map");
  }
  const double start_clearance = start_checker.clearance(start.x_m, start.y_m);
  if (start_clearance < 0.0) {
    return fail(PlanStatus::kStartInCollision,
                "the start " + where(start) + " is " + format_m(start_clearance + radius) +
                    " from an obstacle, closer than the hull radius " + format_m(radius));
  }
  // The goal keeps the whole margin, also when the start escapes.
  const double goal_clearance = checker_.clearance(goal.pose.x_m, goal.pose.y_m);
  if (goal_clearance < 0.0) {
    return fail(PlanStatus::kGoalInCollision,
                "the goal " + where(goal.pose) + " is " + format_m(goal_clearance + checker_.inflation_radius_m()) +
                    " from an obstacle, closer than the hull radius " + format_m(checker_.inflation_radius_m()));
  }
  return true;
}

ob::PlannerStatus LatticePlanner::finish(bool add_path) {
  if (add_path) {
    og::PathGeometric geometric(si_);
    const Path& path = report_.path;
    ob::State* state = si_->allocState();
    if (path.empty()) {
      si_->copyState(state, pdef_->getStartState(0));
      geometric.append(state);
    } else {
      for (const Pose2& p : path.sample(config_.ompl_path_spacing_m)) {
        to_state(p, state);
        geometric.append(state);
      }
    }
    si_->freeState(state);
    const bool approximate = is_partial(report_.status);
    const double difference =
        approximate
            ? std::max(0.0, distance_m(report_.path.empty() ? to_pose(pdef_->getStartState(0)) : report_.path.end(),
                                       report_.goal.pose) -
                                report_.goal.tolerance_m)
            : 0.0;
    pdef_->addSolutionPath(std::make_shared<og::PathGeometric>(geometric), approximate, difference, getName());
    return approximate ? ob::PlannerStatus::APPROXIMATE_SOLUTION : ob::PlannerStatus::EXACT_SOLUTION;
  }
  switch (report_.status) {
    case PlanStatus::kStartOutsideMap:
    case PlanStatus::kStartInCollision:
      return ob::PlannerStatus::INVALID_START;
    case PlanStatus::kGoalOutsideMap:
    case PlanStatus::kGoalInCollision:
      return ob::PlannerStatus::INVALID_GOAL;
    default:
      return ob::PlannerStatus::ABORT;
  }
}

ob::PlannerStatus LatticePlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  report_ = LatticeSolveReport{};
  if (!pdef_ || pdef_->getStartStateCount() == 0 || !pdef_->getGoal()) {
    report_.status = PlanStatus::kInvalidRequest;
    report_.reason = "the problem definition has no start state or no goal";
    return ob::PlannerStatus::INVALID_START;
  }
  PlanGoal goal;
  if (!read_goal(goal)) {
    report_.status = PlanStatus::kInvalidRequest;
    report_.reason = "the goal is neither a PoseGoalRegion nor an ompl::base::GoalState";
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  report_.goal = goal;
  const Pose2 start = to_pose(pdef_->getStartState(0));
  // Escape: from a start inside the safety margin the plan keeps the
  // clearance the start has (less a little), so that it can leave the
  // margin; never less than the half-width plus escape_min_clearance_m.
  // The next plan, from outside the margin, has the whole margin again.
  std::optional<GridCollisionChecker> relaxed;
  if (config_.escape_min_clearance_m >= 0.0 && checker_.inside(start.x_m, start.y_m)) {
    // The checker walks a motion in steps that need this much clearance.
    const double slack_m = std::sqrt(2.0) * config_.collision_min_step_m / 2.0 + 0.01;
    const double distance = checker_.clearance(start.x_m, start.y_m) + checker_.inflation_radius_m();
    const double floor = config_.footprint.half_width_m + config_.escape_min_clearance_m;
    if (distance < checker_.inflation_radius_m() && distance - slack_m >= floor) {
      relaxed.emplace(checker_.field(), distance - slack_m, config_.collision_min_step_m);
    }
  }
  const GridCollisionChecker& checker = relaxed ? *relaxed : checker_;
  if (!check_request(start, goal, checker)) return finish(false);

  if (distance_m(start, goal.pose) <= goal.tolerance_m &&
      (goal.heading_free || std::abs(wrap_angle(start.psi_rad - goal.pose.psi_rad)) <= goal.heading_tolerance_rad)) {
    report_.status = PlanStatus::kAlreadyAtGoal;
    report_.reason = "the start lies within the goal tolerance";
    return finish(true);
  }

  // Algorithm 1 checks the curve to the goal at every node it expands; at
  // the start that check comes first, before any heuristic is computed: in
  // open water it is the whole plan.
  {
    Path curve;
    double cost = 0.0;
    if (analytic_.connect(start, MotionHistory{}, goal, checker, cost_, curve, cost) &&
        (!traffic_ || (traffic_->path_clear(curve, 0.0, config_.planning_speed_mps) &&
                       traffic_->rules_cost(curve, 0.0, config_.planning_speed_mps) <= 0.0))) {
      report_.search = SearchResult{};
      report_.search.outcome = SearchOutcome::kReachedGoal;
      report_.search.path = curve;
      report_.search.cost = cost;
      report_.search.analytic_expansion = true;
      report_.search.analytic_attempts = 1;
      report_.path = std::move(curve);
      report_.status = PlanStatus::kSuccess;
      report_.reason = "path found (the direct curve from the start is free)";
      return finish(true);
    }
  }

  report_.heuristic_recomputed = obstacle_heuristic_.prepare(checker, goal);
  nonholonomic_heuristic_.set_goal(goal);

  SearchHeuristic heuristic(nonholonomic_heuristic_, obstacle_heuristic_);
  const bool reachable = std::isfinite(obstacle_heuristic_.cost_to_go(start.x_m, start.y_m));
  report_.search = search_.search(start, goal, checker, heuristic, analytic_, [&ptc] { return ptc.eval(); });
  report_.path =
      config_.search.shortcut_path ? shortcutter_.shortcut(report_.search.path, checker) : report_.search.path;
  // A shortcut knows the map, not the traffic: the searched path if it cuts
  // through a predicted vessel.
  if (traffic_ && (!traffic_->path_clear(report_.path, 0.0, config_.planning_speed_mps) ||
                   traffic_->rules_cost(report_.path, 0.0, config_.planning_speed_mps) >
                       traffic_->rules_cost(report_.search.path, 0.0, config_.planning_speed_mps))) {
    report_.path = report_.search.path;
  }

  const std::string got =
      report_.path.empty()
          ? "start boxed in: no " + repertoire_words(primitives_) + " motion from the start is free"
          : "the partial path ends " + format_m(distance_m(report_.path.end(), goal.pose)) + " from the goal";
  const std::string stats = " (" + std::to_string(report_.search.expansions) + " expansions)";
  switch (report_.search.outcome) {
    case SearchOutcome::kReachedGoal:
      report_.status = PlanStatus::kSuccess;
      report_.reason = "path found" + stats + manoeuvres(report_.path);
      break;
    case SearchOutcome::kStopped:
      report_.status = PlanStatus::kTimeBudgetExceeded;
      report_.reason = "no path within the time budget" + stats + "; " + got;
      break;
    case SearchOutcome::kNodeLimit:
      report_.status = PlanStatus::kNodeLimitReached;
      report_.reason = "no path within the node limit" + stats + "; " + got;
      break;
    case SearchOutcome::kExhausted:
      report_.status = PlanStatus::kNoPathExists;
      report_.reason = std::string(reachable ? "every reachable lattice state was searched"
                                             : "the goal region is walled off from the start") +
                       stats + "; " + got;
      break;
  }
  return finish(true);
}

void LatticePlanner::free_data_states() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

void LatticePlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  // The vertices are the states of the last path; they live until the next
  // call (or clear()), so PlannerData may point at them.
  free_data_states();
  const Path& path = report_.path;
  if (path.empty()) return;
  const std::vector<Pose2> poses = path.sample(config_.ompl_path_spacing_m);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    ob::State* state = si_->allocState();
    to_state(poses[i], state);
    data_states_.push_back(state);
    if (i == 0) {
      data.addStartVertex(ob::PlannerDataVertex(state));
    } else if (i + 1 == poses.size() && !is_partial(report_.status)) {
      data.addGoalVertex(ob::PlannerDataVertex(state));
    } else {
      data.addVertex(ob::PlannerDataVertex(state));
    }
    if (i > 0) data.addEdge(static_cast<unsigned>(i - 1), static_cast<unsigned>(i));
  }
}

}  // namespace tandem::usv
