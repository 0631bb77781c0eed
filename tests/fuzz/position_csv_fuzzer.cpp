// libFuzzer harness: io::PositionCsv::Read on arbitrary bytes.
#include "dualheading/io/csv/position_csv.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".csv", [](const std::string& path) {
    io::WarningLog warnings;
    (void)io::PositionCsv::Read(path, &warnings);
  });
}
