#include "shared/core/stamp_check.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace tandem::core {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000'000;  // ns
constexpr std::int64_t kMs = 1'000'000;

TEST(StampCheck, AStampWithinTheBoundsPasses) {
  EXPECT_EQ(check_stamp(kNow, kNow, 0.5, 1.0), nullptr);
  EXPECT_EQ(check_stamp(kNow - 499 * kMs, kNow, 0.5, 1.0), nullptr);
  EXPECT_EQ(check_stamp(kNow + 999 * kMs, kNow, 0.5, 1.0), nullptr);
}

TEST(StampCheck, FarAheadIsFutureAndTooOldIsStale) {
  EXPECT_STREQ(check_stamp(kNow + 1001 * kMs, kNow, 0.5, 1.0), "future");
  EXPECT_STREQ(check_stamp(kNow - 501 * kMs, kNow, 0.5, 1.0), "stale");
  EXPECT_STREQ(check_stamp(0, kNow, 0.5, 1.0), "stale");
  EXPECT_STREQ(check_stamp(std::numeric_limits<std::uint64_t>::max(), kNow, 0.5, 1.0), "future");
}

TEST(StampCheck, NoAgeLimitWhenItIsZero) { EXPECT_EQ(check_stamp(1, kNow, 0.0, 1.0), nullptr); }

}  // namespace
}  // namespace tandem::core
