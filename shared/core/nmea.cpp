#include "shared/core/nmea.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <system_error>

#include "shared/core/geodesy.hpp"

namespace tandem::core {

namespace {

// --- framing ----------------------------------------------------------------
constexpr char kStart = '$';
constexpr char kChecksumMark = '*';
constexpr char kSeparator = ',';
constexpr char kReplacement = '_';  // stands in for bytes that would break the framing
constexpr std::string_view kTerminator = "\r\n";
constexpr unsigned char kFirstPrintable = 0x20;  // ' '
constexpr unsigned char kLastPrintable = 0x7E;   // '~'
constexpr std::size_t kChecksumDigits = 2;
constexpr int kHexBase = 16;
constexpr int kDecimalDigitBase = 10;
constexpr const char* kHexDigits = "0123456789ABCDEF";

// --- number formatting ------------------------------------------------------
// Room for any double in fixed notation with the precisions below (the
// largest double has 309 integer digits).
constexpr std::size_t kNumberBufferBytes = 400;
// Decimals per field on the wire.
constexpr int kAngleDecimals = 3;     // IMU roll/pitch/yaw, deg
constexpr int kRateDecimals = 3;      // IMU p/q/r, deg/s
constexpr int kAltitudeDecimals = 2;  // m
constexpr int kSpeedDecimals = 3;     // knots or m/s
constexpr int kCourseDecimals = 2;    // deg
constexpr int kRpmDecimals = 1;
constexpr int kTemperatureDecimals = 1;  // deg C
constexpr int kPowerDecimals = 1;        // W
constexpr int kFuelDecimals = 3;
constexpr int kManualDecimals = 4;  // as the public driver writes PMARMAN

// --- lat/lon on the wire: (d)ddmm.mmmmmm -------------------------------------
constexpr int kLatitudeDegreeDigits = 2;
constexpr int kLongitudeDegreeDigits = 3;
constexpr int kMinuteDecimals = 6;                    // 1e-6 minute = 1.9 mm
constexpr long long kMinuteUnitsPerMinute = 1000000;  // 10^kMinuteDecimals
constexpr long long kMinutesPerDegree = 60;
constexpr long long kMinuteUnitsPerDegree = kMinuteUnitsPerMinute * kMinutesPerDegree;
constexpr std::size_t kAngleBufferBytes = 32;

// --- time on the wire: hhmmss.ss ---------------------------------------------
constexpr double kSecondsPerDay = 86400.0;
constexpr long long kCentisecondsPerSecond = 100;
constexpr long long kCentisecondsPerDay = 8640000;
constexpr long long kSecondsPerMinute = 60;
constexpr long long kSecondsPerHour = 3600;
constexpr long long kMinutesPerHour = 60;
constexpr long long kHoursPerDay = 24;
constexpr std::size_t kTimeDigits = 6;  // hhmmss
constexpr std::size_t kHoursAt = 0;     // offsets of hh, mm, ss in hhmmss.ss
constexpr std::size_t kMinutesAt = 2;
constexpr std::size_t kSecondsAt = 4;
constexpr std::size_t kTimeBufferBytes = 32;

// --- field ranges -------------------------------------------------------------
constexpr double kMaxLatitudeDeg = 90.0;
constexpr double kMaxLongitudeDeg = 180.0;
constexpr double kFullTurnDeg = 360.0;
constexpr double kHalfTurnDeg = 180.0;
// Yaw is accepted in either convention, [0, 360) or (-180, 180].
constexpr double kMaxAbsYawDeg = 360.0;
// Sanity bound on angular rates: the full scale of common MEMS gyros.
constexpr double kMaxAbsRateDps = 2000.0;
// Sanity bound on speeds: far above the Otter's ~6 kn, far below nonsense.
constexpr double kMaxSpeedKnots = 100.0;
constexpr double kMaxSpeedMps = 50.0;
constexpr double kAbsoluteZeroC = -273.15;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool printable(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= kFirstPrintable && u <= kLastPrintable;
}

bool alphanumeric(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); }

bool digit(char c) { return c >= '0' && c <= '9'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + kDecimalDigitBase;
  if (c >= 'a' && c <= 'f') return c - 'a' + kDecimalDigitBase;
  return -1;
}

unsigned char checksum_of(std::string_view body) {
  unsigned char sum = 0;
  for (const char c : body) sum = static_cast<unsigned char>(sum ^ static_cast<unsigned char>(c));
  return sum;
}

void append_sanitised(std::string& out, std::string_view text) {
  for (const char c : text) {
    const bool reserved = c == kSeparator || c == kChecksumMark || c == kStart;
    out.push_back(printable(c) && !reserved ? c : kReplacement);
  }
}

// Fixed-point text of `value`; empty for a non-finite value. "-0.000" is
// written "0.000".
std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return {};
  char buffer[kNumberBufferBytes];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) return {};
  std::string text(buffer, result.ptr);
  if (!text.empty() && text.front() == '-' &&
      std::all_of(text.begin() + 1, text.end(), [](char c) { return c == '0' || c == '.'; })) {
    text.erase(text.begin());
  }
  return text;
}

