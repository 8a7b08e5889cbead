// A message's stamp against the receiver's clock: how usv_node checks goals
// and otter_bridge thrust commands (docs/contract.md, "Time base").
#pragma once

#include <cstdint>

namespace tandem::core {

// nullptr when `stamp_ns` lies within [now - max_age_s, now + max_future_s],
// else "future" or "stale" (max_age_s <= 0: no age limit). Compared as
// doubles: a stamp from a hostile peer may be any 64-bit value.
inline const char* check_stamp(std::uint64_t stamp_ns, std::int64_t now_ns, double max_age_s, double max_future_s) {
  const double age_s = (static_cast<double>(now_ns) - static_cast<double>(stamp_ns)) * 1e-9;
  if (age_s < -max_future_s) return "future";
  if (max_age_s > 0.0 && age_s > max_age_s) return "stale";
  return nullptr;
}

}  // namespace tandem::core
