// What usv_node keeps across its own restarts, in a small YAML file
// (`state_file` in its configuration; none when empty): the goal (or cancel)
// it held, so that a restarted node never takes an older one (GoalArbiter),
// and the next plan id, so that plan ids keep increasing. The file is
// rewritten whole (a temporary file, then a rename) whenever either changes;
// its folder is made when missing.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "usv_node/goal_arbiter.hpp"

namespace tandem::usv {

struct PersistedState {
  std::uint32_t next_plan_id = 1;
  // The goal held, when it was taken on the wall clock (a simulation's goals
  // are stamped on that simulation's clock, and mean nothing to the next one).
  std::optional<StampedGoal> goal;
};

class StateFile {
 public:
  explicit StateFile(std::string path) : path_(std::move(path)) {}

  // The state written last; nullopt when there is no file (a first start).
  // Throws std::runtime_error when the file exists but cannot be read.
  std::optional<PersistedState> load() const;
  // False (and a warning in the log) when the file cannot be written.
  bool save(const PersistedState& state) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  mutable std::atomic<bool> warned_{false};  // a failed write is logged once
};

}  // namespace tandem::usv