// Rounds to `decimals` and then wraps into [0, 360), so the text never reads 360.
double wrap_course_deg(double deg, int decimals) {
  if (!std::isfinite(deg)) return deg;
  const double scale = std::pow(static_cast<double>(kDecimalDigitBase), decimals);
  double w = std::fmod(std::round(deg * scale) / scale, kFullTurnDeg);
  if (w < 0.0) w += kFullTurnDeg;
  if (w >= kFullTurnDeg) w -= kFullTurnDeg;
  return w;
}

// (d)ddmm.mmmmmm and the hemisphere letter; both empty for a non-finite
// angle or one beyond +-max_deg.
void append_angle(std::vector<std::string>& fields, double deg, double max_deg, int degree_digits, char positive,
                  char negative) {
  if (!std::isfinite(deg) || std::abs(deg) > max_deg) {
    fields.emplace_back();
    fields.emplace_back();
    return;
  }
  const long long units = std::llround(std::abs(deg) * static_cast<double>(kMinuteUnitsPerDegree));
  const long long whole_degrees = units / kMinuteUnitsPerDegree;
  const long long minute_units = units % kMinuteUnitsPerDegree;
  char buffer[kAngleBufferBytes];
  std::snprintf(buffer, sizeof buffer, "%0*lld%02lld.%0*lld", degree_digits, whole_degrees,
                minute_units / kMinuteUnitsPerMinute, kMinuteDecimals, minute_units % kMinuteUnitsPerMinute);
  fields.emplace_back(buffer);
  fields.emplace_back(1, deg < 0.0 ? negative : positive);
}

std::string format_time(double utc_time_s) {
  if (!std::isfinite(utc_time_s)) return {};
  double t = std::fmod(utc_time_s, kSecondsPerDay);
  if (t < 0.0) t += kSecondsPerDay;
  long long cs = std::llround(t * static_cast<double>(kCentisecondsPerSecond));
  if (cs >= kCentisecondsPerDay) cs -= kCentisecondsPerDay;
  const long long s = cs / kCentisecondsPerSecond;
  char buffer[kTimeBufferBytes];
  std::snprintf(buffer, sizeof buffer, "%02lld%02lld%02lld.%02lld", s / kSecondsPerHour,
                (s / kSecondsPerMinute) % kMinutesPerHour, s % kSecondsPerMinute, cs % kCentisecondsPerSecond);
  return buffer;
}

// --- field parsing ------------------------------------------------------------

NmeaError parse_number(std::string_view text, double& out) {
  if (text.empty()) return NmeaError::kEmptyField;
  if (text.front() == '+') {
    text.remove_prefix(1);
    if (text.empty() || text.front() == '-' || text.front() == '+') return NmeaError::kBadNumber;
  }
  double value = 0.0;
  const char* const end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range) return NmeaError::kOutOfRange;
  if (result.ec != std::errc() || result.ptr != end) return NmeaError::kBadNumber;
  if (!std::isfinite(value)) return NmeaError::kNotFinite;  // "nan", "inf"
  out = value;
  return NmeaError::kOk;
}

