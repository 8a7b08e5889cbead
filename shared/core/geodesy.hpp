// Local geodetic conversion: WGS-84 latitude/longitude <-> north/east metres
// in a flat frame around a fixed origin, plus the NMEA ddmm.mmmm helpers.
//
// Why: the planner, the simulator and the hull model work in a local metric
// plane (x north, y east, shared/core/otter_model.hpp), while the Otter's OBS
// speaks latitude/longitude (PMARGPS, PMARSTA; shared/core/nmea.hpp). A bridge
// or the OBS emulator converts between them with one LocalGeodeticFrame whose
// origin is the mission's geodetic origin.
//
// Projection: a local flat ("equirectangular") approximation that uses the
// WGS-84 ellipsoid's radii of curvature at the origin latitude lat0,
//   M(lat0) = a (1 - e^2) / (1 - e^2 sin^2 lat0)^(3/2)   meridian radius
//   N(lat0) = a / sqrt(1 - e^2 sin^2 lat0)               prime-vertical radius
//   north = (lat - lat0) M(lat0),  east = (lon - lon0) N(lat0) cos(lat0)
// (angles in radians), and its exact inverse. Altitude is ignored: the frame
// lies on the ellipsoid surface (the sea).
//
// Accuracy (tests/shared/geodesy_test.cpp, GeodesyAccuracy.*): against the
// horizontal components of an exact WGS-84 geodetic -> ECEF -> ENU conversion
// at the same origin, over a 2 km x 2 km square centred on the origin, the
// largest horizontal error is 0.18 m at lat0 = 45 deg, 0.35 m at lat0 =
// 63.4 deg (Trondheim) and 0.48 m at lat0 = 70 deg (below 1 mm at the
// equator). It is a systematic shear, not noise: the east scale is taken at
// lat0 (east error ~ east * dlat * tan(lat0)) and the meridians' convergence
// is ignored (north error ~ east^2 tan(lat0) / 2N), so it grows with the
// square of the distance from the origin. Over the 200 m x 100 m operating
// area it is 1.6 mm at 63.4 deg and 2.2 mm at 70 deg with the origin at its
// centre, 6.5 mm (63.4 deg) with the origin at a corner: far below GNSS
// noise; over 5 km x 5 km it reaches 2.2 m (lat0 = 63.4 deg).
// Round trips (geodetic -> local -> geodetic and back) are exact to
// floating-point rounding (< 1e-8 m) at any distance, because the inverse is
// exact: two programs that share an origin (a bridge and the OBS emulator)
// agree exactly.
// Use a full ENU/geodesic conversion where the area is larger than a few km.
#pragma once

#include <optional>

namespace tandem::core {

// WGS-84 defining constants (NIMA TR8350.2).
inline constexpr double kWgs84SemiMajorAxisM = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

// Radii of curvature of the WGS-84 ellipsoid at geodetic latitude lat_deg [m].
double wgs84_meridian_radius_m(double lat_deg);
double wgs84_prime_vertical_radius_m(double lat_deg);

struct GeodeticPoint {
  double lat_deg = 0.0;  // geodetic latitude, north positive, [-90, 90]
  double lon_deg = 0.0;  // longitude, east positive, [-180, 180)
};

struct LocalPoint {
  double north_m = 0.0;  // x of the project's local frame
  double east_m = 0.0;   // y of the project's local frame
};

// Wraps a longitude into [-180, 180).
double wrap_longitude_deg(double lon_deg);

class LocalGeodeticFrame {
 public:
  // Origins closer to a pole than this are refused: the flat projection's
  // east scale N cos(lat0) vanishes there.
  static constexpr double kMaxOriginAbsLatitudeDeg = 89.0;

  // Throws std::invalid_argument for a non-finite origin, |lat0| above
  // kMaxOriginAbsLatitudeDeg or |lon0| above 180.
  LocalGeodeticFrame(double origin_lat_deg, double origin_lon_deg);

  // Longitude differences are taken the short way round (across the
  // antimeridian too). Non-finite input gives non-finite output.
  LocalPoint to_local(const GeodeticPoint& p) const;
  // Result longitude wrapped into [-180, 180).
  GeodeticPoint to_geodetic(const LocalPoint& p) const;

  const GeodeticPoint& origin() const { return origin_; }
  double meridian_radius_m() const { return meridian_radius_m_; }
  // N(lat0) cos(lat0): metres east per radian of longitude.
  double east_radius_m() const { return east_radius_m_; }

 private:
  GeodeticPoint origin_;
  double meridian_radius_m_;
  double east_radius_m_;
};

// NMEA angle fields: ddmm.mmmm (latitude) / dddmm.mmmm (longitude), unsigned,
// the hemisphere letter carrying the sign. These helpers work on the number
// the field spells (e.g. 6325.5 = 63 deg 25.5 min).
//
// ddmm.mmmm -> degrees; nullopt when the value is negative, not finite or its
// minutes part is 60 or more.
std::optional<double> nmea_ddmm_to_degrees(double ddmm);
// Degrees (>= 0) -> ddmm.mmmm with the minutes rounded to `minute_decimals`
// decimals first, carrying into the degrees, so the result printed with that
// many decimals never shows 60 minutes (59.9999996' -> next degree).
double degrees_to_nmea_ddmm(double degrees, int minute_decimals);

}  // namespace tandem::core
