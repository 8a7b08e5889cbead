// Periodic work, on simulated or steady time.
//
// Schedule answers "is it due?" for a clock the caller owns (simulated
// seconds, or steady seconds since a start). Ticker is the fixed-rate loop
// of a node on the steady clock: it sleeps until the next beat and wakes
// early on SIGINT / SIGTERM. Deadline is a node's --run-for.
#pragma once

#include <chrono>

#include "shared/core/shutdown.hpp"

namespace tandem::core {

using SteadyClock = std::chrono::steady_clock;

// Seconds as a steady-clock duration.
inline SteadyClock::duration steady_seconds(double seconds) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(seconds));
}

// Due at t = 0 and then every `period_s` (0 or less: never). A caller that
// fell behind gets one due, not a burst.
class Schedule {
 public:
  explicit Schedule(double period_s) : period_s_(period_s) {}
  bool due(double t_s) {
    if (period_s_ <= 0.0 || t_s + 1e-9 < next_s_) return false;
    next_s_ += period_s_;
    if (next_s_ <= t_s) next_s_ = t_s + period_s_;
    return true;
  }

 private:
  double period_s_;
  double next_s_ = 0.0;
};

// Seconds on the steady clock since construction.
class Stopwatch {
 public:
  Stopwatch() : start_(SteadyClock::now()) {}
  double elapsed_s() const { return std::chrono::duration<double>(SteadyClock::now() - start_).count(); }

 private:
  SteadyClock::time_point start_;
};

// A fixed-rate beat: wait() sleeps until the next beat (a late caller keeps
// the phase, it does not drift) and returns false once a stop was requested.
class Ticker {
 public:
  explicit Ticker(double period_s) : period_(steady_seconds(period_s)), next_(SteadyClock::now()) {}
  bool wait() {
    next_ += period_;
    return !Shutdown::wait_for(next_ - SteadyClock::now());
  }
  // The time the next wait() ends.
  SteadyClock::time_point due() const { return next_ + period_; }

 private:
  SteadyClock::duration period_;
  SteadyClock::time_point next_;
};

// A node's --run-for: passed() once `run_for_s` steady seconds have gone by
// since construction (0: never).
class Deadline {
 public:
  explicit Deadline(double run_for_s) : run_for_s_(run_for_s) {}
  bool passed() const { return run_for_s_ > 0.0 && watch_.elapsed_s() >= run_for_s_; }

 private:
  double run_for_s_;
  Stopwatch watch_;
};

}  // namespace tandem::core
