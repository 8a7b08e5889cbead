#include "sim/range_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::sim {
namespace {

Obstacle block(double x, double y, double size, double height) {
  Obstacle o;
  o.footprint_m = box_footprint(Eigen::Vector2d(x, y), size, size, 0.0);
  o.height_m = height;
  return o;
}

RangeSensorConfig noiseless() {
  RangeSensorConfig c;
  c.range_noise_stddev_m = 0.0;
  c.forward_offset_m = 0.0;
  c.beams = 181;
  c.field_of_view_rad = M_PI;
  return c;
}

int beam_towards(const RangeScanData& scan, double world_angle) {
  return static_cast<int>(
      std::lround((world_angle - scan.heading_rad - scan.angle_min_rad) / scan.angle_increment_rad));
}

TEST(RangeSensor, SeesTheNearObstacleAndNotTheOneBehindIt) {
  World w;
  w.obstacles = {block(10, 0, 2, 3), block(20, 0, 2, 3)};  // the far one hides behind
  RangeSensor sensor(noiseless(), 1);
  const auto scan = sensor.scan(w.at(0.0), core::HullState::Zero());
  const int ahead = beam_towards(scan, 0.0);
  EXPECT_NEAR(scan.ranges_m[ahead], 9.0, 1e-5);
  // Nothing of the far block is seen: every return is at the near one's range.
  for (float r : scan.ranges_m) {
    if (std::isfinite(r)) {
      EXPECT_LT(r, 11.0);
    }
  }
}

TEST(RangeSensor, LowObstaclesAndFarOnesAreNotSeen) {
  World w;
  w.obstacles = {block(10, 0, 2, 0.5), block(0, 60, 4, 3)};  // below the sensor; beyond range
  RangeSensor sensor(noiseless(), 1);
  const auto scan = sensor.scan(w.at(0.0), core::HullState::Zero());
  for (float r : scan.ranges_m) EXPECT_TRUE(std::isinf(r));
}

TEST(RangeSensor, BeamsTurnWithTheHull) {
  World w;
  w.obstacles = {block(0, 10, 2, 3)};  // to the east
  RangeSensor sensor(noiseless(), 1);
  core::HullState x = core::HullState::Zero();
  x(2) = M_PI / 2;  // facing east
  const auto scan = sensor.scan(w.at(0.0), x);
  EXPECT_NEAR(scan.ranges_m[beam_towards(scan, M_PI / 2)], 9.0, 1e-5);
  EXPECT_NEAR(scan.heading_rad, M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace tandem::sim
