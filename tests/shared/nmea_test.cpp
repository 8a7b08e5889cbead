#include "shared/core/nmea.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace tandem::core {
namespace {

// The line without its "\r\n".
std::string strip(const std::string& line) { return line.substr(0, line.size() - 2); }

// Parses a line that must be valid.
NmeaSentence parse_ok(const std::string& line) {
  const NmeaParseResult r = parse_sentence(line);
  EXPECT_TRUE(r.ok()) << line << ": " << to_string(r.error);
  return r.sentence;
}

// A sentence with a correct checksum around an arbitrary body.
std::string with_checksum(const std::string& body) { return "$" + body + "*" + nmea_checksum_hex(body) + "\r\n"; }

// --- framing -------------------------------------------------------------------

TEST(NmeaChecksum, MatchesKnownSentences) {
  // By hand, "PMARABT": P 0x50 ^ M 0x4D = 0x1D; ^ A 0x41 = 0x5C; ^ R 0x52 =
  // 0x0E; ^ A 0x41 = 0x4F; ^ B 0x42 = 0x0D; ^ T 0x54 = 0x59.
  EXPECT_EQ(nmea_checksum_hex("PMARABT"), "59");
  // The NMEA 0183 textbook GGA example, published with checksum 47.
  EXPECT_EQ(nmea_checksum_hex("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), "47");
  EXPECT_EQ(nmea_checksum_hex(""), "00");
  EXPECT_EQ(nmea_checksum_hex("\x0a"), "0A");  // upper case, zero-padded
}

TEST(NmeaEncode, FramesFieldsAndChecksum) {
  EXPECT_EQ(encode_sentence("PMARMAN", {"0.500", "0.000", "-0.200"}),
            "$PMARMAN,0.500,0.000,-0.200*" + nmea_checksum_hex("PMARMAN,0.500,0.000,-0.200") + "\r\n");
  EXPECT_EQ(encode_sentence("PMARABT", {}), "$PMARABT*59\r\n");
  EXPECT_EQ(encode_sentence("PMARERR", {""}), "$PMARERR,*" + nmea_checksum_hex("PMARERR,") + "\r\n");
  // Bytes that would break the framing are replaced.
  const std::string sanitised = encode_sentence("PMARERR", {"a,b*c$d\r\n\x01"});
  EXPECT_EQ(sanitised.substr(0, 20), "$PMARERR,a_b_c_d___*");
  EXPECT_TRUE(parse_sentence(sanitised).ok());
}

TEST(NmeaParse, SplitsIdAndFieldsAndAcceptsTerminators) {
  const std::string line = "$PMARMAN,0.500,,-0.200*" + nmea_checksum_hex("PMARMAN,0.500,,-0.200");
  for (const std::string& l : {line, line + "\r\n", line + "\n", line + "\r"}) {
    const NmeaParseResult r = parse_sentence(l);
    ASSERT_TRUE(r.ok()) << to_string(r.error);
    EXPECT_EQ(r.sentence.id, "PMARMAN");
    EXPECT_EQ(r.sentence.fields, (std::vector<std::string>{"0.500", "", "-0.200"}));
  }
  // Lower-case hex digits are accepted ("$PMAR...*5a" as well as "*5A").
  const std::string body = "PMARMOD,MAN,0.5";
  std::string lower = "$" + body + "*" + nmea_checksum_hex(body);
  lower[lower.size() - 1] = static_cast<char>(std::tolower(lower[lower.size() - 1]));
  lower[lower.size() - 2] = static_cast<char>(std::tolower(lower[lower.size() - 2]));
  EXPECT_TRUE(parse_sentence(lower).ok());
  // No fields at all.
  const NmeaParseResult abort = parse_sentence("$PMARABT*59");
  ASSERT_TRUE(abort.ok());
  EXPECT_EQ(abort.sentence.id, "PMARABT");
  EXPECT_TRUE(abort.sentence.fields.empty());
}

TEST(NmeaParse, NamesEveryRejection) {
  EXPECT_EQ(parse_sentence("").error, NmeaError::kEmpty);
  EXPECT_EQ(parse_sentence("\r\n").error, NmeaError::kEmpty);
  EXPECT_EQ(parse_sentence("PMARABT*59").error, NmeaError::kNoStart);
  EXPECT_EQ(parse_sentence(" $PMARABT*59").error, NmeaError::kNoStart);
  EXPECT_EQ(parse_sentence("$PMARABT").error, NmeaError::kNoChecksum);
  EXPECT_EQ(parse_sentence("$PMARABT*").error, NmeaError::kBadChecksumHex);
  EXPECT_EQ(parse_sentence("$PMARABT*5").error, NmeaError::kBadChecksumHex);
  EXPECT_EQ(parse_sentence("$PMARABT*5G").error, NmeaError::kBadChecksumHex);
  EXPECT_EQ(parse_sentence("$PMARABT*591").error, NmeaError::kBadChecksumHex);
  EXPECT_EQ(parse_sentence("$PMARABT*58").error, NmeaError::kChecksumMismatch);
  EXPECT_EQ(parse_sentence("$PMARMAN,1.0000,0.0000,0.0000*00").error, NmeaError::kChecksumMismatch);
  EXPECT_EQ(parse_sentence(with_checksum(",1,2")).error, NmeaError::kBadId);
  EXPECT_EQ(parse_sentence(with_checksum("PM-AR,1")).error, NmeaError::kBadId);
  EXPECT_EQ(parse_sentence(with_checksum("PMARERR,tab\there")).error, NmeaError::kBadCharacter);
  EXPECT_EQ(parse_sentence(with_checksum("PMARERR,caf\xc3\xa9")).error, NmeaError::kBadCharacter);
  EXPECT_EQ(parse_sentence(with_checksum("PMAR$ERR")).error, NmeaError::kBadCharacter);
  EXPECT_EQ(parse_sentence(std::string("$PMARABT\0*59", 12)).error, NmeaError::kBadCharacter);
  // '\r' inside the line (not the terminator) is a bad character.
  EXPECT_EQ(parse_sentence("$PMARABT\r*59").error, NmeaError::kBadCharacter);
}

TEST(NmeaParse, CapsTheLength) {
  // '$' + body + '*hh' = kNmeaMaxSentenceBytes exactly: accepted; one more: refused.
  const std::size_t body_bytes = kNmeaMaxSentenceBytes - 4;
  const std::string longest = "PMARERR," + std::string(body_bytes - 8, 'x');
  ASSERT_EQ(strip(with_checksum(longest)).size(), kNmeaMaxSentenceBytes);
  EXPECT_TRUE(parse_sentence(with_checksum(longest)).ok());
  EXPECT_EQ(parse_sentence(with_checksum(longest + "x")).error, NmeaError::kTooLong);
  EXPECT_EQ(parse_sentence(std::string(100000, '$')).error, NmeaError::kTooLong);
}

TEST(NmeaParse, ErrorNamesAreDistinct) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kNmeaErrorCount; ++i) {
    const std::string name = to_string(static_cast<NmeaError>(i));
    EXPECT_NE(name, "unknown_error");
    names.insert(name);
  }
  EXPECT_EQ(names.size(), kNmeaErrorCount);
}

// --- stream splitter -------------------------------------------------------------

TEST(NmeaSplitter, ReassemblesSentencesSplitAcrossChunks) {
  const std::string a = encode(OtterManual{0.5, 0.0, -0.2});
  const std::string b = encode(OtterAbort{});
  const std::string stream = a + b;
  NmeaStreamSplitter splitter;
  std::vector<std::string> lines;
  for (const char c : stream) {  // one byte at a time: the worst split
    for (std::string& l : splitter.feed(std::string_view(&c, 1))) lines.push_back(std::move(l));
  }
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], strip(a));
  EXPECT_EQ(lines[1], strip(b));
  EXPECT_EQ(splitter.overlong(), 0u);
  EXPECT_EQ(splitter.fragments(), 0u);

  // A split in the middle of the "\r\n" and "\n"-only terminators.
  NmeaStreamSplitter s2;
  EXPECT_TRUE(s2.feed("$PMARABT*59\r").empty());
  EXPECT_EQ(s2.feed("\n$PMARABT*59\n"), (std::vector<std::string>{"$PMARABT*59", "$PMARABT*59"}));
}

