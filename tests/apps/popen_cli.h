// Runs the built dualheading CLI through popen and returns its exit code and
// standard output (RunCli discards stderr; RunCliCapturingStderr keeps it), for
// the end-to-end CLI tests.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "test_paths.h"

namespace dualheading::test {

struct CliRun {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string out;
  std::string err;  // standard error, only from RunCliCapturingStderr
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

// Runs `program` (a path) with `args`, standard error kept in `err` (through
// a scratch file, so a long stderr cannot block the child while stdout is
// read). exit_code is -1 also when the shell reports the program killed by a
// signal (128 + signal).
inline CliRun RunProgramCapturingStderr(const std::string& program, const std::string& args) {
  static int calls = 0;
  const std::string err_path = TmpPath("cli_stderr_" + std::to_string(++calls) + ".txt");
  CliRun r;
  const std::string cmd = program + " " + args + " 2>" + err_path;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.out += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) && WEXITSTATUS(status) < 128 ? WEXITSTATUS(status) : -1;
  if (FILE* e = std::fopen(err_path.c_str(), "r")) {
    while (std::fgets(buf, sizeof buf, e) != nullptr) r.err += buf;
    std::fclose(e);
  }
  std::remove(err_path.c_str());
  return r;
}

// As RunCli, with standard error kept in `err`.
inline CliRun RunCliCapturingStderr(const std::string& args) {
  return RunProgramCapturingStderr(CliPath(), args);
}

}  // namespace dualheading::test
