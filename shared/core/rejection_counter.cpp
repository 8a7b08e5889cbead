#include "shared/core/rejection_counter.hpp"

namespace tandem::core {

RejectionCounter::RejectionCounter(const std::vector<std::string>& reasons) {
  for (const auto& reason : reasons) counts_[reason] = 0;
}

bool RejectionCounter::count(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t n = ++counts_[reason];
  return n == 1 || n % 100 == 0;
}

std::map<std::string, std::uint64_t> RejectionCounter::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::uint64_t RejectionCounter::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& [reason, c] : counts_) n += c;
  return n;
}

std::string RejectionCounter::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  for (const auto& [reason, c] : counts_) {
    if (c > 0) out += (out.empty() ? "" : ", ") + std::to_string(c) + " " + reason;
  }
  return out.empty() ? "none" : out;
}

}  // namespace tandem::core