// Reads the fields of one sentence left to right; the first error sticks and
// later reads do nothing.
class FieldReader {
 public:
  explicit FieldReader(const std::vector<std::string>& fields) : fields_(fields) {}

  void number(std::size_t i, double lo, double hi, double& out) {
    if (failed()) return;
    double v = 0.0;
    error_ = parse_number(fields_[i], v);
    if (failed()) return;
    if (v < lo || v > hi) {
      error_ = NmeaError::kOutOfRange;
      return;
    }
    out = v;
  }

  void count(std::size_t i, int& out) {
    if (failed()) return;
    const std::string& text = fields_[i];
    if (text.empty()) {
      error_ = NmeaError::kEmptyField;
      return;
    }
    int v = 0;
    const char* const end = text.data() + text.size();
    const auto result = std::from_chars(text.data(), end, v);
    if (result.ec == std::errc::result_out_of_range) {
      error_ = NmeaError::kOutOfRange;
    } else if (result.ec != std::errc() || result.ptr != end) {
      error_ = NmeaError::kBadNumber;
    } else if (v < 0) {
      error_ = NmeaError::kOutOfRange;
    } else {
      out = v;
    }
  }

  // Value field i, hemisphere field i + 1.
  void angle(std::size_t i, double max_deg, char positive, char negative, double& out) {
    if (failed()) return;
    double ddmm = 0.0;
    number(i, 0.0, kInfinity, ddmm);
    if (failed()) return;
    const std::optional<double> deg = nmea_ddmm_to_degrees(ddmm);
    if (!deg || *deg > max_deg) {
      error_ = NmeaError::kOutOfRange;
      return;
    }
    const std::string& hemisphere = fields_[i + 1];
    if (hemisphere.size() != 1 || (hemisphere[0] != positive && hemisphere[0] != negative)) {
      error_ = NmeaError::kBadHemisphere;
      return;
    }
    out = hemisphere[0] == negative ? -*deg : *deg;
  }

  void time(std::size_t i, double& out) {
    if (failed()) return;
    const std::string& text = fields_[i];
    if (text.empty()) {
      error_ = NmeaError::kEmptyField;
      return;
    }
    const bool shape_ok =
        text.size() >= kTimeDigits && std::all_of(text.begin(), text.begin() + kTimeDigits, digit) &&
        (text.size() == kTimeDigits ||
         (text[kTimeDigits] == '.' && std::all_of(text.begin() + kTimeDigits + 1, text.end(), digit)));
    if (!shape_ok) {
      error_ = NmeaError::kBadTime;
      return;
    }
    const auto two_digits = [&text](std::size_t at) {
      return (text[at] - '0') * kDecimalDigitBase + (text[at + 1] - '0');
    };
    const long long hours = two_digits(kHoursAt);
    const long long minutes = two_digits(kMinutesAt);
    double seconds = 0.0;
    const std::string_view seconds_text = std::string_view(text).substr(kSecondsAt);
    if (parse_number(seconds_text, seconds) != NmeaError::kOk || hours >= kHoursPerDay || minutes >= kMinutesPerHour ||
        seconds >= static_cast<double>(kSecondsPerMinute)) {
      error_ = NmeaError::kBadTime;
      return;
    }
    out = static_cast<double>(hours * kSecondsPerHour + minutes * kSecondsPerMinute) + seconds;
  }

  bool failed() const { return error_ != NmeaError::kOk; }
  NmeaError error() const { return error_; }

 private:
  const std::vector<std::string>& fields_;
  NmeaError error_ = NmeaError::kOk;
};

NmeaError check_shape(const NmeaSentence& s, std::string_view id, std::size_t field_count) {
  if (s.id != id) return NmeaError::kWrongSentence;
  if (s.fields.size() != field_count) return NmeaError::kFieldCount;
  return NmeaError::kOk;
}