TEST(NmeaSplitter, DropsGarbageBetweenSentencesAndCountsIt) {
  const std::string a = encode(OtterManual{0.1, 0.0, 0.0});
  const std::string b = encode(OtterCourse{90.0, 1.0});
  NmeaStreamSplitter splitter;
  std::vector<std::string> lines;
  const std::vector<std::string> chunks = {
      "\x01\x02noise\r\n",           // a garbage line: 1 fragment
      a.substr(0, 10),               // a sentence split in two ...
      a.substr(10) + "junk-no-eol",  // ... then garbage without a newline: fragment 2
      b,                             // '$' resyncs: b is not lost
      "$PMARMAN,0.1",                // cut short by the next '$': fragment 3
      b,
      "\r\n\r\n  \n",  // blank lines are not garbage
  };
  for (const std::string& chunk : chunks) {
    for (std::string& l : splitter.feed(chunk)) lines.push_back(std::move(l));
  }
  EXPECT_EQ(lines, (std::vector<std::string>{strip(a), strip(b), strip(b)}));
  EXPECT_EQ(splitter.fragments(), 3u);
  EXPECT_EQ(splitter.overlong(), 0u);
  for (const std::string& l : lines) EXPECT_TRUE(parse_sentence(l).ok());
}

TEST(NmeaSplitter, DropsOverlongLinesAndRecovers) {
  NmeaStreamSplitter splitter(64);
  const std::string good = encode(OtterAbort{});
  std::vector<std::string> lines = splitter.feed("$" + std::string(1000, 'A'));
  EXPECT_TRUE(lines.empty());
  EXPECT_EQ(splitter.overlong(), 1u);
  lines = splitter.feed(std::string(1000, 'B') + "\r\n" + good);
  EXPECT_EQ(lines, (std::vector<std::string>{strip(good)}));
  EXPECT_EQ(splitter.overlong(), 1u);  // one line, one count
  // Exactly at the cap (64 bytes + "\r\n") is kept; 65 is dropped.
  const std::string at_cap = "$" + std::string(63, 'C');
  EXPECT_EQ(splitter.feed(at_cap + "\r\n"), (std::vector<std::string>{at_cap}));
  EXPECT_TRUE(splitter.feed(at_cap + "C\r\n").empty());
  EXPECT_EQ(splitter.overlong(), 2u);
  // reset() forgets a partial line.
  EXPECT_TRUE(splitter.feed("$PMARA").empty());
  splitter.reset();
  EXPECT_TRUE(splitter.feed("BT*59\r\n").size() == 0u);
}

