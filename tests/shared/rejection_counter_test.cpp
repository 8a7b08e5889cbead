#include "shared/core/rejection_counter.hpp"

#include <gtest/gtest.h>

namespace tandem::core {
namespace {

TEST(RejectionCounter, CountsByReasonAndLogsTheFirstThenEveryHundredth) {
  RejectionCounter c;
  int logged = 0;
  for (int i = 0; i < 250; ++i) logged += c.count("stale") ? 1 : 0;
  EXPECT_TRUE(c.count("wrong_frame"));
  EXPECT_EQ(logged, 3);  // the 1st, 100th and 200th
  EXPECT_EQ(c.total(), 251u);
  EXPECT_EQ(c.summary(), "250 stale, 1 wrong_frame");
  EXPECT_EQ(RejectionCounter().summary(), "none");
}

TEST(RejectionCounter, KnownReasonsAreCountedFromZeroAndLeftOutOfTheSummaryUntilCounted) {
  RejectionCounter c({"stale", "future"});
  const auto zero = c.counts();
  ASSERT_EQ(zero.size(), 2u);
  EXPECT_EQ(zero.at("stale"), 0u);
  EXPECT_EQ(zero.at("future"), 0u);
  EXPECT_EQ(c.total(), 0u);
  EXPECT_EQ(c.summary(), "none");
  EXPECT_TRUE(c.count("future"));
  EXPECT_EQ(c.summary(), "1 future");
}

}  // namespace
}  // namespace tandem::core
