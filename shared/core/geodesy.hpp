// Local geodetic conversion: WGS-84 latitude/longitude <-> north/east metres
// in a local plane around a fixed origin, plus the NMEA ddmm.mmmm helpers.
//
// Why: the planner, the simulator and the hull model work in a local metric
// plane (x north, y east, shared/core/otter_model.hpp), while the Otter's OBS
// speaks latitude/longitude (PMARGPS, PMARSTA; shared/core/nmea.hpp). A bridge
// or the OBS emulator converts between them with one LocalGeodeticFrame whose
// origin is the mission's geodetic origin.
//
// Projection: GeographicLib's LocalCartesian, the exact WGS-84 conversion
// geodetic -> ECEF -> east/north/up (ENU) at the origin, height 0 (the sea
// lies on the ellipsoid). The local plane is the horizontal part of that ENU
// vector, renamed into the project's NED-style axes:
//   north_m (x) = ENU north,   east_m (y) = ENU east,
// and the ENU up component (the sea's fall below the tangent plane, about
// d^2 / 2R: 0.5 m at 2.5 km; NED's down is -up) is dropped. The inverse
// takes the point of the ellipsoid (height 0) whose ENU north and east are
// the given ones, so both directions describe the same surface point and
// round trips are exact to rounding (< 1e-8 m and 1e-12 deg within 5 km,
// < 1e-7 m at 1000 km): two programs that share an origin (a bridge and the
// OBS emulator) agree exactly.
//
// Accuracy (tests/shared/geodesy_test.cpp): the conversion is exact, not an
// approximation (it matches an independent closed-form ECEF -> ENU to well
// under a micrometre over 5 km x 5 km at 63.4 deg north, where the former
// flat "equirectangular" approximation was 2.2 m off). What it is not is a
// distance-preserving map: a tangent plane's horizontal coordinates of a
// point at geodesic distance s from the origin are shorter than s by about
// s^3 / 6R^2 (0.06 mm at 2.5 km, 0.5 mm at 5 km, 0.5 m at 50 km), so keep
// the origin within a few tens of kilometres of where the vessel works.
#pragma once

#include <memory>
#include <optional>

namespace GeographicLib {
class LocalCartesian;
}

namespace tandem::core {

// WGS-84 defining constants (NIMA TR8350.2); the frame uses this ellipsoid.
inline constexpr double kWgs84SemiMajorAxisM = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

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

// Immutable; copies share the conversion, and const calls from several
// threads are safe.
class LocalGeodeticFrame {
 public:
  // Origins closer to a pole than this are refused. The conversion itself
  // serves any origin; the limit keeps origins away from where longitudes
  // stop meaning anything, and is what the bridges' configuration checks
  // (bridges/otter/otter_link.cpp) accept.
  static constexpr double kMaxOriginAbsLatitudeDeg = 89.0;

  // Throws std::invalid_argument for a non-finite origin, |lat0| above
  // kMaxOriginAbsLatitudeDeg or |lon0| above 180.
  LocalGeodeticFrame(double origin_lat_deg, double origin_lon_deg);

  // Non-finite input, or a latitude outside [-90, 90], gives non-finite
  // output. Longitudes on either side of the antimeridian are handled (the
  // conversion goes through ECEF).
  LocalPoint to_local(const GeodeticPoint& p) const;
  // Result longitude wrapped into [-180, 180).
  GeodeticPoint to_geodetic(const LocalPoint& p) const;

  const GeodeticPoint& origin() const { return origin_; }

 private:
  GeodeticPoint origin_;
  std::shared_ptr<const GeographicLib::LocalCartesian> enu_;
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