// --- typed sentences: round trips ------------------------------------------------

TEST(NmeaTyped, GpsRoundTripsAndPadsDegrees) {
  const OtterGps in{45296.78, 63.4412345678, 10.3951234567, 1.25, 3.456, 271.5};
  const std::string line = encode(in);
  const NmeaSentence s = parse_ok(line);
  EXPECT_EQ(s.fields[0], "123456.78");  // 12:34:56.78
  EXPECT_EQ(s.fields[2], "N");
  EXPECT_EQ(s.fields[4], "E");
  OtterGps out;
  ASSERT_EQ(decode(s, out), NmeaError::kOk);
  EXPECT_NEAR(out.utc_time_s, in.utc_time_s, 1e-9);
  // 1e-6 minute = 1.7e-8 deg (1.9 mm).
  EXPECT_NEAR(out.lat_deg, in.lat_deg, 1e-8);
  EXPECT_NEAR(out.lon_deg, in.lon_deg, 1e-8);
  EXPECT_NEAR(out.alt_m, in.alt_m, 1e-9);
  EXPECT_NEAR(out.sog_knots, in.sog_knots, 1e-9);
  EXPECT_NEAR(out.cog_deg, in.cog_deg, 1e-9);

  // South/west, small angles: the degrees keep their 2 / 3 digits, as the
  // public driver slices them.
  const OtterGps sw{0.0, -5.5, -0.25, -3.0, 0.0, 0.0};
  const NmeaSentence s2 = parse_ok(encode(sw));
  EXPECT_EQ(s2.fields[0], "000000.00");
  EXPECT_EQ(s2.fields[1], "0530.000000");
  EXPECT_EQ(s2.fields[2], "S");
  EXPECT_EQ(s2.fields[3], "00015.000000");
  EXPECT_EQ(s2.fields[4], "W");
  OtterGps out2;
  ASSERT_EQ(decode(s2, out2), NmeaError::kOk);
  EXPECT_NEAR(out2.lat_deg, -5.5, 1e-12);
  EXPECT_NEAR(out2.lon_deg, -0.25, 1e-12);

  // Time and course wrap; minutes that round to 60 carry into the degrees.
  const OtterGps edge{86399.999, 63.0 + 59.99999995 / 60.0, 179.9999999999, 0.0, 0.0, 359.999};
  const NmeaSentence s3 = parse_ok(encode(edge));
  EXPECT_EQ(s3.fields[0], "000000.00");
  EXPECT_EQ(s3.fields[1], "6400.000000");
  EXPECT_EQ(s3.fields[3], "18000.000000");
  EXPECT_EQ(s3.fields[7], "0.00");
  EXPECT_EQ(decode(s3, out2), NmeaError::kOk);
}

