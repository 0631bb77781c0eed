// Scratch-file helpers for tests: whole files as lines (for tests that damage
// a real log line by line) or as bytes, and whether a path exists.
#pragma once

#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_paths.h"

namespace dualheading::test {

inline std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Writes `lines` to the scratch file `name` (TmpPath); returns its path.
inline std::string WriteLines(const std::string& name, const std::vector<std::string>& lines) {
  const std::string path = TmpPath(name);
  std::ofstream out(path);
  for (const auto& l : lines) out << l << "\n";
  return path;
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// True also for a dangling symlink (lstat).
inline bool Exists(const std::string& path) {
  struct stat st {};
  return lstat(path.c_str(), &st) == 0;
}

}  // namespace dualheading::test
