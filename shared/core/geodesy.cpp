#include "shared/core/geodesy.hpp"

#include <cmath>
#include <stdexcept>

namespace tandem::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kHalfTurnDeg = 180.0;
constexpr double kFullTurnDeg = 360.0;
constexpr double kMaxAbsLongitudeDeg = 180.0;
// NMEA packs degrees and minutes as deg * 100 + minutes.
constexpr double kNmeaDegreeScale = 100.0;
constexpr double kMinutesPerDegree = 60.0;

// First eccentricity squared, e^2 = f (2 - f).
constexpr double kWgs84EccentricitySquared = kWgs84Flattening * (2.0 - kWgs84Flattening);

double curvature_denominator(double lat_deg) {
  const double s = std::sin(lat_deg * kDegToRad);
  return 1.0 - kWgs84EccentricitySquared * s * s;
}

// Wraps an angle difference into [-180, 180).
double wrap_half_turn_deg(double deg) {
  double w = std::fmod(deg + kHalfTurnDeg, kFullTurnDeg);
  if (w < 0.0) w += kFullTurnDeg;
  return w - kHalfTurnDeg;
}

}  // namespace

double wgs84_meridian_radius_m(double lat_deg) {
  const double d = curvature_denominator(lat_deg);
  return kWgs84SemiMajorAxisM * (1.0 - kWgs84EccentricitySquared) / (d * std::sqrt(d));
}

double wgs84_prime_vertical_radius_m(double lat_deg) {
  return kWgs84SemiMajorAxisM / std::sqrt(curvature_denominator(lat_deg));
}

double wrap_longitude_deg(double lon_deg) { return wrap_half_turn_deg(lon_deg); }

LocalGeodeticFrame::LocalGeodeticFrame(double origin_lat_deg, double origin_lon_deg)
    : origin_{origin_lat_deg, origin_lon_deg} {
  if (!std::isfinite(origin_lat_deg) || !std::isfinite(origin_lon_deg) ||
      std::abs(origin_lat_deg) > kMaxOriginAbsLatitudeDeg ||
      std::abs(origin_lon_deg) > kMaxAbsLongitudeDeg) {
    throw std::invalid_argument(
        "LocalGeodeticFrame: the origin must be finite, |lat| <= 89 deg, |lon| <= 180 deg");
  }
  meridian_radius_m_ = wgs84_meridian_radius_m(origin_lat_deg);
  east_radius_m_ =
      wgs84_prime_vertical_radius_m(origin_lat_deg) * std::cos(origin_lat_deg * kDegToRad);
}

LocalPoint LocalGeodeticFrame::to_local(const GeodeticPoint& p) const {
  const double dlat_rad = (p.lat_deg - origin_.lat_deg) * kDegToRad;
  const double dlon_rad = wrap_half_turn_deg(p.lon_deg - origin_.lon_deg) * kDegToRad;
  return LocalPoint{dlat_rad * meridian_radius_m_, dlon_rad * east_radius_m_};
}

GeodeticPoint LocalGeodeticFrame::to_geodetic(const LocalPoint& p) const {
  const double lat_deg = origin_.lat_deg + (p.north_m / meridian_radius_m_) * kRadToDeg;
  const double lon_deg = origin_.lon_deg + (p.east_m / east_radius_m_) * kRadToDeg;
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
