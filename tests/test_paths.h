// Paths the test executables get from CMake: bundled data, the CLI binary and
// a scratch folder inside the build tree.
#pragma once
#include <string>

namespace dualheading::test {
inline std::string DataPath(const std::string& relative) {
  return std::string(DUALHEADING_DATA_DIR) + "/" + relative;
}
inline std::string CliPath() { return DUALHEADING_CLI; }
inline std::string TmpPath(const std::string& name) {
  return std::string(DUALHEADING_TEST_TMP) + "/" + name;
}
}  // namespace dualheading::test
