// The Maritime Robotics Otter's OBS control protocol: NMEA 0183-style framing
// and the typed PMAR* sentences (docs/bridges_and_hardware.md).
//
// Why: a hardware bridge talks to the real Otter over TCP with these
// sentences, and the simulator's OBS emulator (sim/otter_emulator.hpp) speaks
// the same ones, so one parser/encoder serves both ends and is tested once.
//
// Framing: "$<talker><id>,<field>,...*<hh>\r\n"; hh = two hex digits, the XOR
// of every byte between '$' and '*'. The Otter's talker is "P" (proprietary)
// and its ids start with "MAR", so the id field reads e.g. "PMARGPS".
//
// Robustness: nothing here throws or reads out of bounds on any input (the
// parser is meant to be fuzzed). Every rejection names its reason
// (NmeaError) so a caller can count bad input by reason; counting is the
// caller's business.
//
// Units on the wire, as the public Otter driver reads them (and as this
// module encodes and decodes them, unchanged):
//   PMARGPS  time = UTC hhmmss.ss (here: seconds of the day), lat/lon degrees
//            (ddmm.mmmm / dddmm.mmmm + hemisphere on the wire, signed decimal
//            degrees in OtterGps), alt m, sog knots, cog degrees [0, 360].
//   PMARIMU  roll, pitch, yaw in DEGREES and p, q, r in DEGREES PER SECOND
//            (the driver applies deg2rad to yaw and to r). Yaw is the
//            heading, clockwise from north, like psi (psi = yaw in radians).
//   PMAROTR  rpm (always >= 0: the sign of the propeller speed is not sent),
//            temperatures deg C, powers W, battery count.
//   PMARMOD  mode string ("MAN", "CRS", ...), fuel (battery) fraction [0, 1].
//   PMARMAN  force_x, force_y, torque_z normalised to [-1, 1], |v| <= 1
//            (force_y is always 0 on the Otter); torque_z > 0 turns the bow
//            to starboard, like tau_r.
//   PMARCRS  course degrees [0, 360], speed (taken as m/s: the reference does
//            not give the unit).
//   PMARSTA  lat/lon as PMARGPS, speed (m/s, same caveat).
//   PMARABT  no fields.
// Encoders write lat/lon minutes with 6 decimals (1.9 mm; the reference's
// "ddmm.mmmm" 4 decimals would be 0.19 m, too coarse for the emulator's
// 5 cm round-trip requirement) and zero-pad the degrees to 2 / 3 digits,
// which the public driver relies on. Decoders accept any number of decimals.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::core {

// Longest accepted sentence, '$' to the checksum digits, terminator excluded.
// NMEA 0183 allows 82 characters; the Otter's sentences fit in that, the
// headroom is for longer PMARERR descriptions.
inline constexpr std::size_t kNmeaMaxSentenceBytes = 256;

// Sentence ids (talker + sentence id).
inline constexpr std::string_view kPmarGps = "PMARGPS";
inline constexpr std::string_view kPmarImu = "PMARIMU";
inline constexpr std::string_view kPmarOtr = "PMAROTR";
inline constexpr std::string_view kPmarMod = "PMARMOD";
inline constexpr std::string_view kPmarErr = "PMARERR";
inline constexpr std::string_view kPmarMan = "PMARMAN";
inline constexpr std::string_view kPmarCrs = "PMARCRS";
inline constexpr std::string_view kPmarSta = "PMARSTA";
inline constexpr std::string_view kPmarAbt = "PMARABT";

