#include "shared/core/geodesy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace tandem::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kE2 = kWgs84Flattening * (2.0 - kWgs84Flattening);  // e^2

// --- An independent reference: WGS-84 geodetic -> ECEF -> local ENU ------
// (the standard closed forms, e.g. Hofmann-Wellenhof; height 0: points on
// the ellipsoid, i.e. the sea surface), written out here without
// GeographicLib.
struct Ecef {
  double x, y, z;
};

double prime_vertical_radius_m(double lat_deg) {
  const double s = std::sin(lat_deg * kDeg);
  return kWgs84SemiMajorAxisM / std::sqrt(1.0 - kE2 * s * s);
}

double meridian_radius_m(double lat_deg) {
  const double s = std::sin(lat_deg * kDeg);
  const double d = 1.0 - kE2 * s * s;
  return kWgs84SemiMajorAxisM * (1.0 - kE2) / (d * std::sqrt(d));
}

Ecef geodetic_to_ecef(double lat_deg, double lon_deg) {
  const double lat = lat_deg * kDeg;
  const double lon = lon_deg * kDeg;
  const double n = prime_vertical_radius_m(lat_deg);
  return Ecef{n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon), n * (1.0 - kE2) * std::sin(lat)};
}

// Horizontal (north, east) components of the ENU vector from the origin to p.
LocalPoint exact_enu(const GeodeticPoint& origin, const GeodeticPoint& p) {
  const Ecef o = geodetic_to_ecef(origin.lat_deg, origin.lon_deg);
  const Ecef q = geodetic_to_ecef(p.lat_deg, p.lon_deg);
  const double dx = q.x - o.x, dy = q.y - o.y, dz = q.z - o.z;
  const double lat = origin.lat_deg * kDeg, lon = origin.lon_deg * kDeg;
  const double east = -std::sin(lon) * dx + std::cos(lon) * dy;
  const double north = -std::sin(lat) * std::cos(lon) * dx - std::sin(lat) * std::sin(lon) * dy + std::cos(lat) * dz;
  return LocalPoint{north, east};
}

// The flat ("equirectangular") approximation geodesy.cpp used before
// GeographicLib, kept here only to show what the exact conversion fixes:
// north = dlat M(lat0), east = dlon N(lat0) cos(lat0).
LocalPoint former_flat_to_local(const GeodeticPoint& origin, const GeodeticPoint& p) {
  return LocalPoint{
      (p.lat_deg - origin.lat_deg) * kDeg * meridian_radius_m(origin.lat_deg),
      (p.lon_deg - origin.lon_deg) * kDeg * prime_vertical_radius_m(origin.lat_deg) * std::cos(origin.lat_deg * kDeg)};
}

struct Errors {
  double frame_m = 0.0;   // LocalGeodeticFrame against the exact ENU
  double former_m = 0.0;  // the former flat approximation against the exact ENU
};

// Largest horizontal distance from the exact ENU over the square of half side
// `half_m` centred on the origin, sampled every `step_m`.
Errors max_errors(double lat0_deg, double lon0_deg, double half_m, double step_m) {
  const LocalGeodeticFrame frame(lat0_deg, lon0_deg);
  Errors worst;
  for (double n = -half_m; n <= half_m + 1e-9; n += step_m) {
    for (double e = -half_m; e <= half_m + 1e-9; e += step_m) {
      const GeodeticPoint g = frame.to_geodetic(LocalPoint{n, e});
      const LocalPoint exact = exact_enu(frame.origin(), g);
      const LocalPoint local = frame.to_local(g);
      const LocalPoint flat = former_flat_to_local(frame.origin(), g);
      worst.frame_m = std::max({worst.frame_m, std::hypot(exact.north_m - local.north_m, exact.east_m - local.east_m),
                                std::hypot(exact.north_m - n, exact.east_m - e)});
      worst.former_m = std::max(worst.former_m, std::hypot(exact.north_m - flat.north_m, exact.east_m - flat.east_m));
    }
  }
  return worst;
}

