// Time, injected: code that needs "now" takes a Clock, so tests and the
// in-process experiment runner can drive time themselves.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace tandem::core {

class Clock {
 public:
  virtual ~Clock() = default;
  // Nanoseconds since the clock's epoch (Unix epoch for the system clock).
  virtual std::int64_t now_ns() const = 0;
  double now_s() const { return static_cast<double>(now_ns()) * 1e-9; }
};

// Wall-clock time, comparable between processes on one machine (and between
// machines that synchronise their clocks).
class SystemClock final : public Clock {
 public:
  std::int64_t now_ns() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
};

// A clock that moves only when told to.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}
  std::int64_t now_ns() const override { return now_ns_.load(); }
  void set_ns(std::int64_t t_ns) { now_ns_.store(t_ns); }

 private:
  std::atomic<std::int64_t> now_ns_;
};

inline std::int64_t seconds_to_ns(double seconds) { return static_cast<std::int64_t>(seconds * 1e9); }

}  // namespace tandem::core
