// Refusals counted by reason: what a node refuses from the network (clouds,
// goals, camera frames) is counted per reason, reported in its NodeStatus
// and summary, and logged (the first of each reason, then every hundredth).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace tandem::core {

// Safe to count from DDS callbacks and read from the node's loop.
class RejectionCounter {
 public:
  RejectionCounter() = default;
  // With every reason the node can give counted from the start at zero, so
  // that its NodeStatus shows each counter before the first refusal.
  explicit RejectionCounter(const std::vector<std::string>& reasons);
  // Counts one; true when this one should be logged (the first of its
  // reason, then every hundredth).
  bool count(const std::string& reason);
  std::map<std::string, std::uint64_t> counts() const;
  std::uint64_t total() const;
  // "3 stale, 1 wrong_frame" (or "none"); reasons at zero are left out.
  std::string summary() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::uint64_t> counts_;
};

}  // namespace tandem::core