TEST(NmeaTyped, ImuRoundTrips) {
  const OtterImu in{-1.25, 2.5, 359.875, -0.5, 0.25, -12.345};
  OtterImu out;
  ASSERT_EQ(decode(parse_ok(encode(in)), out), NmeaError::kOk);
  EXPECT_DOUBLE_EQ(out.roll_deg, in.roll_deg);
  EXPECT_DOUBLE_EQ(out.pitch_deg, in.pitch_deg);
  EXPECT_DOUBLE_EQ(out.yaw_deg, in.yaw_deg);
  EXPECT_DOUBLE_EQ(out.roll_rate_dps, in.roll_rate_dps);
  EXPECT_DOUBLE_EQ(out.pitch_rate_dps, in.pitch_rate_dps);
  EXPECT_DOUBLE_EQ(out.yaw_rate_dps, in.yaw_rate_dps);
}

TEST(NmeaTyped, MotorsRoundTrip) {
  const OtterMotors in{812.5, 790.0, 31.5, 30.5, 120.5, 118.0, 238.5, 2};
  OtterMotors out;
  ASSERT_EQ(decode(parse_ok(encode(in)), out), NmeaError::kOk);
  EXPECT_DOUBLE_EQ(out.rpm_port, 812.5);
  EXPECT_DOUBLE_EQ(out.rpm_stb, 790.0);
  EXPECT_DOUBLE_EQ(out.temp_port_c, 31.5);
  EXPECT_DOUBLE_EQ(out.temp_stb_c, 30.5);
  EXPECT_DOUBLE_EQ(out.power_port_w, 120.5);
  EXPECT_DOUBLE_EQ(out.power_stb_w, 118.0);
  EXPECT_DOUBLE_EQ(out.power_total_w, 238.5);
  EXPECT_EQ(out.battery_count, 2);
}

TEST(NmeaTyped, ModeAndErrorRoundTrip) {
  OtterMode mode;
  ASSERT_EQ(decode(parse_ok(encode(OtterMode{"CRS", 0.75})), mode), NmeaError::kOk);
  EXPECT_EQ(mode.mode, "CRS");
  EXPECT_DOUBLE_EQ(mode.fuel_fraction, 0.75);

  OtterError error;
  ASSERT_EQ(decode(parse_ok(encode(OtterError{"Thruster 1 overheated"})), error), NmeaError::kOk);
  EXPECT_EQ(error.description, "Thruster 1 overheated");
  // A real OBS that puts commas in the text: joined back.
  ASSERT_EQ(decode(parse_ok(with_checksum("PMARERR,low battery, 10 %")), error), NmeaError::kOk);
  EXPECT_EQ(error.description, "low battery, 10 %");
}

TEST(NmeaTyped, CommandsRoundTrip) {
  OtterManual manual;
  const std::string man = encode(OtterManual{0.5, 0.0, -0.2});
  EXPECT_EQ(man, "$PMARMAN,0.5000,0.0000,-0.2000*" + nmea_checksum_hex("PMARMAN,0.5000,0.0000,-0.2000") + "\r\n");
  ASSERT_EQ(decode(parse_ok(man), manual), NmeaError::kOk);
  EXPECT_DOUBLE_EQ(manual.force_x, 0.5);
  EXPECT_DOUBLE_EQ(manual.force_y, 0.0);
  EXPECT_DOUBLE_EQ(manual.torque_z, -0.2);

  OtterCourse course;
  ASSERT_EQ(decode(parse_ok(encode(OtterCourse{-90.0, 1.5})), course), NmeaError::kOk);
  EXPECT_DOUBLE_EQ(course.course_deg, 270.0);  // wrapped into [0, 360)
  EXPECT_DOUBLE_EQ(course.speed_mps, 1.5);

  OtterStation station;
  ASSERT_EQ(decode(parse_ok(encode(OtterStation{-63.44, -10.395, 0.5})), station), NmeaError::kOk);
  EXPECT_NEAR(station.lat_deg, -63.44, 1e-9);
  EXPECT_NEAR(station.lon_deg, -10.395, 1e-9);
  EXPECT_DOUBLE_EQ(station.speed_mps, 0.5);

  OtterAbort abort;
  EXPECT_EQ(encode(abort), "$PMARABT*59\r\n");
  EXPECT_EQ(decode(parse_ok(encode(abort)), abort), NmeaError::kOk);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARABT,")), abort), NmeaError::kOk);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARABT,1")), abort), NmeaError::kFieldCount);
}

