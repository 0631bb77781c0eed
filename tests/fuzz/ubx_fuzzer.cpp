// libFuzzer harness: io::UbxReader (frames, RAWX epochs, SFRBX ephemerides) on
// arbitrary bytes.
#include "io/ubx_reader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".ubx", [](const std::string& path) {
    io::WarningLog warnings;
    io::UbxReader reader(path, &warnings);
    io::ObsEpoch epoch;
    io::NavData nav;
    while (reader.Next(&epoch)) {
    }
    reader.DrainNavData(&nav);
  });
}