// Why a line or a sentence was rejected. kOk is success. The values are
// dense from 0, so std::array<..., kNmeaErrorCount> indexed by
// static_cast<std::size_t>(error) counts them.
enum class NmeaError : std::uint8_t {
  kOk = 0,
  // Framing (parse_sentence, NmeaStreamSplitter)
  kEmpty,             // nothing (after removing the line terminator)
  kTooLong,           // longer than kNmeaMaxSentenceBytes
  kNoStart,           // does not start with '$' (or garbage between sentences)
  kBadCharacter,      // a byte outside printable ASCII, or '$' inside the sentence
  kNoChecksum,        // no '*'
  kBadChecksumHex,    // '*' not followed by exactly two hex digits
  kChecksumMismatch,  // the two hex digits are not the XOR of the body
  kBadId,             // empty id, or not letters/digits
  // Content (typed decoders; kUnknownSentence for dispatchers)
  kUnknownSentence,  // an id the receiver does not handle
  kWrongSentence,    // decoding a sentence as another type (id mismatch)
  kFieldCount,       // wrong number of fields
  kEmptyField,       // a required field is empty
  kBadNumber,        // not a number (or trailing characters)
  kNotFinite,        // NaN or infinity
  kOutOfRange,       // a number outside the field's range
  kBadHemisphere,    // not N/S (latitude) or E/W (longitude)
  kBadTime,          // not hhmmss[.ss] with hh < 24, mm < 60, ss < 60 (a leap second is refused)
};
inline constexpr std::size_t kNmeaErrorCount = static_cast<std::size_t>(NmeaError::kBadTime) + 1;
using NmeaErrorCounts = std::array<std::uint64_t, kNmeaErrorCount>;

// Short stable name ("checksum_mismatch", ...) for logs and counters.
const char* to_string(NmeaError error);

// Two upper-case hex digits: the XOR of every byte of `body` (the text
// between '$' and '*').
std::string nmea_checksum_hex(std::string_view body);

// "$" + talker_and_id + "," + fields joined by "," + "*hh\r\n". Bytes in a
// field that would break the framing (',', '*', '$', and anything outside
// printable ASCII 0x20..0x7E, CR/LF included) are replaced by '_'. No fields:
// "$PMARABT*59\r\n".
std::string encode_sentence(std::string_view talker_and_id, const std::vector<std::string>& fields);

struct NmeaSentence {
  std::string id;                   // talker + sentence id, e.g. "PMARGPS"
  std::vector<std::string> fields;  // after the id, possibly empty strings
};

struct NmeaParseResult {
  NmeaError error = NmeaError::kEmpty;
  NmeaSentence sentence;  // filled when error == kOk
  bool ok() const { return error == NmeaError::kOk; }
};

// Parses one line: "$...*hh", with or without a trailing "\r\n" / "\n" / "\r".
// Hex digits of either case are accepted. Checks, in this order: empty, too
// long, '$' start, characters, '*', hex, checksum, id. Never throws.
NmeaParseResult parse_sentence(std::string_view line);

// Splits a TCP byte stream into lines. Feed it arbitrary chunks; it returns
// each complete line (terminated by "\n" or "\r\n"; the terminator removed).
// A '$' always starts a new line, so garbage before or between sentences is
// dropped without losing the sentence after it; every returned line starts
// with '$'. Dropped input is counted: overlong() lines longer than
// max_line_bytes (discarded up to the next '\n' or '$'), fragments() runs of
// non-blank bytes that are not part of a sentence (noise between sentences,
// or a sentence cut short by a new '$'). Memory is bounded by max_line_bytes.
class NmeaStreamSplitter {
 public:
  explicit NmeaStreamSplitter(std::size_t max_line_bytes = kNmeaMaxSentenceBytes);

  std::vector<std::string> feed(std::string_view chunk);
  // Forgets a partial line (e.g. on a new connection); keeps the counters.
  void reset();

  std::uint64_t overlong() const { return overlong_; }
  std::uint64_t fragments() const { return fragments_; }

 private:
  enum class State { kIdle, kInLine, kDiscarding };
  void end_garbage();

  std::size_t max_line_bytes_;
  std::string line_;
  State state_ = State::kIdle;
  bool garbage_pending_ = false;
  std::uint64_t overlong_ = 0;
  std::uint64_t fragments_ = 0;
};