// Field counts of the typed sentences.
constexpr std::size_t kGpsFields = 8;
constexpr std::size_t kImuFields = 6;
constexpr std::size_t kOtrFields = 8;
constexpr std::size_t kModFields = 2;
constexpr std::size_t kManFields = 3;
constexpr std::size_t kCrsFields = 2;
constexpr std::size_t kStaFields = 5;

}  // namespace

const char* to_string(NmeaError error) {
  switch (error) {
    case NmeaError::kOk:
      return "ok";
    case NmeaError::kEmpty:
      return "empty";
    case NmeaError::kTooLong:
      return "too_long";
    case NmeaError::kNoStart:
      return "no_start";
    case NmeaError::kBadCharacter:
      return "bad_character";
    case NmeaError::kNoChecksum:
      return "no_checksum";
    case NmeaError::kBadChecksumHex:
      return "bad_checksum_hex";
    case NmeaError::kChecksumMismatch:
      return "checksum_mismatch";
    case NmeaError::kBadId:
      return "bad_id";
    case NmeaError::kUnknownSentence:
      return "unknown_sentence";
    case NmeaError::kWrongSentence:
      return "wrong_sentence";
    case NmeaError::kFieldCount:
      return "field_count";
    case NmeaError::kEmptyField:
      return "empty_field";
    case NmeaError::kBadNumber:
      return "bad_number";
    case NmeaError::kNotFinite:
      return "not_finite";
    case NmeaError::kOutOfRange:
      return "out_of_range";
    case NmeaError::kBadHemisphere:
      return "bad_hemisphere";
    case NmeaError::kBadTime:
      return "bad_time";
  }
  return "unknown_error";
}

std::string nmea_checksum_hex(std::string_view body) {
  const unsigned char sum = checksum_of(body);
  return std::string{kHexDigits[sum / kHexBase], kHexDigits[sum % kHexBase]};
}

std::string encode_sentence(std::string_view talker_and_id, const std::vector<std::string>& fields) {
  std::string body;
  append_sanitised(body, talker_and_id);
  for (const std::string& field : fields) {
    body.push_back(kSeparator);
    append_sanitised(body, field);
  }
  std::string line;
  line.reserve(1 + body.size() + 1 + kChecksumDigits + kTerminator.size());  // $ body * hh \r\n
  line.push_back(kStart);
  line += body;
  line.push_back(kChecksumMark);
  line += nmea_checksum_hex(body);
  line += kTerminator;
  return line;
}

NmeaParseResult parse_sentence(std::string_view line) {
  NmeaParseResult result;
  if (line.size() >= kTerminator.size() && line.substr(line.size() - kTerminator.size()) == kTerminator) {
    line.remove_suffix(kTerminator.size());
  } else if (!line.empty() && (line.back() == '\n' || line.back() == '\r')) {
    line.remove_suffix(1);
  }
  if (line.empty()) {
    result.error = NmeaError::kEmpty;
    return result;
  }
  if (line.size() > kNmeaMaxSentenceBytes) {
    result.error = NmeaError::kTooLong;
    return result;
  }
  if (line.front() != kStart) {
    result.error = NmeaError::kNoStart;
    return result;
  }
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (!printable(line[i]) || line[i] == kStart) {
      result.error = NmeaError::kBadCharacter;
      return result;
    }
  }
  const std::size_t star = line.find(kChecksumMark);
  if (star == std::string_view::npos) {
    result.error = NmeaError::kNoChecksum;
    return result;
  }
  const std::string_view hex = line.substr(star + 1);
  if (hex.size() != kChecksumDigits || hex_value(hex[0]) < 0 || hex_value(hex[1]) < 0) {
    result.error = NmeaError::kBadChecksumHex;
    return result;
  }
  const std::string_view body = line.substr(1, star - 1);
  const int expected = hex_value(hex[0]) * kHexBase + hex_value(hex[1]);
  if (checksum_of(body) != expected) {
    result.error = NmeaError::kChecksumMismatch;
    return result;
  }
  // Split on ','; the first token is the id.
  std::vector<std::string> tokens;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = body.find(kSeparator, begin);
    tokens.emplace_back(body.substr(begin, comma == std::string_view::npos ? body.size() - begin : comma - begin));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  const std::string& id = tokens.front();
  if (id.empty() || !std::all_of(id.begin(), id.end(), alphanumeric)) {
    result.error = NmeaError::kBadId;
    return result;
  }
  result.sentence.id = id;
  result.sentence.fields.assign(std::make_move_iterator(tokens.begin() + 1), std::make_move_iterator(tokens.end()));
  result.error = NmeaError::kOk;
  return result;
}

