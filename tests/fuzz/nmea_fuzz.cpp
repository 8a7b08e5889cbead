// libFuzzer target for the Otter protocol's parser (shared/core/nmea.hpp):
// any bytes, split as a TCP stream would deliver them, then every line
// parsed and decoded as every sentence type. The parser promises never to
// throw, never to read out of bounds and to name a reason for every
// rejection; AddressSanitizer and UBSan watch the first two, the checks here
// the rest, and a decoded sentence must survive its own encoder: encoding it
// again gives a sentence that parses and decodes.
//   build/tests/fuzz/nmea_fuzz -runs=1000000    (the suite runs it briefly)
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "shared/core/nmea.hpp"

namespace {

using namespace tandem::core;

void require(bool ok) {
  if (!ok) std::abort();
}

template <class T>
void decode_and_round_trip(const NmeaSentence& sentence) {
  T value{};
  const NmeaError error = decode(sentence, value);
  require(static_cast<std::size_t>(error) < kNmeaErrorCount);
  if (error != NmeaError::kOk) return;
  const NmeaParseResult again = parse_sentence(encode(value));
  require(again.ok());
  T decoded{};
  require(decode(again.sentence, decoded) == NmeaError::kOk);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // The first byte chooses how the stream is cut into chunks.
  const std::size_t chunk = size > 0 ? 1 + data[0] % 64 : 1;
  NmeaStreamSplitter splitter;
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    for (const std::string& line : splitter.feed(bytes.substr(at, chunk))) {
      require(!line.empty() && line.front() == '$');
      const NmeaParseResult r = parse_sentence(line);
      require(static_cast<std::size_t>(r.error) < kNmeaErrorCount);
      require(to_string(r.error) != nullptr);
      if (!r.ok()) continue;
      decode_and_round_trip<OtterGps>(r.sentence);
      decode_and_round_trip<OtterImu>(r.sentence);
      decode_and_round_trip<OtterMotors>(r.sentence);
      decode_and_round_trip<OtterMode>(r.sentence);
      decode_and_round_trip<OtterError>(r.sentence);
      decode_and_round_trip<OtterManual>(r.sentence);
      decode_and_round_trip<OtterCourse>(r.sentence);
      decode_and_round_trip<OtterStation>(r.sentence);
      decode_and_round_trip<OtterAbort>(r.sentence);
    }
  }
  // The whole input as one line, too.
  const NmeaParseResult whole = parse_sentence(bytes);
  require(static_cast<std::size_t>(whole.error) < kNmeaErrorCount);
  return 0;
}