// --- Known points --------------------------------------------------------
// The expected values are the closed forms below evaluated with 40-digit
// arithmetic (mpmath), not with this code or GeographicLib.

TEST(Geodesy, OneDegreeNorthOfTheEquatorLiesOnTheMeridianEllipse) {
  // From (0, 0) the ENU axes are ECEF's: north = z, up = x - a. For the
  // point (1 deg, 0): z = a (1 - e^2) sin(1 deg) / sqrt(1 - e^2 sin^2(1 deg))
  // = 110568.7748246 m. The meridian arc from 0 to 1 deg, the well-known
  // 110574.388 m, is 5.61 m longer: the local plane is the tangent plane, not
  // a distance-preserving map.
  const LocalGeodeticFrame frame(0.0, 0.0);
  const LocalPoint p = frame.to_local(GeodeticPoint{1.0, 0.0});
  EXPECT_NEAR(p.north_m, 110568.7748246, 1e-6);
  EXPECT_NEAR(p.east_m, 0.0, 1e-9);
  EXPECT_NEAR(110574.388 - p.north_m, 5.613, 1e-3);
  const GeodeticPoint g = frame.to_geodetic(LocalPoint{110568.7748246, 0.0});
  EXPECT_NEAR(g.lat_deg, 1.0, 1e-11);
  EXPECT_NEAR(g.lon_deg, 0.0, 1e-12);
}

TEST(Geodesy, OneArcMinuteOfLongitudeAt63North) {
  // Along the parallel from (63 deg, 0) to (63 deg, 1'): east = N(63) cos(63)
  // sin(1') = 844.5470550 m, and the parallel curves away from the tangent
  // plane's east axis: north = N(63) cos(63) sin(63) (1 - cos(1')) =
  // 0.1094462 m (the flat approximation said 0).
  const LocalGeodeticFrame frame(63.0, 0.0);
  const LocalPoint p = frame.to_local(GeodeticPoint{63.0, 1.0 / 60.0});
  EXPECT_NEAR(p.east_m, 844.5470550, 1e-6);
  EXPECT_NEAR(p.north_m, 0.1094462, 1e-6);
  const GeodeticPoint g = frame.to_geodetic(p);
  EXPECT_NEAR(g.lat_deg, 63.0, 1e-12);
  EXPECT_NEAR(g.lon_deg, 1.0 / 60.0, 1e-12);
}

TEST(Geodesy, FiveKilometresAtTrondheimIsExactWhereTheFlatApproximationWasMetresOff) {
  // A point about 3.2 km north-east of an origin at Trondheim's latitude:
  // exact ENU (40 digits) north 2230.1636377 m, east 2244.3225354 m.
  const GeodeticPoint origin{63.44, 10.395};
  const GeodeticPoint point{63.46, 10.44};
  const LocalGeodeticFrame frame(origin.lat_deg, origin.lon_deg);
  const LocalPoint p = frame.to_local(point);
  EXPECT_NEAR(p.north_m, 2230.1636377, 1e-6);
  EXPECT_NEAR(p.east_m, 2244.3225354, 1e-6);
  const LocalPoint flat = former_flat_to_local(origin, point);
  std::printf("(63.46, 10.44) from (63.44, 10.395): frame (%.7f, %.7f) m, former flat (%.4f, %.4f) m\n", p.north_m,
              p.east_m, flat.north_m, flat.east_m);
  EXPECT_GT(std::hypot(flat.north_m - 2230.1636377, flat.east_m - 2244.3225354), 1.0);

  // The whole 5 km x 5 km square: the flat approximation's error grew with
  // the square of the distance to 2.2 m; the frame stays at rounding level.
  const Errors err = max_errors(origin.lat_deg, origin.lon_deg, 2500.0, 100.0);
  std::printf("5 km x 5 km at 63.44 deg: frame %.3g m, former flat %.4f m from the exact ENU\n", err.frame_m,
              err.former_m);
  EXPECT_LT(err.frame_m, 1e-6);
  EXPECT_GT(err.former_m, 2.0);
}