// --- NmeaStreamSplitter ----------------------------------------------------------

NmeaStreamSplitter::NmeaStreamSplitter(std::size_t max_line_bytes) : max_line_bytes_(max_line_bytes) {
  line_.reserve(max_line_bytes_ + kTerminator.size());
}

void NmeaStreamSplitter::end_garbage() {
  if (garbage_pending_) ++fragments_;
  garbage_pending_ = false;
}

void NmeaStreamSplitter::reset() {
  line_.clear();
  state_ = State::kIdle;
  garbage_pending_ = false;
}

std::vector<std::string> NmeaStreamSplitter::feed(std::string_view chunk) {
  std::vector<std::string> lines;
  for (const char c : chunk) {
    if (c == kStart) {
      if (state_ == State::kInLine) {
        ++fragments_;  // a sentence cut short by the next one
      } else if (state_ == State::kIdle) {
        end_garbage();
      }
      line_.assign(1, kStart);
      state_ = State::kInLine;
      continue;
    }
    if (c == '\n') {
      if (state_ == State::kInLine) {
        if (!line_.empty() && line_.back() == '\r') line_.pop_back();
        if (line_.size() > max_line_bytes_) {
          ++overlong_;
        } else {
          lines.push_back(line_);
        }
        line_.clear();
      } else if (state_ == State::kIdle) {
        end_garbage();
      }
      state_ = State::kIdle;
      continue;
    }
    switch (state_) {
      case State::kInLine:
        line_.push_back(c);
        // One byte of headroom for the '\r' of a "\r\n" terminator.
        if (line_.size() > max_line_bytes_ + 1) {
          ++overlong_;
          line_.clear();
          state_ = State::kDiscarding;
        }
        break;
      case State::kIdle:
        if (c != ' ' && c != '\r' && c != '\t') garbage_pending_ = true;
        break;
      case State::kDiscarding:
        break;
    }
  }
  return lines;
}

// --- typed sentences -------------------------------------------------------------

OtterManual normalise_manual(const OtterManual& command) {
  if (!std::isfinite(command.force_x) || !std::isfinite(command.force_y) || !std::isfinite(command.torque_z)) {
    return OtterManual{};
  }
  OtterManual m{std::clamp(command.force_x, -1.0, 1.0), std::clamp(command.force_y, -1.0, 1.0),
                std::clamp(command.torque_z, -1.0, 1.0)};
  const double norm = std::sqrt(m.force_x * m.force_x + m.force_y * m.force_y + m.torque_z * m.torque_z);
  if (norm > 1.0) {
    m.force_x /= norm;
    m.force_y /= norm;
    m.torque_z /= norm;
  }
  return m;
}

std::string encode(const OtterGps& gps) {
  std::vector<std::string> f;
  f.reserve(kGpsFields);
  f.push_back(format_time(gps.utc_time_s));
  append_angle(f, gps.lat_deg, kMaxLatitudeDeg, kLatitudeDegreeDigits, 'N', 'S');
  append_angle(f, gps.lon_deg, kMaxLongitudeDeg, kLongitudeDegreeDigits, 'E', 'W');
  f.push_back(format_fixed(gps.alt_m, kAltitudeDecimals));
  f.push_back(format_fixed(gps.sog_knots, kSpeedDecimals));
  f.push_back(format_fixed(wrap_course_deg(gps.cog_deg, kCourseDecimals), kCourseDecimals));
  return encode_sentence(kPmarGps, f);
}

