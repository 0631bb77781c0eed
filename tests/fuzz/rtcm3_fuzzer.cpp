// libFuzzer harness: io::Rtcm3Reader (framing, MSM epochs, ephemerides) on
// arbitrary bytes. The low bit of the first byte picks whether a reference time
// is given, so both the week-from-ephemeris and the fixed-reference paths run.
#include "io/gnss_time.h"
#include "io/rtcm3_reader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  const bool with_time = size > 0 && (data[0] & 1u);
  return fuzz::Run(data, size, ".rtcm3", [with_time](const std::string& path) {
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
