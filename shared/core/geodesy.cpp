#include "shared/core/geodesy.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace tandem::core {

namespace {

constexpr double kHalfTurnDeg = 180.0;
constexpr double kFullTurnDeg = 360.0;
constexpr double kMaxAbsLongitudeDeg = 180.0;
// NMEA packs degrees and minutes as deg * 100 + minutes.
constexpr double kNmeaDegreeScale = 100.0;
constexpr double kMinutesPerDegree = 60.0;

// to_geodetic's search for the surface point under (north, east): stop when
// the height is below this (ECEF coordinates of ~6.4e6 m carry ~1e-9 m of
// rounding) or after this many Newton steps (two reach it within 5 km,
// three at 100 km and at 1000 km).
constexpr double kSurfaceHeightToleranceM = 1e-9;
constexpr int kMaxSurfaceIterations = 8;
// GeographicLib's rotation matrix is 3 x 3, row-major; element (2, 2) is the
// ENU up component of the ellipsoid normal at the point.
constexpr std::size_t kRotationElements = 9;
constexpr std::size_t kUpOfNormal = 8;

}  // namespace

double wrap_longitude_deg(double lon_deg) {
  double w = std::fmod(lon_deg + kHalfTurnDeg, kFullTurnDeg);
  if (w < 0.0) w += kFullTurnDeg;
  return w - kHalfTurnDeg;
}

LocalGeodeticFrame::LocalGeodeticFrame(double origin_lat_deg, double origin_lon_deg)
    : origin_{origin_lat_deg, origin_lon_deg} {
  if (!std::isfinite(origin_lat_deg) || !std::isfinite(origin_lon_deg) ||
      std::abs(origin_lat_deg) > kMaxOriginAbsLatitudeDeg || std::abs(origin_lon_deg) > kMaxAbsLongitudeDeg) {
    throw std::invalid_argument("LocalGeodeticFrame: the origin must be finite, |lat| <= 89 deg, |lon| <= 180 deg");
  }
  const GeographicLib::Geocentric wgs84(kWgs84SemiMajorAxisM, kWgs84Flattening);
  enu_ = std::make_shared<const GeographicLib::LocalCartesian>(origin_lat_deg, origin_lon_deg, 0.0, wgs84);
}

LocalPoint LocalGeodeticFrame::to_local(const GeodeticPoint& p) const {
  double east = 0.0, north = 0.0, up = 0.0;
  enu_->Forward(p.lat_deg, p.lon_deg, 0.0, east, north, up);
  return LocalPoint{north, east};
}

GeodeticPoint LocalGeodeticFrame::to_geodetic(const LocalPoint& p) const {
  // The ellipsoid point whose ENU north and east are p's: Newton on the ENU
  // up component until the point's height above the ellipsoid is zero.
  std::vector<double> rotation(kRotationElements);
  double up = 0.0, lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  for (int i = 0; i < kMaxSurfaceIterations; ++i) {
    enu_->Reverse(p.east_m, p.north_m, up, lat_deg, lon_deg, height_m, rotation);
    if (!(std::abs(height_m) > kSurfaceHeightToleranceM)) break;  // NaN stops too
    up -= height_m / rotation[kUpOfNormal];
  }
  return GeodeticPoint{lat_deg, wrap_longitude_deg(lon_deg)};
}

std::optional<double> nmea_ddmm_to_degrees(double ddmm) {
  if (!std::isfinite(ddmm) || ddmm < 0.0) return std::nullopt;
  const double degrees = std::floor(ddmm / kNmeaDegreeScale);
  const double minutes = ddmm - degrees * kNmeaDegreeScale;
  if (minutes >= kMinutesPerDegree) return std::nullopt;
  return degrees + minutes / kMinutesPerDegree;
}

double degrees_to_nmea_ddmm(double degrees, int minute_decimals) {
  const double scale = std::pow(10.0, minute_decimals);
  double whole = std::floor(degrees);
  double minutes = std::round((degrees - whole) * kMinutesPerDegree * scale) / scale;
  if (minutes >= kMinutesPerDegree) {
    whole += 1.0;
    minutes -= kMinutesPerDegree;
  }
  return whole * kNmeaDegreeScale + minutes;
}

}  // namespace tandem::core
