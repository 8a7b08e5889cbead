#include "shared/dds/mission_clock.hpp"

namespace tandem::dds {

namespace {
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

MissionClock::MissionClock(Participant& participant)
    : reader_(participant, topics::kClock,
              [this](const msg::Clock& c, const eprosima::fastdds::dds::SampleInfo&) { on_clock(c); }) {}

void MissionClock::on_clock(const msg::Clock& clock) {
  const auto stamp = static_cast<std::int64_t>(clock.header().stamp_ns());
  if (stamp < last_stamp_ns_.load()) return;  // never run backwards
  real_time_factor_.store(clock.paused() ? 0.0 : clock.real_time_factor());
  received_steady_ns_.store(steady_ns());
  last_stamp_ns_.store(stamp);
}

std::int64_t MissionClock::now_ns() const {
  const std::int64_t stamp = last_stamp_ns_.load();
  if (stamp == 0) return 0;
  const double elapsed = static_cast<double>(steady_ns() - received_steady_ns_.load());
  return stamp + static_cast<std::int64_t>(elapsed * real_time_factor_.load());
}

}  // namespace tandem::dds