// ---------------------------------------------------------------------------
// Typed sentences. encode() returns the full line ("$...*hh\r\n"); a
// non-finite number, or a latitude/longitude beyond +-90/+-180 deg, is
// written as an empty field (NMEA's "no data"), which the decoder rejects. decode() checks the id (kWrongSentence), the
// field count (exact), then each field; `out` is written only on kOk.

// From the Otter.
struct OtterGps {
  double utc_time_s = 0.0;  // seconds since 00:00 UTC, [0, 86400); 1/100 s on the wire
  double lat_deg = 0.0;     // signed, north positive
  double lon_deg = 0.0;     // signed, east positive
  double alt_m = 0.0;
  double sog_knots = 0.0;  // >= 0
  double cog_deg = 0.0;    // [0, 360]; encode() wraps into [0, 360)
};

struct OtterImu {
  double roll_deg = 0.0;        // [-180, 180]
  double pitch_deg = 0.0;       // [-180, 180]
  double yaw_deg = 0.0;         // [-360, 360] accepted; the emulator sends [0, 360)
  double roll_rate_dps = 0.0;   // p
  double pitch_rate_dps = 0.0;  // q
  double yaw_rate_dps = 0.0;    // r
};

struct OtterMotors {      // PMAROTR
  double rpm_port = 0.0;  // >= 0
  double rpm_stb = 0.0;   // >= 0
  double temp_port_c = 0.0;
  double temp_stb_c = 0.0;
  double power_port_w = 0.0;  // any finite value (sensor offsets can read < 0)
  double power_stb_w = 0.0;
  double power_total_w = 0.0;
  int battery_count = 0;  // >= 0, an integer on the wire
};

struct OtterMode {
  std::string mode;            // non-empty
  double fuel_fraction = 0.0;  // [0, 1]
};

struct OtterError {
  // Free text. On decode, a description that contains commas (split into
  // several fields on the wire) is joined back with ','; encode() writes ','
  // as '_' (see encode_sentence).
  std::string description;
};

// To the Otter.
struct OtterManual {
  double force_x = 0.0;   // [-1, 1]
  double force_y = 0.0;   // [-1, 1], 0 on the Otter
  double torque_z = 0.0;  // [-1, 1]
};

struct OtterCourse {
  double course_deg = 0.0;  // [0, 360]; encode() wraps into [0, 360)
  double speed_mps = 0.0;   // >= 0
};

struct OtterStation {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double speed_mps = 0.0;  // >= 0
};

struct OtterAbort {};

// The OBS's normalisation of a manual command: each component clamped into
// [-1, 1], then, when the vector's norm is above 1, the vector scaled down
// to norm 1. Any non-finite component gives the zero command (no thrust
// from garbage). encode(OtterManual) applies it; decode() applies the norm
// scaling after rejecting components outside [-1, 1].
OtterManual normalise_manual(const OtterManual& command);

std::string encode(const OtterGps& gps);
std::string encode(const OtterImu& imu);
std::string encode(const OtterMotors& motors);
std::string encode(const OtterMode& mode);
std::string encode(const OtterError& error);
std::string encode(const OtterManual& manual);
std::string encode(const OtterCourse& course);
std::string encode(const OtterStation& station);
std::string encode(const OtterAbort& abort);

NmeaError decode(const NmeaSentence& sentence, OtterGps& out);
NmeaError decode(const NmeaSentence& sentence, OtterImu& out);
NmeaError decode(const NmeaSentence& sentence, OtterMotors& out);
NmeaError decode(const NmeaSentence& sentence, OtterMode& out);
NmeaError decode(const NmeaSentence& sentence, OtterError& out);
NmeaError decode(const NmeaSentence& sentence, OtterManual& out);
NmeaError decode(const NmeaSentence& sentence, OtterCourse& out);
NmeaError decode(const NmeaSentence& sentence, OtterStation& out);
// Accepts no fields, or only empty fields ("$PMARABT,*hh"): an abort is
// honoured when in doubt.
NmeaError decode(const NmeaSentence& sentence, OtterAbort& out);

}  // namespace tandem::core
