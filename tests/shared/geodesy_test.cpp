#include "shared/core/geodesy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

namespace tandem::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// --- The exact reference: WGS-84 geodetic -> ECEF -> local ENU -------------
// (standard closed forms, e.g. Bowring / Hofmann-Wellenhof; height 0: points
// on the ellipsoid, i.e. the sea surface).
struct Ecef {
  double x, y, z;
};

Ecef geodetic_to_ecef(double lat_deg, double lon_deg) {
  const double e2 = kWgs84Flattening * (2.0 - kWgs84Flattening);
  const double lat = lat_deg * kDeg;
  const double lon = lon_deg * kDeg;
  const double n = kWgs84SemiMajorAxisM / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  return Ecef{n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
              n * (1.0 - e2) * std::sin(lat)};
}

// Horizontal (north, east) components of the ENU vector from the origin to p.
LocalPoint exact_enu(const GeodeticPoint& origin, const GeodeticPoint& p) {
  const Ecef o = geodetic_to_ecef(origin.lat_deg, origin.lon_deg);
  const Ecef q = geodetic_to_ecef(p.lat_deg, p.lon_deg);
  const double dx = q.x - o.x, dy = q.y - o.y, dz = q.z - o.z;
  const double lat = origin.lat_deg * kDeg, lon = origin.lon_deg * kDeg;
  const double east = -std::sin(lon) * dx + std::cos(lon) * dy;
  const double north = -std::sin(lat) * std::cos(lon) * dx - std::sin(lat) * std::sin(lon) * dy +
                       std::cos(lat) * dz;
  return LocalPoint{north, east};
}

// Largest horizontal distance between the flat frame's local coordinates and
// the exact ENU ones over the rectangle [n0, n1] x [e0, e1] (local metres),
// sampled every `step_m`.
double max_error_m(double lat0_deg, double lon0_deg, double n0, double n1, double e0, double e1,
                   double step_m) {
  const LocalGeodeticFrame frame(lat0_deg, lon0_deg);
  double worst = 0.0;
  for (double n = n0; n <= n1 + 1e-9; n += step_m) {
    for (double e = e0; e <= e1 + 1e-9; e += step_m) {
      const GeodeticPoint g = frame.to_geodetic(LocalPoint{n, e});
      const LocalPoint exact = exact_enu(frame.origin(), g);
      worst = std::max(worst, std::hypot(exact.north_m - n, exact.east_m - e));
    }
  }
  return worst;
}

// The same over a rectangle centred on the origin.
double max_error_m(double lat0_deg, double lon0_deg, double half_north_m, double half_east_m,
                   double step_m) {
  return max_error_m(lat0_deg, lon0_deg, -half_north_m, half_north_m, -half_east_m, half_east_m,
                     step_m);
}

TEST(Geodesy, Wgs84RadiiMatchPublishedValues) {
  // Equator: M = a (1 - e^2) = 6 335 439.327 m, N = a. Pole: M = N = a^2 / b
  // = 6 399 593.626 m (NIMA TR8350.2, Table 3.x / standard references).
  EXPECT_NEAR(wgs84_meridian_radius_m(0.0), 6335439.327, 1e-3);
  EXPECT_NEAR(wgs84_prime_vertical_radius_m(0.0), 6378137.0, 1e-6);
  EXPECT_NEAR(wgs84_meridian_radius_m(90.0), 6399593.626, 1e-3);
  EXPECT_NEAR(wgs84_prime_vertical_radius_m(90.0), 6399593.626, 1e-3);
}

TEST(Geodesy, DegreeOfLatitudeMatchesTheStandardSeries) {
  // Length of one degree of latitude on WGS-84, the standard series
  // 111132.954 - 559.822 cos(2 lat) + 1.175 cos(4 lat) m (accurate to about
  // 1 cm): 110574.28 m at the equator, 111131.78 m at 45 deg.
  for (const double lat0 : {0.0, 45.0, 63.44}) {
    const LocalGeodeticFrame frame(lat0, 0.0);
    const LocalPoint p = frame.to_local(GeodeticPoint{lat0 + 0.001, 0.0});
    const double series_m =
        111132.954 - 559.822 * std::cos(2.0 * lat0 * kDeg) + 1.175 * std::cos(4.0 * lat0 * kDeg);
    EXPECT_NEAR(p.north_m / 0.001, series_m, 0.05) << "lat0 = " << lat0;
    EXPECT_NEAR(p.east_m, 0.0, 1e-9);
  }
  // East scale: N(lat0) cos(lat0) per radian.
  const LocalGeodeticFrame frame(45.0, 0.0);
  const LocalPoint q = frame.to_local(GeodeticPoint{45.0, 1.0});
  EXPECT_NEAR(q.east_m, wgs84_prime_vertical_radius_m(45.0) * std::cos(45.0 * kDeg) * kDeg, 1e-6);
}

TEST(Geodesy, RoundTripsAreExact) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> offset(-5000.0, 5000.0);
  for (const double lat0 : {-70.0, -33.9, 0.0, 45.0, 63.44}) {
    for (const double lon0 : {-179.999, -70.6, 0.0, 10.395, 179.999}) {
      const LocalGeodeticFrame frame(lat0, lon0);
      for (int i = 0; i < 100; ++i) {
        const LocalPoint p{offset(rng), offset(rng)};
        const GeodeticPoint g = frame.to_geodetic(p);
        EXPECT_GE(g.lon_deg, -180.0);
        EXPECT_LT(g.lon_deg, 180.0);
        const LocalPoint back = frame.to_local(g);
        EXPECT_NEAR(back.north_m, p.north_m, 1e-8);
        EXPECT_NEAR(back.east_m, p.east_m, 1e-8);
        const GeodeticPoint again = frame.to_geodetic(back);
        EXPECT_NEAR(again.lat_deg, g.lat_deg, 1e-12);
        EXPECT_NEAR(again.lon_deg, g.lon_deg, 1e-12);
      }
    }
  }
}

