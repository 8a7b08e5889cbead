// Which goal usv_node takes (GoalArbiter), what it keeps across restarts
// (StateFile), and how plans go out on the plan topic (PlanMessages, plan ids
// and triggers from the PlanningWorker).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "usv_node/goal_arbiter.hpp"
#include "usv_node/planning_worker.hpp"
#include "usv_node/state_file.hpp"
#include "usv_node/usv_messages.hpp"

namespace tandem::usv {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000'000;  // ns, a Unix time
constexpr std::int64_t kSecond = 1'000'000'000;

StampedGoal goal_at(std::int64_t stamp_ns, std::uint32_t id, double x, bool cancel = false) {
  StampedGoal g;
  g.stamp_ns = static_cast<std::uint64_t>(stamp_ns);
  g.source = "test";
  g.request.goal_id = id;
  g.request.goal.pose = {x, 50.0, 0.0};
  g.request.cancel = cancel;
  return g;
}

TEST(GoalArbiter, AGoalMovedUnderTheSameIdIsTakenAsANewGoal) {
  GoalArbiter arbiter{GoalLimits{}};
  ASSERT_EQ(arbiter.offer(goal_at(kNow - 10 * kSecond, 100, 60.0), kNow).verdict, GoalVerdict::kTake);
  // The same id, a new position and a new stamp: never accepted and ignored.
  EXPECT_EQ(arbiter.offer(goal_at(kNow - 5 * kSecond, 100, 70.0), kNow).verdict, GoalVerdict::kTake);
  EXPECT_EQ(arbiter.held()->request.goal.pose.x_m, 70.0);
}

TEST(GoalArbiter, TheSampleHeldDeliveredAgainIsARepetition) {
  GoalArbiter arbiter{GoalLimits{}};
  const StampedGoal g = goal_at(kNow - kSecond, 7, 60.0);
  ASSERT_EQ(arbiter.offer(g, kNow).verdict, GoalVerdict::kTake);
  EXPECT_EQ(arbiter.offer(g, kNow + kSecond).verdict, GoalVerdict::kRepeat);
  // Other content under the same stamp is not a repetition, and not newer.
  const GoalDecision d = arbiter.offer(goal_at(kNow - kSecond, 7, 61.0), kNow);
  EXPECT_EQ(d.verdict, GoalVerdict::kRefuse);
  EXPECT_STREQ(d.reason, "not_newer");
}

// A restart with an old and a new goal latched by two writers: whichever
// the network delivers first, the node ends on the newer.
TEST(GoalArbiter, TheNewestGoalWinsInEitherOrderOfArrival) {
  const StampedGoal old_goal = goal_at(kNow - 60 * kSecond, 1, 60.0);
  const StampedGoal new_goal = goal_at(kNow - 2 * kSecond, 100, 70.0);
  for (const bool old_first : {true, false}) {
    SCOPED_TRACE(old_first ? "old first" : "new first");
    GoalArbiter arbiter{GoalLimits{}};
    arbiter.offer(old_first ? old_goal : new_goal, kNow);
    const GoalDecision second = arbiter.offer(old_first ? new_goal : old_goal, kNow);
    EXPECT_EQ(second.verdict, old_first ? GoalVerdict::kTake : GoalVerdict::kRefuse);
    EXPECT_EQ(arbiter.held()->request.goal_id, 100u);
  }
}

TEST(GoalArbiter, ACancelStaysTheLastWordOverOlderGoals) {
  GoalArbiter arbiter{GoalLimits{}};
  arbiter.offer(goal_at(kNow - 30 * kSecond, 1, 60.0), kNow);
  ASSERT_EQ(arbiter.offer(goal_at(kNow - 10 * kSecond, 1, 60.0, true), kNow).verdict, GoalVerdict::kTake);
  EXPECT_EQ(arbiter.offer(goal_at(kNow - 30 * kSecond, 1, 60.0), kNow).verdict, GoalVerdict::kRefuse);
  EXPECT_TRUE(arbiter.held()->request.cancel);
  // A newer goal after the cancel is taken.
  EXPECT_EQ(arbiter.offer(goal_at(kNow - kSecond, 2, 80.0), kNow).verdict, GoalVerdict::kTake);
}

// What a restarted node restored from its state file rules out older goals.
TEST(GoalArbiter, AGoalHeldBeforeARestartRulesOutOlderOnes) {
  GoalArbiter arbiter{GoalLimits{}, goal_at(kNow - 10 * kSecond, 100, 70.0, true)};
  const GoalDecision d = arbiter.offer(goal_at(kNow - 100 * kSecond, 1, 60.0), kNow);
  EXPECT_EQ(d.verdict, GoalVerdict::kRefuse);
  EXPECT_STREQ(d.reason, "not_newer");
  EXPECT_EQ(arbiter.offer(goal_at(kNow - 10 * kSecond, 100, 70.0, true), kNow).verdict, GoalVerdict::kRepeat);
}

TEST(GoalArbiter, GoalsStampedFarFromTheClockAreRefusedWithAReason) {
  GoalLimits limits;
  limits.max_future_s = 2.0;
  limits.max_age_s = 600.0;
  GoalArbiter arbiter{limits};
  EXPECT_STREQ(arbiter.offer(goal_at(kNow + 3 * kSecond, 1, 60.0), kNow).reason, "future");
  EXPECT_STREQ(arbiter.offer(goal_at(kNow - 601 * kSecond, 1, 60.0), kNow).reason, "stale");
  EXPECT_STREQ(arbiter.offer(goal_at(0, 1, 60.0), kNow).reason, "stale");
  EXPECT_FALSE(arbiter.held().has_value());
  // Within the bounds: taken.
  EXPECT_EQ(arbiter.offer(goal_at(kNow + kSecond, 1, 60.0), kNow).verdict, GoalVerdict::kTake);
  limits.max_age_s = 0.0;  // no limit
  EXPECT_EQ(GoalArbiter{limits}.offer(goal_at(1, 1, 60.0), kNow).verdict, GoalVerdict::kTake);
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml")).string();
}

TEST(StateFile, KeepsTheGoalHeldAndTheNextPlanIdWholeAcrossARestart) {
  const std::string path = temp_file("usv_state");
  const StateFile file(path);
  EXPECT_FALSE(file.load().has_value());  // a first start
  PersistedState state;
  state.next_plan_id = 42;
  state.goal = goal_at(kNow, 100, 70.125, true);
  state.goal->request.goal.heading_free = true;
  state.goal->request.cruise_speed_mps = 1.3;
  ASSERT_TRUE(file.save(state));
  const auto loaded = StateFile(path).load();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->next_plan_id, 42u);
  ASSERT_TRUE(loaded->goal.has_value());
  EXPECT_EQ(loaded->goal->stamp_ns, state.goal->stamp_ns);
  EXPECT_EQ(loaded->goal->source, "test");
  EXPECT_TRUE(same_request(loaded->goal->request, state.goal->request));
  std::filesystem::remove(path);
}

