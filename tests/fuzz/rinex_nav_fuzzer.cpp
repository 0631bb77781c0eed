// libFuzzer harness: io::ReadRinexNav on arbitrary bytes.
#include "io/rinex_nav_reader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".nav", [](const std::string& path) {
    io::WarningLog warnings;
    (void)io::ReadRinexNav(path, &warnings);
  });
}