TEST(Geodesy, LongitudeDifferencesCrossTheAntimeridianTheShortWay) {
  const LocalGeodeticFrame frame(0.0, 179.9995);
  const LocalPoint p = frame.to_local(GeodeticPoint{0.0, -179.9995});
  // 0.001 deg of longitude at the equator: a * pi / 180000 = 111.32 m east.
  EXPECT_NEAR(p.east_m, kWgs84SemiMajorAxisM * 0.001 * kDeg, 1e-6);
  const GeodeticPoint g = frame.to_geodetic(p);
  EXPECT_NEAR(g.lon_deg, -179.9995, 1e-12);
}

TEST(Geodesy, RefusesOriginsItCannotServe) {
  EXPECT_THROW(LocalGeodeticFrame(89.5, 0.0), std::invalid_argument);
  EXPECT_THROW(LocalGeodeticFrame(-90.0, 0.0), std::invalid_argument);
  EXPECT_THROW(LocalGeodeticFrame(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(LocalGeodeticFrame(0.0, 181.0), std::invalid_argument);
  EXPECT_NO_THROW(LocalGeodeticFrame(-89.0, -180.0));
}

// The figures quoted in geodesy.hpp. The bounds are the measured maxima
// rounded up by about 5 %, so a change in the projection shows here.
TEST(GeodesyAccuracy, TwoKilometreSquareAgainstExactEnu) {
  struct Case {
    double lat0_deg;
    double bound_m;
  };
  for (const Case c : {Case{0.0, 0.001}, Case{45.0, 0.185}, Case{63.44, 0.37},
                       Case{70.0, 0.505}, Case{-45.0, 0.185}}) {
    const double err = max_error_m(c.lat0_deg, 10.395, 1000.0, 1000.0, 50.0);
    RecordProperty("max_error_m_lat_" + std::to_string(static_cast<int>(c.lat0_deg)),
                   std::to_string(err));
    std::printf("lat0 %6.2f deg: max error over 2 km x 2 km = %.4f m\n", c.lat0_deg, err);
    EXPECT_LT(err, c.bound_m) << "lat0 = " << c.lat0_deg;
  }
}

TEST(GeodesyAccuracy, FiveKilometreSquareAtTrondheim) {
  // "A few km": the error grows with the square of the distance.
  const double err = max_error_m(63.44, 10.395, 2500.0, 2500.0, 100.0);
  std::printf("lat0  63.44 deg: max error over 5 km x 5 km = %.4f m\n", err);
  EXPECT_LT(err, 2.3);
  EXPECT_GT(err, 2.0);  // the quadratic growth itself: 0.35 m * 2.5^2 = 2.19 m
}

TEST(GeodesyAccuracy, OperatingAreaIsMillimetreAccurate) {
  // The 200 m x 100 m operating area, origin at its centre: 1.6 mm at
  // Trondheim's latitude, 2.2 mm at 70 deg.
  for (const double lat0 : {0.0, 45.0, 63.44, 70.0}) {
    const double err = max_error_m(lat0, 10.395, 100.0, 50.0, 10.0);
    std::printf("lat0 %6.2f deg: max error over 200 m x 100 m = %.5f m\n", lat0, err);
    EXPECT_LT(err, lat0 <= 63.44 ? 0.0017 : 0.0025) << "lat0 = " << lat0;
  }
  // The simulator's area (sim/world.hpp: x 0..200 m, y 0..100 m) with the
  // origin at its corner: twice the distance, four times the error.
  const double corner = max_error_m(63.44, 10.395, 0.0, 200.0, 0.0, 100.0, 10.0);
  std::printf("lat0  63.44 deg: max error over 200 m x 100 m, origin at a corner = %.5f m\n",
              corner);
  EXPECT_LT(corner, 0.007);
}

TEST(NmeaAngles, DdmmToDegreesAndBack) {
  ASSERT_TRUE(nmea_ddmm_to_degrees(6325.5).has_value());
  EXPECT_NEAR(*nmea_ddmm_to_degrees(6325.5), 63.425, 1e-12);
  EXPECT_NEAR(*nmea_ddmm_to_degrees(1131.0), 11.516666666666667, 1e-12);
  EXPECT_NEAR(*nmea_ddmm_to_degrees(0.0), 0.0, 0.0);
  EXPECT_FALSE(nmea_ddmm_to_degrees(6360.0).has_value());  // 60 minutes
  EXPECT_FALSE(nmea_ddmm_to_degrees(-1.0).has_value());
  EXPECT_FALSE(nmea_ddmm_to_degrees(std::nan("")).has_value());

  EXPECT_NEAR(degrees_to_nmea_ddmm(63.425, 6), 6325.5, 1e-9);
  EXPECT_NEAR(degrees_to_nmea_ddmm(10.395, 4), 1023.7, 1e-9);
  // 63 deg 59.99999994' rounds to 64 deg 00.000000', never "6360.000000".
  EXPECT_NEAR(degrees_to_nmea_ddmm(63.0 + 59.99999994 / 60.0, 6), 6400.0, 1e-9);
  for (const double deg : {0.0, 1.2345678, 45.999999, 63.44, 89.9999999, 179.5}) {
    EXPECT_NEAR(*nmea_ddmm_to_degrees(degrees_to_nmea_ddmm(deg, 6)), deg, 1e-8 / 60.0 + 1e-12);
  }
}

}  // namespace
}  // namespace tandem::core
