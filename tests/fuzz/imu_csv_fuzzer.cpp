// libFuzzer harness: io::ImuCsv::Read on arbitrary bytes.
#include "dualheading/io/csv/imu_csv.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".csv", [](const std::string& path) {
    io::WarningLog warnings;
    (void)io::ImuCsv::Read(path, &warnings);
  });
}