std::string encode(const OtterImu& imu) {
  return encode_sentence(
      kPmarImu, {format_fixed(imu.roll_deg, kAngleDecimals), format_fixed(imu.pitch_deg, kAngleDecimals),
                 format_fixed(imu.yaw_deg, kAngleDecimals), format_fixed(imu.roll_rate_dps, kRateDecimals),
                 format_fixed(imu.pitch_rate_dps, kRateDecimals), format_fixed(imu.yaw_rate_dps, kRateDecimals)});
}

std::string encode(const OtterMotors& m) {
  return encode_sentence(
      kPmarOtr, {format_fixed(m.rpm_port, kRpmDecimals), format_fixed(m.rpm_stb, kRpmDecimals),
                 format_fixed(m.temp_port_c, kTemperatureDecimals), format_fixed(m.temp_stb_c, kTemperatureDecimals),
                 format_fixed(m.power_port_w, kPowerDecimals), format_fixed(m.power_stb_w, kPowerDecimals),
                 format_fixed(m.power_total_w, kPowerDecimals), std::to_string(m.battery_count)});
}

std::string encode(const OtterMode& mode) {
  return encode_sentence(kPmarMod, {mode.mode, format_fixed(mode.fuel_fraction, kFuelDecimals)});
}

std::string encode(const OtterError& error) { return encode_sentence(kPmarErr, {error.description}); }

std::string encode(const OtterManual& manual) {
  const OtterManual m = normalise_manual(manual);
  return encode_sentence(kPmarMan, {format_fixed(m.force_x, kManualDecimals), format_fixed(m.force_y, kManualDecimals),
                                    format_fixed(m.torque_z, kManualDecimals)});
}

std::string encode(const OtterCourse& course) {
  return encode_sentence(kPmarCrs, {format_fixed(wrap_course_deg(course.course_deg, kCourseDecimals), kCourseDecimals),
                                    format_fixed(course.speed_mps, kSpeedDecimals)});
}

std::string encode(const OtterStation& station) {
  std::vector<std::string> f;
  f.reserve(kStaFields);
  append_angle(f, station.lat_deg, kMaxLatitudeDeg, kLatitudeDegreeDigits, 'N', 'S');
  append_angle(f, station.lon_deg, kMaxLongitudeDeg, kLongitudeDegreeDigits, 'E', 'W');
  f.push_back(format_fixed(station.speed_mps, kSpeedDecimals));
  return encode_sentence(kPmarSta, f);
}

std::string encode(const OtterAbort&) { return encode_sentence(kPmarAbt, {}); }

// The decoders read fields by their position in the sentence (the OBS's field
// order, shown in nmea.hpp and docs/bridges_and_hardware.md).