TEST(NmeaTyped, ManualCommandsAreNormalised) {
  // Each component clamped to [-1, 1], then the norm scaled down to 1.
  const OtterManual n = normalise_manual(OtterManual{2.0, 0.0, 2.0});
  EXPECT_NEAR(n.force_x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(n.torque_z, std::sqrt(0.5), 1e-12);
  const OtterManual small = normalise_manual(OtterManual{0.3, 0.0, -0.4});
  EXPECT_DOUBLE_EQ(small.force_x, 0.3);
  EXPECT_DOUBLE_EQ(small.torque_z, -0.4);
  const OtterManual nan = normalise_manual(OtterManual{std::nan(""), 0.0, 0.5});
  EXPECT_EQ(nan.force_x, 0.0);
  EXPECT_EQ(nan.torque_z, 0.0);
  EXPECT_EQ(strip(encode(OtterManual{2.0, 0.0, 2.0})).substr(0, 30), "$PMARMAN,0.7071,0.0000,0.7071*");
  // The receiver scales a too-long vector down as the OBS does.
  OtterManual out;
  ASSERT_EQ(decode(parse_ok(with_checksum("PMARMAN,0.8,0,0.8")), out), NmeaError::kOk);
  EXPECT_NEAR(std::hypot(out.force_x, out.torque_z), 1.0, 1e-12);
  EXPECT_NEAR(out.force_x, out.torque_z, 1e-12);
}

// --- typed sentences: rejections ---------------------------------------------------

TEST(NmeaTyped, RejectsWrongIdAndFieldCount) {
  OtterGps gps;
  OtterImu imu;
  EXPECT_EQ(decode(parse_ok(encode(OtterImu{})), gps), NmeaError::kWrongSentence);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARIMU,1,2,3,4,5")), imu), NmeaError::kFieldCount);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARIMU,1,2,3,4,5,6,7")), imu), NmeaError::kFieldCount);
  OtterManual manual;
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARMAN,0.5,0.0")), manual), NmeaError::kFieldCount);
  OtterError error;
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARERR")), error), NmeaError::kFieldCount);
}

TEST(NmeaTyped, RejectsBadNumbers) {
  OtterImu imu{1, 2, 3, 4, 5, 6};
  const auto imu_with_yaw = [](const std::string& yaw) {
    return parse_ok(with_checksum("PMARIMU,0,0," + yaw + ",0,0,0"));
  };
  EXPECT_EQ(decode(imu_with_yaw("nan"), imu), NmeaError::kNotFinite);
  EXPECT_EQ(decode(imu_with_yaw("NaN"), imu), NmeaError::kNotFinite);
  EXPECT_EQ(decode(imu_with_yaw("inf"), imu), NmeaError::kNotFinite);
  EXPECT_EQ(decode(imu_with_yaw("-infinity"), imu), NmeaError::kNotFinite);
  EXPECT_EQ(decode(imu_with_yaw("1e999"), imu), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(imu_with_yaw(""), imu), NmeaError::kEmptyField);
  EXPECT_EQ(decode(imu_with_yaw("1.2.3"), imu), NmeaError::kBadNumber);
  EXPECT_EQ(decode(imu_with_yaw("0x10"), imu), NmeaError::kBadNumber);
  EXPECT_EQ(decode(imu_with_yaw("12 "), imu), NmeaError::kBadNumber);
  EXPECT_EQ(decode(imu_with_yaw("abc"), imu), NmeaError::kBadNumber);
  EXPECT_EQ(decode(imu_with_yaw("+-1"), imu), NmeaError::kBadNumber);
  EXPECT_EQ(decode(imu_with_yaw("361"), imu), NmeaError::kOutOfRange);
  EXPECT_DOUBLE_EQ(imu.yaw_deg, 3.0);  // untouched by the failed decodes
  EXPECT_EQ(decode(imu_with_yaw("+1.5e2"), imu), NmeaError::kOk);
  EXPECT_DOUBLE_EQ(imu.yaw_deg, 150.0);
  // A NaN that the encoder was given goes out as an empty field.
  EXPECT_EQ(decode(parse_ok(encode(OtterImu{0, 0, std::nan(""), 0, 0, 0})), imu), NmeaError::kEmptyField);
}

