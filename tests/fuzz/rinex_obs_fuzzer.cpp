// libFuzzer harness: io::RinexObsReader on arbitrary bytes, reading every epoch.
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".obs", [](const std::string& path) {
    io::WarningLog warnings;
    io::RinexObsReader reader(path, &warnings);
    io::ObsEpoch epoch;
    while (reader.Next(&epoch)) {
    }
  });
}
