// libFuzzer harness: io::ReadScenarioJson on arbitrary bytes.
#include "dualheading/io/json/scenario_json.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  return fuzz::Run(data, size, ".json",
                   [](const std::string& path) { (void)io::ReadScenarioJson(path); });
}