TEST(NmeaTyped, RejectsOutOfRangeValues) {
  OtterManual manual;
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARMAN,1.5,0,0")), manual), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARMAN,0,0,-1.0001")), manual), NmeaError::kOutOfRange);
  OtterMode mode;
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARMOD,MAN,1.2")), mode), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARMOD,,0.5")), mode), NmeaError::kEmptyField);
  OtterMotors motors;
  EXPECT_EQ(decode(parse_ok(with_checksum("PMAROTR,-10,0,20,20,0,0,0,1")), motors),
            NmeaError::kOutOfRange);  // rpm is never negative
  EXPECT_EQ(decode(parse_ok(with_checksum("PMAROTR,10,0,20,20,0,0,0,1.5")), motors),
            NmeaError::kBadNumber);  // battery count is an integer
  EXPECT_EQ(decode(parse_ok(with_checksum("PMAROTR,10,0,20,20,0,0,0,-1")), motors), NmeaError::kOutOfRange);
  OtterCourse course;
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARCRS,400,1")), course), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(parse_ok(with_checksum("PMARCRS,90,-1")), course), NmeaError::kOutOfRange);
}

TEST(NmeaTyped, RejectsBadPositionsAndTimes) {
  const auto gps = [](const std::string& time, const std::string& lat, const std::string& ns, const std::string& lon,
                      const std::string& ew) {
    return parse_ok(with_checksum("PMARGPS," + time + "," + lat + "," + ns + "," + lon + "," + ew + ",0,0,0"));
  };
  OtterGps out;
  EXPECT_EQ(decode(gps("123519.00", "6326.4", "N", "01023.7", "E"), out), NmeaError::kOk);
  EXPECT_EQ(decode(gps("123519", "6326.4", "N", "01023.7", "E"), out), NmeaError::kOk);
  EXPECT_EQ(decode(gps("123519.00", "6360.0", "N", "01023.7", "E"), out),
            NmeaError::kOutOfRange);  // 60 minutes
  EXPECT_EQ(decode(gps("123519.00", "9100.0", "N", "01023.7", "E"), out), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(gps("123519.00", "-6326.4", "N", "01023.7", "E"), out), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(gps("123519.00", "6326.4", "N", "18100.0", "E"), out), NmeaError::kOutOfRange);
  EXPECT_EQ(decode(gps("123519.00", "6326.4", "X", "01023.7", "E"), out), NmeaError::kBadHemisphere);
  EXPECT_EQ(decode(gps("123519.00", "6326.4", "N", "01023.7", "N"), out), NmeaError::kBadHemisphere);
  EXPECT_EQ(decode(gps("123519.00", "6326.4", "NS", "01023.7", "E"), out), NmeaError::kBadHemisphere);
  EXPECT_EQ(decode(gps("123519.00", "", "N", "01023.7", "E"), out), NmeaError::kEmptyField);
  EXPECT_EQ(decode(gps("243519.00", "6326.4", "N", "01023.7", "E"), out), NmeaError::kBadTime);
  EXPECT_EQ(decode(gps("126019.00", "6326.4", "N", "01023.7", "E"), out), NmeaError::kBadTime);
  EXPECT_EQ(decode(gps("123560.00", "6326.4", "N", "01023.7", "E"), out), NmeaError::kBadTime);
  EXPECT_EQ(decode(gps("1235", "6326.4", "N", "01023.7", "E"), out), NmeaError::kBadTime);
  EXPECT_EQ(decode(gps("12351a.00", "6326.4", "N", "01023.7", "E"), out), NmeaError::kBadTime);
  EXPECT_EQ(decode(gps("123519.0e", "6326.4", "N", "01023.7", "E"), out), NmeaError::kBadTime);
  EXPECT_EQ(decode(gps("", "6326.4", "N", "01023.7", "E"), out), NmeaError::kEmptyField);
}

