// The mission clock as the simulator (or a hardware time source) publishes
// it on tandem/clock. A node configured with `time_source: sim` reads time
// from here instead of its wall clock, so it runs on simulated time: faster
// than real time, or in lockstep with the simulator.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

#include "shared/core/clock.hpp"
#include "shared/dds/reader.hpp"

namespace tandem::dds {

class MissionClock final : public core::Clock {
 public:
  explicit MissionClock(Participant& participant);

  // The last published mission time, advanced by the wall time since it
  // arrived times the published real-time factor (0 in lockstep: time moves
  // only with the simulator). 0 until the first Clock arrives.
  std::int64_t now_ns() const override;

 private:
  void on_clock(const msg::Clock& clock);

  std::atomic<std::int64_t> last_stamp_ns_{0};
  std::atomic<std::int64_t> received_steady_ns_{0};
  std::atomic<double> real_time_factor_{0.0};
  Reader<msg::Clock> reader_;
};

}  // namespace tandem::dds
