#include "usv_node/planning/path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::usv {
namespace {

TEST(Path, ArcGeometryFollowsTheFrameConvention) {
  // A quarter turn to starboard (heading rate > 0) from the origin heading
  // north ends R north and R east, heading east (psi = +pi/2).
  const double radius = 5.0;
  const Pose2 end = advance(Pose2{0, 0, 0}, 0.5 * kPi * radius, 1.0 / radius, Direction::kForward);
  EXPECT_NEAR(end.x_m, radius, 1e-12);
  EXPECT_NEAR(end.y_m, radius, 1e-12);
  EXPECT_NEAR(end.psi_rad, 0.5 * kPi, 1e-12);
  // Astern the hull moves along -heading.
  const Pose2 back = advance(Pose2{0, 0, 0}, 2.0, 0.0, Direction::kReverse);
  EXPECT_NEAR(back.x_m, -2.0, 1e-12);
  EXPECT_NEAR(back.psi_rad, 0.0, 1e-12);
}

TEST(Path, SegmentsChainAndMerge) {
  Path path;
  PathSegment a{Pose2{1, 2, 0.3}, 4.0, 0.1, Direction::kForward};
  path.append(a);
  PathSegment b{a.end(), 3.0, 0.1, Direction::kForward};  // continues a
  path.append(b);
  EXPECT_EQ(path.segments().size(), 1u);
  EXPECT_NEAR(path.length_m(), 7.0, 1e-12);
  PathSegment c{path.end(), 2.0, 0.0, Direction::kForward};
  path.append(c);
  EXPECT_EQ(path.segments().size(), 2u);
  EXPECT_NEAR(path.length_m(), 9.0, 1e-12);
  EXPECT_NEAR(path.max_curvature_1pm(), 0.1, 1e-12);
  EXPECT_EQ(path.direction_changes(), 0);
}

TEST(Path, PoseAtAndSampleAreConsistent) {
  Path path;
  PathSegment a{Pose2{0, 0, 0}, 10.0, 0.2, Direction::kForward};
  path.append(a);
  path.append(PathSegment{a.end(), 5.0, 0.0, Direction::kReverse, 0.0, Manoeuvre::kAstern});
  EXPECT_EQ(path.direction_changes(), 1);
  const auto poses = path.sample(0.1);
  EXPECT_NEAR(poses.front().x_m, 0.0, 1e-12);
  EXPECT_NEAR(distance_m(poses.back(), path.end()), 0.0, 1e-9);
  for (std::size_t i = 1; i < poses.size(); ++i) EXPECT_LE(distance_m(poses[i - 1], poses[i]), 0.1 + 1e-9);
  EXPECT_NEAR(distance_m(path.pose_at(10.0), a.end()), 0.0, 1e-9);
  EXPECT_NEAR(distance_m(path.pose_at(100.0), path.end()), 0.0, 1e-9);  // clamped
  double local = 0.0;
  EXPECT_EQ(path.segment_at(12.0, &local), 1u);
  EXPECT_NEAR(local, 2.0, 1e-12);
}

TEST(Path, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3.0 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(2.0 * kPi + 0.25), 0.25, 1e-12);
}

}  // namespace
}  // namespace tandem::usv