// --- robustness --------------------------------------------------------------------

// Every decoder on one sentence; must never crash whatever the input.
void decode_all(const NmeaSentence& s) {
  OtterGps gps;
  OtterImu imu;
  OtterMotors motors;
  OtterMode mode;
  OtterError error;
  OtterManual manual;
  OtterCourse course;
  OtterStation station;
  OtterAbort abort;
  (void)decode(s, gps);
  (void)decode(s, imu);
  (void)decode(s, motors);
  (void)decode(s, mode);
  (void)decode(s, error);
  (void)decode(s, manual);
  (void)decode(s, course);
  (void)decode(s, station);
  (void)decode(s, abort);
  if (decode(s, manual) == NmeaError::kOk) {
    // Whatever got through is a valid, normalised command.
    EXPECT_TRUE(std::isfinite(manual.force_x) && std::isfinite(manual.torque_z));
    EXPECT_LE(std::hypot(manual.force_x, manual.force_y, manual.torque_z), 1.0 + 1e-12);
  }
}

TEST(NmeaRobustness, RandomAndMutatedInputNeverCrashes) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::vector<std::string> seeds = {
      encode(OtterGps{45296.78, 63.44, 10.395, 1.0, 3.0, 271.5}),
      encode(OtterImu{1, 2, 3, 4, 5, 6}),
      encode(OtterMotors{1, 2, 3, 4, 5, 6, 7, 8}),
      encode(OtterMode{"MAN", 0.5}),
      encode(OtterManual{0.5, 0, -0.2}),
      encode(OtterStation{63.44, 10.395, 0.5}),
  };
  const std::string alphabet = "$*,.-+0123456789eEnNaAiIfFsSwW\r\n PMARGPSIMU";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  NmeaStreamSplitter splitter;
  std::size_t parsed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line = seeds[static_cast<std::size_t>(i) % seeds.size()];
    const int mutations = 1 + i % 4;
    for (int m = 0; m < mutations; ++m) {
      const std::size_t at = static_cast<std::size_t>(byte(rng)) % line.size();
      switch (byte(rng) % 3) {
        case 0:
          line[at] = static_cast<char>(byte(rng));
          break;
        case 1:
          line.insert(at, 1, alphabet[pick(rng)]);
          break;
        default:
          line.erase(at, 1);
          if (line.empty()) line = "$";
          break;
      }
    }
    // Half of the time, repair the checksum so the content reaches the decoders.
    const std::size_t star = line.rfind('*');
    if (i % 2 == 0 && !line.empty() && line[0] == '$' && star != std::string::npos && star > 0) {
      line = line.substr(0, star + 1) + nmea_checksum_hex(line.substr(1, star - 1));
    }
    const NmeaParseResult r = parse_sentence(line);
    if (r.ok()) {
      ++parsed;
      decode_all(r.sentence);
      // Property: a parsed sentence re-encodes to a line that parses to the same thing.
      const NmeaParseResult again = parse_sentence(encode_sentence(r.sentence.id, r.sentence.fields));
      ASSERT_TRUE(again.ok());
      EXPECT_EQ(again.sentence.id, r.sentence.id);
      EXPECT_EQ(again.sentence.fields, r.sentence.fields);
    }
    for (const std::string& l : splitter.feed(line)) {
      EXPECT_FALSE(l.empty());
      EXPECT_EQ(l.front(), '$');
      EXPECT_LE(l.size(), kNmeaMaxSentenceBytes);
      (void)parse_sentence(l);
    }
  }
  EXPECT_GT(parsed, 1000u);  // the decoders did see content
  // Pure noise.
  std::string noise(1 << 16, '\0');
  for (char& c : noise) c = static_cast<char>(byte(rng));
  for (std::size_t at = 0; at < noise.size(); at += 997) {
    (void)parse_sentence(noise.substr(at, 300));
    for (const std::string& l : splitter.feed(noise.substr(at, 997))) (void)parse_sentence(l);
  }
}

}  // namespace
}  // namespace tandem::core
