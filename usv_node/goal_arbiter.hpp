// Which MissionGoal usv_node takes. Several writers may hold goals on the
// goal topic (the scenario, an operator's tool, a web page), each latched
// for late joiners, and the node may restart at any time: the rules here
// make the outcome independent of which sample the network delivers first.
//
//  - The newest wins: a goal (or a cancel) is taken only when its stamp is
//    newer than the stamp of the one the node holds, whoever wrote it. A
//    restarted node that restored what it held (GoalStateFile) therefore
//    never goes back to an older goal, and a cancel stays the last word.
//  - A repetition changes nothing: the sample the node holds, delivered
//    again (a late joiner's history, a reconnect), is recognised and ignored.
//  - A goal whose content changed under the id the node holds carries a newer
//    stamp and is taken: it is planned as a new goal, never accepted and
//    ignored.
//  - The clock bounds it: a goal stamped further ahead of the node's clock
//    than max_future_s is refused ("future": clocks apart, or forged), one
//    older than max_age_s ("stale": an old latched goal nobody withdrew).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "usv_node/mission_controller.hpp"
#include "usv_node/operating_area.hpp"

namespace tandem::usv {

struct GoalLimits {
  double max_future_s = 2.0;  // stamped further ahead than this: refused
  double max_age_s = 3600.0;  // stamped longer ago than this: refused (0: no limit)
};

// A goal as it came off the network, with what the rules need.
struct StampedGoal {
  std::uint64_t stamp_ns = 0;  // the issuer's stamp (mission clock)
  std::string source;          // who issued it, for the logs
  GoalRequest request;
  std::optional<OperatingArea> area;  // the area it is sailed in (none: the node's configured one)
};

// Both name the same operating area (or both none).
bool same_area(const std::optional<OperatingArea>& a, const std::optional<OperatingArea>& b);

enum class GoalVerdict {
  kTake,    // newer than what the node holds: it becomes the goal (or cancel) in force
  kRepeat,  // the sample the node holds, again: nothing to do
  kRefuse,  // see GoalDecision::reason
};

struct GoalDecision {
  GoalVerdict verdict = GoalVerdict::kRefuse;
  const char* reason = nullptr;  // kRefuse: "not_newer", "future" or "stale"
};

class GoalArbiter {
 public:
  explicit GoalArbiter(GoalLimits limits, std::optional<StampedGoal> held = std::nullopt);

  // Applies the rules to `goal` at `now_ns` (the node's clock); a goal taken
  // becomes the one held.
  GoalDecision offer(const StampedGoal& goal, std::int64_t now_ns);

  const std::optional<StampedGoal>& held() const { return held_; }

  // Every reason offer() gives for a refusal.
  static const std::vector<std::string>& refusal_reasons();

 private:
  GoalLimits limits_;
  std::optional<StampedGoal> held_;
};

}  // namespace tandem::usv