TEST(StateFile, ItsFolderIsMadeWhenMissing) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("usv_state_folder_" + std::to_string(::getpid())) / "deeper";
  const StateFile file((folder / "state.yaml").string());
  PersistedState state;
  state.next_plan_id = 7;
  ASSERT_TRUE(file.save(state));
  ASSERT_TRUE(file.load().has_value());
  EXPECT_EQ(file.load()->next_plan_id, 7u);
  std::filesystem::remove_all(folder.parent_path());
}

TEST(StateFile, AnUnreadableFileIsAnErrorNotAFirstStart) {
  const std::string path = temp_file("usv_state_bad");
  std::ofstream(path) << "next_plan_id: [not, a, number]\n";
  EXPECT_THROW(StateFile(path).load(), std::runtime_error);
  std::filesystem::remove(path);
}

PlanUpdate found_plan(std::uint32_t id) {
  PlanUpdate u;
  u.plan_id = id;
  u.goal_id = 9;
  u.trigger = "new goal";
  u.result.status = PlanStatus::kSuccess;
  u.result.trajectory.resize(3);
  return u;
}

TEST(PlanMessages, APlanWhoseOptimisationFailedStillGoesOutAsAPair) {
  PlanMessages messages;
  PlanUpdate u = found_plan(5);
  u.optimised.emplace();
  u.optimised->status = OptimiserStatus::kInfeasible;
  u.optimised->reason = "no feasible trajectory";
  const auto& out = messages.of(u);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].kind(), msg::TRAJECTORY_KIND_INITIAL);
  EXPECT_EQ(out[0].points().size(), 3u);
  EXPECT_EQ(out[1].kind(), msg::TRAJECTORY_KIND_OPTIMISED);
  EXPECT_EQ(out[1].plan_id(), 5u);
  EXPECT_TRUE(out[1].points().empty());
  EXPECT_EQ(out[1].solver_status().rfind("not_optimised: ", 0), 0u) << out[1].solver_status();
}