NmeaError decode(const NmeaSentence& s, OtterGps& out) {
  if (const NmeaError e = check_shape(s, kPmarGps, kGpsFields); e != NmeaError::kOk) return e;
  OtterGps v;
  FieldReader r(s.fields);
  r.time(0, v.utc_time_s);
  r.angle(1, kMaxLatitudeDeg, 'N', 'S', v.lat_deg);
  r.angle(3, kMaxLongitudeDeg, 'E', 'W', v.lon_deg);
  r.number(5, -kInfinity, kInfinity, v.alt_m);
  r.number(6, 0.0, kMaxSpeedKnots, v.sog_knots);
  r.number(7, 0.0, kFullTurnDeg, v.cog_deg);
  if (!r.failed()) out = v;
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterImu& out) {
  if (const NmeaError e = check_shape(s, kPmarImu, kImuFields); e != NmeaError::kOk) return e;
  OtterImu v;
  FieldReader r(s.fields);
  r.number(0, -kHalfTurnDeg, kHalfTurnDeg, v.roll_deg);
  r.number(1, -kHalfTurnDeg, kHalfTurnDeg, v.pitch_deg);
  r.number(2, -kMaxAbsYawDeg, kMaxAbsYawDeg, v.yaw_deg);
  r.number(3, -kMaxAbsRateDps, kMaxAbsRateDps, v.roll_rate_dps);
  r.number(4, -kMaxAbsRateDps, kMaxAbsRateDps, v.pitch_rate_dps);
  r.number(5, -kMaxAbsRateDps, kMaxAbsRateDps, v.yaw_rate_dps);
  if (!r.failed()) out = v;
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterMotors& out) {
  if (const NmeaError e = check_shape(s, kPmarOtr, kOtrFields); e != NmeaError::kOk) return e;
  OtterMotors v;
  FieldReader r(s.fields);
  r.number(0, 0.0, kInfinity, v.rpm_port);
  r.number(1, 0.0, kInfinity, v.rpm_stb);
  r.number(2, kAbsoluteZeroC, kInfinity, v.temp_port_c);
  r.number(3, kAbsoluteZeroC, kInfinity, v.temp_stb_c);
  r.number(4, -kInfinity, kInfinity, v.power_port_w);
  r.number(5, -kInfinity, kInfinity, v.power_stb_w);
  r.number(6, -kInfinity, kInfinity, v.power_total_w);
  r.count(7, v.battery_count);
  if (!r.failed()) out = v;
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterMode& out) {
  if (const NmeaError e = check_shape(s, kPmarMod, kModFields); e != NmeaError::kOk) return e;
  if (s.fields[0].empty()) return NmeaError::kEmptyField;
  OtterMode v;
  v.mode = s.fields[0];
  FieldReader r(s.fields);
  r.number(1, 0.0, 1.0, v.fuel_fraction);
  if (!r.failed()) out = v;
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterError& out) {
  if (s.id != kPmarErr) return NmeaError::kWrongSentence;
  if (s.fields.empty()) return NmeaError::kFieldCount;
  std::string description = s.fields.front();
  for (std::size_t i = 1; i < s.fields.size(); ++i) {
    description.push_back(kSeparator);
    description += s.fields[i];
  }
  out.description = std::move(description);
  return NmeaError::kOk;
}

NmeaError decode(const NmeaSentence& s, OtterManual& out) {
  if (const NmeaError e = check_shape(s, kPmarMan, kManFields); e != NmeaError::kOk) return e;
  OtterManual v;
  FieldReader r(s.fields);
  r.number(0, -1.0, 1.0, v.force_x);
  r.number(1, -1.0, 1.0, v.force_y);
  r.number(2, -1.0, 1.0, v.torque_z);
  if (!r.failed()) out = normalise_manual(v);
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterCourse& out) {
  if (const NmeaError e = check_shape(s, kPmarCrs, kCrsFields); e != NmeaError::kOk) return e;
  OtterCourse v;
  FieldReader r(s.fields);
  r.number(0, 0.0, kFullTurnDeg, v.course_deg);
  r.number(1, 0.0, kMaxSpeedMps, v.speed_mps);
  if (!r.failed()) out = v;
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterStation& out) {
  if (const NmeaError e = check_shape(s, kPmarSta, kStaFields); e != NmeaError::kOk) return e;
  OtterStation v;
  FieldReader r(s.fields);
  r.angle(0, kMaxLatitudeDeg, 'N', 'S', v.lat_deg);
  r.angle(2, kMaxLongitudeDeg, 'E', 'W', v.lon_deg);
  r.number(4, 0.0, kMaxSpeedMps, v.speed_mps);
  if (!r.failed()) out = v;
  return r.error();
}

NmeaError decode(const NmeaSentence& s, OtterAbort& out) {
  if (s.id != kPmarAbt) return NmeaError::kWrongSentence;
  if (!std::all_of(s.fields.begin(), s.fields.end(), [](const std::string& f) { return f.empty(); })) {
    return NmeaError::kFieldCount;
  }
  out = OtterAbort{};
  return NmeaError::kOk;
}

}  // namespace tandem::core