TEST(Geodesy, MatchesTheExactEnuAtAnyLatitude) {
  for (const double lat0 : {-70.0, -45.0, 0.0, 45.0, 70.0, 88.9}) {
    const Errors err = max_errors(lat0, -70.6, 5000.0, 500.0);
    EXPECT_LT(err.frame_m, 1e-6) << "lat0 = " << lat0;
  }
}

TEST(Geodesy, RoundTripsAreExact) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> offset(-5000.0, 5000.0);
  for (const double lat0 : {-70.0, -33.9, 0.0, 45.0, 63.44, 89.0}) {
    for (const double lon0 : {-180.0, -179.999, -70.6, 0.0, 10.395, 179.999, 180.0}) {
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
        EXPECT_NEAR(std::remainder(again.lon_deg - g.lon_deg, 360.0), 0.0, 1e-12);
      }
    }
  }
}

TEST(Geodesy, RoundTripsHoldFarFromTheOrigin) {
  // Far beyond the operating area (where the up component and the surface
  // search matter most): 100 km and 1000 km.
  const LocalGeodeticFrame frame(63.44, 10.395);
  for (const double d : {1e5, 1e6}) {
    for (const LocalPoint p : {LocalPoint{d, 0.0}, LocalPoint{0.0, d}, LocalPoint{-d, -d}}) {
      const LocalPoint back = frame.to_local(frame.to_geodetic(p));
      EXPECT_NEAR(back.north_m, p.north_m, 1e-7) << d;
      EXPECT_NEAR(back.east_m, p.east_m, 1e-7) << d;
    }
  }
}

TEST(Geodesy, LongitudeDifferencesCrossTheAntimeridianTheShortWay) {
  const LocalGeodeticFrame frame(0.0, 179.9995);
  const LocalPoint p = frame.to_local(GeodeticPoint{0.0, -179.9995});
  // 0.001 deg of longitude at the equator: a sin(0.001 deg) = 111.32 m east.
  EXPECT_NEAR(p.east_m, kWgs84SemiMajorAxisM * std::sin(0.001 * kDeg), 1e-6);
  const GeodeticPoint g = frame.to_geodetic(p);
  EXPECT_NEAR(g.lon_deg, -179.9995, 1e-12);
}

TEST(Geodesy, NonFiniteOrImpossibleInputGivesNonFiniteOutput) {
  const LocalGeodeticFrame frame(63.44, 10.395);
  EXPECT_FALSE(std::isfinite(frame.to_local(GeodeticPoint{std::nan(""), 10.0}).north_m));
  EXPECT_FALSE(std::isfinite(frame.to_local(GeodeticPoint{91.0, 10.0}).north_m));
  const GeodeticPoint g = frame.to_geodetic(LocalPoint{std::nan(""), 0.0});
  EXPECT_FALSE(std::isfinite(g.lat_deg));
}

TEST(Geodesy, CopiesConvertAlike) {
  const LocalGeodeticFrame frame(63.44, 10.395);
  const LocalGeodeticFrame copy = frame;
  const GeodeticPoint g{63.45, 10.4};
  EXPECT_EQ(copy.to_local(g).north_m, frame.to_local(g).north_m);
  EXPECT_EQ(copy.to_local(g).east_m, frame.to_local(g).east_m);
  EXPECT_EQ(copy.origin().lat_deg, 63.44);
}

TEST(Geodesy, RefusesOriginsItCannotServe) {
  EXPECT_THROW(LocalGeodeticFrame(89.5, 0.0), std::invalid_argument);
  EXPECT_THROW(LocalGeodeticFrame(-90.0, 0.0), std::invalid_argument);
  EXPECT_THROW(LocalGeodeticFrame(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(LocalGeodeticFrame(0.0, 181.0), std::invalid_argument);
  EXPECT_NO_THROW(LocalGeodeticFrame(-89.0, -180.0));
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
