// Runs the built dualheading CLI through popen and returns its exit code and
// standard output (stderr is discarded), for the end-to-end CLI tests.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "test_paths.h"

namespace dualheading::test {

struct CliRun {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string out;
};

inline CliRun RunCli(const std::string& args) {
  CliRun r;
  const std::string cmd = CliPath() + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.out += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace dualheading::test
