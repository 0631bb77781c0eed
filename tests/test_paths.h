// Paths the test executables get from CMake: bundled data, the CLI binary and
// a scratch folder inside the build tree.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace dualheading::test {
inline std::string DataPath(const std::string& relative) {
  return std::string(DUALHEADING_DATA_DIR) + "/" + relative;
}
inline std::string CliPath() { return DUALHEADING_CLI; }
// ctest runs every test case as its own process, several at once (-j2): each
// process gets its own scratch folder so suite fixtures never share a file.
inline std::string TmpPath(const std::string& name) {
  static const std::string dir = [] {
    const std::string d = std::string(DUALHEADING_TEST_TMP) + "/" + std::to_string(getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir + "/" + name;
}
// Writes `text` to the scratch file `name`; returns its path.
inline std::string WriteTmpFile(const std::string& name, const std::string& text) {
  const std::string path = TmpPath(name);
  std::ofstream(path) << text;
  return path;
}
}  // namespace dualheading::test