TEST(PlanMessages, APlanReplacedBeforeItsOptimiserFinishedHasItsPairClosed) {
  PlanMessages messages;
  PlanUpdate first = found_plan(1);
  first.optimisation_pending = true;
  ASSERT_EQ(messages.of(first).size(), 1u);  // the initial trajectory, the optimiser at work
  PlanUpdate second = found_plan(2);
  second.optimisation_pending = true;
  const auto& out = messages.of(second);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].plan_id(), 1u);
  EXPECT_EQ(out[0].kind(), msg::TRAJECTORY_KIND_OPTIMISED);
  EXPECT_EQ(out[0].solver_status(), "not_optimised: superseded by plan 2");
  EXPECT_EQ(out[1].plan_id(), 2u);
  EXPECT_EQ(out[1].kind(), msg::TRAJECTORY_KIND_INITIAL);
  // Its optimised trajectory then closes plan 2's pair.
  second.optimisation_pending = false;
  second.optimised.emplace();
  second.optimised->status = OptimiserStatus::kSuccess;
  second.optimised->trajectory.resize(4);
  const auto& done = messages.of(second);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].kind(), msg::TRAJECTORY_KIND_OPTIMISED);
  EXPECT_EQ(done[0].points().size(), 4u);
}

TEST(PlanMessages, ACancelIsAnEmptyPairWithoutAPlanId) {
  PlanMessages messages;
  const auto& out = messages.cancelled(12);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& m : out) {
    EXPECT_EQ(m.plan_id(), 0u);
    EXPECT_EQ(m.goal_id(), 12u);
    EXPECT_TRUE(m.points().empty());
    EXPECT_EQ(m.solver_status(), "cancelled");
  }
}

PlanningWorkerConfig open_water() {
  PlanningWorkerConfig c;
  c.area = {0.0, 100.0, 0.0, 60.0};
  c.optimise = false;
  return c;
}

PlanGoal goal_xy(double x, double y) {
  PlanGoal g;
  g.pose = {x, y, 0.0};
  g.heading_free = true;
  g.tolerance_m = 2.0;
  return g;
}

// A block of points around (x, y), and the region it was seen in.
CloudInput block_at(double x, double y, bool present) {
  CloudInput c;
  if (present) {
    for (double dx = -3.0; dx <= 3.0; dx += 0.25) {
      for (double dy = -3.0; dy <= 3.0; dy += 0.25) c.points_m.emplace_back(x + dx, y + dy);
    }
  }
  c.observed_region_m = {{x - 10, y - 10}, {x + 10, y - 10}, {x + 10, y + 10}, {x - 10, y + 10}};
  return c;
}

// Failed attempts take no plan id, so the ids published have no gaps; the
// first plan found for a goal says "new goal", whatever woke the worker.
TEST(PlanningWorker, PlanIdsHaveNoGapsAndTheFirstPlanOfAGoalSaysNewGoal) {
  const core::OtterModel model;
  auto worker = PlanningWorker::synchronous(open_water(), model);
  worker->set_next_plan_id(41);  // as restored from a state file
  worker->update_vessel({10.0, 30.0, 0.0}, 0.0);
  worker->add_cloud(block_at(70.0, 30.0, true));
  worker->set_goal(1, goal_xy(70.0, 30.0));  // inside the block: the planner refuses it
  worker->step();
  auto failed = worker->take_plan();
  ASSERT_TRUE(failed.has_value());
  ASSERT_FALSE(failed->result.ok());
  EXPECT_EQ(failed->plan_id, 0u);
  // The block is seen gone: the map changed after a failed attempt.
  worker->add_cloud(block_at(70.0, 30.0, false));
  worker->step();
  auto found = worker->take_plan();
  ASSERT_TRUE(found.has_value());
  ASSERT_TRUE(found->result.ok()) << found->result.reason;
  EXPECT_EQ(found->plan_id, 41u);
  EXPECT_EQ(found->trigger, "new goal");
  EXPECT_EQ(worker->next_plan_id(), 42u);
}

}  // namespace
}  // namespace tandem::usv
