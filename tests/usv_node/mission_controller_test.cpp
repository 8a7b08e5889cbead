// usv_node's mission state machine, stepped with a synchronous planning
// worker and the hull model as the plant: waiting for the map, planning,
// tracking, a goal changed on the way, a cancel, and the predicted start of
// a replan.
#include "usv_node/mission_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "usv_node/control/reference_sampler.hpp"

namespace tandem::usv {

// gtest prints a state by its name.
void PrintTo(MissionState state, std::ostream* os) { *os << to_string(state); }
namespace {

struct Harness {
  core::OtterModel model;
  PlanningWorkerConfig worker_config;
  std::unique_ptr<PlanningWorker> worker;
  MissionConfig config;
  std::unique_ptr<MissionController> mission;
  core::HullState x = core::HullState::Zero();
  double t = 0.0;
  std::vector<PlanUpdate> plans;  // as handed to on_new_plan

  explicit Harness(double wait_for_map_s) {
    worker_config.area = {0.0, 120.0, 0.0, 60.0};
    worker = PlanningWorker::synchronous(worker_config, model);
    config.wait_for_map_s = wait_for_map_s;
    mission = std::make_unique<MissionController>(config, model, *worker);
    mission->on_new_plan([this](const PlanUpdate& p) { plans.push_back(p); });
    x << 10.0, 30.0, 0.0, 0.0, 0.0, 0.0;
  }
  // An empty cloud over the whole area: water seen, no obstacle.
  void see_open_water() {
    CloudInput c;
    c.observed_region_m = {{0, 0}, {120, 0}, {120, 60}, {0, 60}};
    c.stamp_ns = static_cast<std::uint64_t>(t * 1e9);
    worker->add_cloud(c);
  }
  void goal(std::uint32_t id, double gx, double gy) {
    GoalRequest g;
    g.goal_id = id;
    g.goal.pose = {gx, gy, 0.0};
    g.goal.tolerance_m = 2.0;
    mission->set_goal(g);
  }
  // One 0.1 s control step: the worker, the controller, then the plant.
  ControlStep step() {
    worker->update_vessel({x(0), x(1), x(2)}, x(3));
    worker->step();
    const ControlStep out = mission->step(x, t, t);
    for (int i = 0; i < 10; ++i) x = model.step(x, out.tau, 0.01);
    t += 0.1;
    return out;
  }
};

TEST(MissionState, EveryStateHasANameThatReadsBack) {
  // The names NodeStatus carries and the record's readers compare with.
  const MissionState states[] = {
      MissionState::kWaitingForState,  MissionState::kStateLost,  MissionState::kIdle,     MissionState::kWaitingForMap,
      MissionState::kPlanning,         MissionState::kOptimising, MissionState::kTracking, MissionState::kReplanning,
      MissionState::kTrackingFallback, MissionState::kArrived,    MissionState::kAborted};
  for (const MissionState s : states) {
    EXPECT_STRNE(to_string(s), "unknown");
    EXPECT_EQ(mission_state_from_string(to_string(s)), s) << to_string(s);
  }
  EXPECT_STREQ(to_string(MissionState::kArrived), "arrived");
  EXPECT_FALSE(mission_state_from_string("holding").has_value());
  EXPECT_TRUE(is_degraded(MissionState::kAborted));
  EXPECT_FALSE(is_degraded(MissionState::kTracking));
}

TEST(TrackerKind, NamesReadBackAndAnUnknownNameIsRefused) {
  for (const TrackerKind k : {TrackerKind::kNmpc, TrackerKind::kPid, TrackerKind::kPathFollower}) {
    EXPECT_EQ(tracker_from_string(to_string(k)), k) << to_string(k);
  }
  EXPECT_THROW(tracker_from_string("mpc"), std::invalid_argument);
}

TEST(MissionController, IdleWithoutAGoalThenWaitsForTheMapBeforePlanning) {
  Harness h(5.0);
  EXPECT_EQ(h.step().state, MissionState::kIdle);
  h.goal(1, 60.0, 30.0);
  for (int i = 0; i < 10; ++i) {
    const ControlStep out = h.step();
    EXPECT_EQ(out.state, MissionState::kWaitingForMap);
    EXPECT_EQ(out.tau, core::HullControl::Zero()) << "no thrust before a plan";
    EXPECT_NEAR(out.distance_to_go_m, 50.0, 0.5);
  }
  EXPECT_TRUE(h.plans.empty()) << "nothing is planned before the UAV's first cloud";
  h.see_open_water();
  EXPECT_EQ(h.step().state, MissionState::kPlanning) << "the goal goes to the planner once the map is there";
  const ControlStep first = h.step();
  EXPECT_EQ(first.state, MissionState::kTracking);
  ASSERT_EQ(h.plans.size(), 1u);
  EXPECT_EQ(h.plans[0].trigger, "new goal");
  EXPECT_NEAR(h.plans[0].start_time_s, 1.2, 1e-9) << "planned from the vessel's pose, at once";
  EXPECT_GT(h.plans[0].map_stamp_ns, 0u) << "the plan knows the newest cloud it was made with";
  EXPECT_TRUE(first.plan_took_over);
  EXPECT_EQ(first.plan_id, h.plans[0].plan_id);
}

TEST(MissionController, PlansOnRangeScansAloneWhenTheMapDoesNotCome) {
  Harness h(2.0);
  h.goal(1, 60.0, 30.0);
  int waiting = 0;
  MissionState state = MissionState::kIdle;
  for (int i = 0; i < 40 && state != MissionState::kTracking; ++i) {
    state = h.step().state;
    if (state == MissionState::kWaitingForMap) ++waiting;
  }
  EXPECT_EQ(state, MissionState::kTracking);
  EXPECT_NEAR(waiting * 0.1, 2.0, 0.15) << "waited wait_for_map_s, then planned";
  ASSERT_FALSE(h.plans.empty());
  EXPECT_EQ(h.plans[0].map_stamp_ns, 0u);
}

TEST(MissionController, SailsToTheGoalAndAGoalChangedOnTheWay) {
  Harness h(0.0);
  h.see_open_water();
  h.goal(1, 60.0, 30.0);
  MissionState state = MissionState::kIdle;
  for (int i = 0; i < 150; ++i) state = h.step().state;  // 15 s: on the way
  EXPECT_EQ(state, MissionState::kTracking);
  EXPECT_GT(h.x(0), 20.0);
  h.goal(2, 50.0, 50.0);
  const ControlStep change = h.step();
  EXPECT_EQ(change.state, MissionState::kReplanning) << "the old plan is tracked until the new one takes over";
  EXPECT_NE(change.tau, core::HullControl::Zero());
  const double t_next = h.t;
  const ControlStep next = h.step();
  ASSERT_EQ(h.plans.size(), 2u);
  EXPECT_EQ(h.plans[1].goal_id, 2u);
  EXPECT_EQ(h.plans[1].trigger, "new goal");
  // It begins where the tracked reference was replan_lead_s ahead of the
  // step before (before now, so it takes over at once).
  EXPECT_NEAR(h.plans[1].start_time_s, t_next - 0.1 + h.config.replan_lead_s, 1e-9);
  EXPECT_TRUE(next.plan_took_over);
  EXPECT_EQ(next.plan_id, h.plans[1].plan_id);
  int i = 0;
  for (; i < 600 && state != MissionState::kArrived; ++i) state = h.step().state;
  EXPECT_EQ(state, MissionState::kArrived);
  EXPECT_LT(std::hypot(h.x(0) - 50.0, h.x(1) - 50.0), 2.0);
  // At the goal: no thrust (no station keeping).
  EXPECT_EQ(h.step().tau, core::HullControl::Zero());
}

TEST(MissionController, AGoalMovedUnderTheSameIdIsPlannedAgainAndReached) {
  Harness h(0.0);
  h.see_open_water();
  h.goal(100, 60.0, 30.0);
  for (int i = 0; i < 100; ++i) h.step();  // 10 s: on the way
  ASSERT_EQ(h.plans.size(), 1u);
  h.goal(100, 50.0, 50.0);  // the same id, a new position
  h.step();
  h.step();
  ASSERT_EQ(h.plans.size(), 2u) << "the moved goal is planned for";
  EXPECT_EQ(h.plans[1].goal_id, 100u);
  MissionState state = MissionState::kIdle;
  for (int i = 0; i < 600 && state != MissionState::kArrived; ++i) state = h.step().state;
  EXPECT_EQ(state, MissionState::kArrived);
  EXPECT_LT(std::hypot(h.x(0) - 50.0, h.x(1) - 50.0), 2.0);
  // The same goal again (a repeated sample) plans nothing new.
  h.goal(100, 50.0, 50.0);
  h.step();
  EXPECT_EQ(h.plans.size(), 2u);
}

TEST(MissionController, ACancelledGoalStopsTheMission) {
  Harness h(0.0);
  h.see_open_water();
  h.goal(1, 60.0, 30.0);
  for (int i = 0; i < 30; ++i) h.step();
  GoalRequest cancel;
  cancel.goal_id = 1;
  cancel.cancel = true;
  h.mission->set_goal(cancel);
  const ControlStep out = h.step();
  EXPECT_EQ(out.state, MissionState::kIdle);
  EXPECT_EQ(out.tau, core::HullControl::Zero());
}

TEST(MissionController, AReplanStartsFromTheReferenceALeadAhead) {
  Harness h(0.0);
  h.config.replan_lead_s = 0.5;
  h.mission = std::make_unique<MissionController>(h.config, h.model, *h.worker);
  h.mission->on_new_plan([&h](const PlanUpdate& p) { h.plans.push_back(p); });
  h.see_open_water();
  h.goal(1, 80.0, 30.0);
  for (int i = 0; i < 100; ++i) h.step();
  // An obstacle right on the path ahead makes the worker replan.
  CloudInput block;
  for (double dx = -1.0; dx <= 1.0; dx += 0.25) {
    for (double dy = -1.0; dy <= 1.0; dy += 0.25) block.points_m.emplace_back(h.x(0) + 15.0 + dx, 30.0 + dy);
  }
  block.observed_region_m = {{0, 0}, {120, 0}, {120, 60}, {0, 60}};
  const Trajectory old_ref = h.mission->plan()->tracked();
  const double old_start = h.mission->plan()->start_time_s;
  // A few clouds make the cells occupied (log-odds).
  double t_request = 0.0;
  ControlStep out;
  for (int i = 0; i < 5 && h.plans.size() < 2; ++i) {
    h.worker->add_cloud(block);
    t_request = h.t;
    out = h.step();
  }
  ASSERT_EQ(h.plans.size(), 2u);
  EXPECT_EQ(h.plans[1].trigger, "obstacle on path");
  EXPECT_EQ(out.state, MissionState::kReplanning);
  // The PlanStart was set on the step before: lead ahead of that step's time.
  EXPECT_NEAR(h.plans[1].start_time_s, t_request - 0.1 + 0.5, 1e-6);
  const TrajectoryPoint from = h.plans[1].tracked().front();
  const TrajectoryPoint expected = sample_trajectory(old_ref, h.plans[1].start_time_s - old_start);
  EXPECT_NEAR(from.x_m, expected.x_m, 0.05);
  EXPECT_NEAR(from.y_m, expected.y_m, 0.05);
  // It takes over at its start time (the first step at or after it), not before.
  EXPECT_EQ(out.plan_id, h.plans[0].plan_id);
  double took_over_at = -1.0;
  for (int i = 0; i < 20 && took_over_at < 0.0; ++i) {
    const double t = h.t;
    if (h.step().plan_id == h.plans[1].plan_id) took_over_at = t;
  }
  EXPECT_GE(took_over_at, h.plans[1].start_time_s - 1e-6);
  EXPECT_LT(took_over_at, h.plans[1].start_time_s + 0.1 + 1e-6);
}

}  // namespace
}  // namespace tandem::usv

namespace tandem::usv {
namespace {

// Thrust lost for 3 s (a partition: the commands do not arrive) leaves the
// hull far behind its timed reference: the reference waits at the nearest
// point behind it, so the tracker is not sent after where it ran on to.
TEST(MissionController, TheReferenceWaitsForAHullThatFellFarBehind) {
  Harness h(0.0);
  h.see_open_water();
  h.goal(1, 110.0, 30.0);
  for (int i = 0; i < 100; ++i) h.step();
  ASSERT_EQ(h.mission->reference_waits(), 0u);
  // 3 s during which the controller computes commands nobody receives.
  for (int i = 0; i < 30; ++i) {
    h.worker->update_vessel({h.x(0), h.x(1), h.x(2)}, h.x(3));
    h.worker->step();
    h.mission->step(h.x, h.t, h.t);
    for (int k = 0; k < 10; ++k) h.x = h.model.step(h.x, core::HullControl::Zero(), 0.01);
    h.t += 0.1;
  }
  const ControlStep back = h.step();
  EXPECT_GE(h.mission->reference_waits(), 1u);
  EXPECT_LT(back.tracking_error_m, 1.0) << "measured against the reference that waited";
}

}  // namespace
}  // namespace tandem::usv
