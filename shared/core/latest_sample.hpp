// The newest sample of a stream (a vessel state, say), handed from a
// middleware callback to a control loop, with the two ways a loop paces
// itself on it:
//  - wall time: take the newest whenever the loop ticks; it is fresh while
//    younger than a timeout;
//  - simulated time (lockstep): wait for the next sample, one loop step per
//    sample, and answer exactly that one.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

#include "shared/core/shutdown.hpp"

namespace tandem::core {

template <class T>
class LatestSample {
 public:
  using Steady = std::chrono::steady_clock;

  struct Taken {
    std::optional<T> value;      // the newest sample (empty before the first)
    bool fresh = false;          // new since the last take (sim) / young enough (wall)
    std::uint64_t stamp_ns = 0;  // its stamp
  };

  // From the producer (any thread).
  void put(const T& value, std::uint64_t stamp_ns) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      value_ = value;
      stamp_ns_ = stamp_ns;
      received_ = Steady::now();
      ++count_;
    }
    arrived_.notify_all();
  }

  // Wall time: the newest, fresh while younger than `timeout`.
  Taken take_newest(std::chrono::duration<double> timeout) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {value_, value_ && Steady::now() - received_ < timeout, stamp_ns_};
  }

  // Simulated time: waits up to `wait` for a sample newer than the last one
  // taken this way (or a stop request); fresh when one came.
  Taken take_next(std::chrono::duration<double> wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_.wait_for(lock, wait, [&] { return stamp_ns_ > handled_ns_ || Shutdown::requested(); });
    const bool fresh = stamp_ns_ > handled_ns_;
    handled_ns_ = stamp_ns_;
    return {value_, fresh, stamp_ns_};
  }

  std::uint64_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::optional<T> value_;
  std::uint64_t stamp_ns_ = 0;
  std::uint64_t handled_ns_ = 0;
  Steady::time_point received_;
  std::uint64_t count_ = 0;
};

}  // namespace tandem::core
