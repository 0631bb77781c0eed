// libFuzzer harness: io::ReadSp3 on arbitrary bytes, then an Sp3Orbit over what
// was read, interpolated at the first and a middle epoch of each satellite.
#include "dualheading/io/sp3/sp3_reader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".sp3", [](const std::string& path) {
    io::WarningLog warnings;
    const io::Sp3Orbit orbit(io::ReadSp3(path, &warnings));
    for (const auto& [sat, samples] : orbit.data().samples) {
      if (samples.empty()) continue;
      (void)orbit.Position(sat, samples.front().time);
      (void)orbit.Clock(sat, samples[samples.size() / 2].time);
    }
  });
}
