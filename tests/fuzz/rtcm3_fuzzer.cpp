// libFuzzer harness: io::Rtcm3Reader (framing, MSM epochs, ephemerides) on
// arbitrary bytes. The low bit of the first byte picks whether a reference time
// is given, so both the week-from-ephemeris and the fixed-reference paths run.
// Random mutations almost never keep a CRC-24Q valid, so when bit 1 of the
// first byte is set every complete frame gets its CRC recomputed first: the
// message decoders behind the framer then see damaged payloads too.
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/nav_message/crc24q.h"
#include "dualheading/io/rtcm3/rtcm3_reader.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

using dualheading::io::Crc24q;

void FixCrcs(std::vector<std::uint8_t>* b) {
  std::vector<std::uint8_t>& v = *b;
  for (std::size_t i = 0; i + 6 <= v.size();) {
    if (v[i] != 0xD3) {
      ++i;
      continue;
    }
    const std::size_t len = ((v[i + 1] & 0x3u) << 8) | v[i + 2];
    if (i + 6 + len > v.size()) break;
    v[i + 1] &= 0x3;  // reserved bits must be zero
    const std::uint32_t crc = Crc24q(v.data() + i, 3 + len);
    v[i + 3 + len] = static_cast<std::uint8_t>(crc >> 16);
    v[i + 4 + len] = static_cast<std::uint8_t>(crc >> 8);
    v[i + 5 + len] = static_cast<std::uint8_t>(crc);
    i += 6 + len;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  const bool with_time = size > 0 && (data[0] & 1u);
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size > 0 && (data[0] & 2u)) FixCrcs(&bytes);
  return fuzz::Run(bytes.data(), bytes.size(), ".rtcm3", [with_time](const std::string& path) {
    io::WarningLog warnings;
    io::Rtcm3Reader::Options options;
    if (with_time) options.approximate_time = io::GnssTime::FromWeekTow(2100, 302400.0);
    io::Rtcm3Reader reader(path, &warnings, options);
    io::ObsEpoch epoch;
    io::NavData nav;
    while (reader.Next(&epoch)) {
    }
    reader.DrainNavData(&nav);
  });
}
