// Shared helpers for the libFuzzer harnesses: the io parsers take file paths,
// so each input is written to a per-process scratch file in /dev/shm (RAM) and
// parsed from there. io::ParseError is the expected way to reject an input and
// is swallowed; any other exception escapes and libFuzzer reports it as a
// crash, as it does for sanitizer reports and time-outs.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dualheading/io/diagnostics.h"

namespace dualheading::fuzz {

inline const std::string& ScratchPath(const char* suffix) {
  static const std::string path = [suffix] {
    const char* dir = std::getenv("FUZZ_TMPDIR");
    return std::string(dir ? dir : "/dev/shm") + "/dualheading-fuzz-" + std::to_string(::getpid()) +
           suffix;
  }();
  return path;
}

inline const std::string& WriteInput(const std::uint8_t* data, std::size_t size,
                                     const char* suffix = ".dat") {
  const std::string& path = ScratchPath(suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness itself is broken, not the parser
  return path;
}

// Runs `parse(path)` on the input, treating ParseError as a clean rejection.
template <typename Parse>
int Run(const std::uint8_t* data, std::size_t size, const char* suffix, Parse parse) {
  const std::string& path = WriteInput(data, size, suffix);
  try {
    parse(path);
  } catch (const io::ParseError&) {
  }
  return 0;
}

}  // namespace dualheading::fuzz
