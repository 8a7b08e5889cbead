// What usv_node refuses: each kind of bad ObstacleCloud and MissionGoal has
// its own reason, and a good one passes.
#include "usv_node/input_validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tandem::usv {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000'000;  // ns
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Cloud {
  std::string frame = "world";
  std::uint64_t stamp_ns = kNow - 200'000'000;  // 0.2 s old
  std::vector<float> xyz{10.0f, 20.0f, -1.0f, 11.0f, 20.5f, -0.5f};
  const char* check(const InputLimits& limits = InputLimits()) const {
    return check_cloud(CloudView{frame, stamp_ns, xyz.data(), xyz.size()}, limits, OperatingArea(), kNow);
  }
};

TEST(CloudCheck, AcceptsAnOrdinaryCloud) {
  EXPECT_EQ(Cloud().check(), nullptr);
  Cloud empty;
  empty.xyz.clear();
  EXPECT_EQ(empty.check(), nullptr);  // nothing seen is news too (the observed region's misses)
  Cloud near_edge;
  near_edge.xyz = {-99.0f, 199.0f, 0.0f};  // outside the area, inside its margin
  EXPECT_EQ(near_edge.check(), nullptr);
}

TEST(CloudCheck, RefusesEachKindOfBadCloudWithItsReason) {
  Cloud frame;
  frame.frame = "camera";
  EXPECT_STREQ(frame.check(), "wrong_frame");
  Cloud ragged;
  ragged.xyz.push_back(1.0f);
  EXPECT_STREQ(ragged.check(), "malformed");
  Cloud nan;
  nan.xyz[4] = kNaN;
  EXPECT_STREQ(nan.check(), "non_finite");
  Cloud inf;
  inf.xyz[2] = -std::numeric_limits<float>::infinity();
  EXPECT_STREQ(inf.check(), "non_finite");
  Cloud far;
  far.xyz[0] = 5000.0f;
  EXPECT_STREQ(far.check(), "outside_area");
  Cloud huge;
  huge.xyz.assign(3 * 1'000'000, 1.0f);
  EXPECT_STREQ(huge.check(), "too_many_points");
  Cloud stale;
  stale.stamp_ns = kNow - 6'000'000'000;
  EXPECT_STREQ(stale.check(), "stale");
  Cloud future;
  future.stamp_ns = kNow + 2'000'000'000;
  EXPECT_STREQ(future.check(), "future");
  Cloud absurd;
  absurd.stamp_ns = std::numeric_limits<std::uint64_t>::max();
  EXPECT_STREQ(absurd.check(), "future");
  Cloud zero;
  zero.stamp_ns = 0;
  EXPECT_STREQ(zero.check(), "stale");
}

TEST(CloudCheck, LimitsComeFromTheConfiguration) {
  InputLimits tight;
  tight.max_cloud_points = 1;
  tight.max_cloud_age_s = 0.1;
  EXPECT_STREQ(Cloud().check(tight), "too_many_points");
  Cloud one;
  one.xyz.resize(3);
  EXPECT_STREQ(one.check(tight), "stale");
}

TEST(GoalCheck, RefusesGoalsOutsideTheAreaOrNotANumber) {
  const InputLimits limits;
  const OperatingArea area;  // 200 x 100 m
  EXPECT_EQ(check_goal("world", 150.0, 50.0, 0.0, 2.0, 1.5, limits, area), nullptr);
  EXPECT_STREQ(check_goal("world", 250.0, 50.0, 0.0, 2.0, 1.5, limits, area), "outside_area");
  EXPECT_STREQ(check_goal("world", 150.0, -0.5, 0.0, 2.0, 1.5, limits, area), "outside_area");
  EXPECT_STREQ(check_goal("world", std::nan(""), 50.0, 0.0, 2.0, 1.5, limits, area), "non_finite");
  EXPECT_STREQ(check_goal("world", 150.0, 50.0, 0.0, 2.0, std::numeric_limits<double>::infinity(), limits, area),
               "non_finite");
  EXPECT_STREQ(check_goal("body", 150.0, 50.0, 0.0, 2.0, 1.5, limits, area), "wrong_frame");
}

TEST(AreaCheck, AGoalsAreaMustBeARealRectangleWithinTheMemoryLimit) {
  EXPECT_EQ(check_area({0, 400, 0, 150}, 40e6, 2e9), nullptr);
  EXPECT_STREQ(check_area({0, 0, 0, 150}, 0, 2e9), "bad_area");
  EXPECT_STREQ(check_area({10, 5, 0, 150}, 0, 2e9), "bad_area");
  EXPECT_STREQ(check_area({0, std::nan(""), 0, 150}, 0, 2e9), "bad_area");
  EXPECT_STREQ(check_area({0, 10000, 0, 10000}, 4e12, 2e9), "area_too_large");
  EXPECT_STREQ(check_area({0, 10, 0, 10}, std::nan(""), 2e9), "area_too_large");
}

}  // namespace
}  // namespace tandem::usv
