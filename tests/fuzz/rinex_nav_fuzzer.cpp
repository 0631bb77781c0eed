// libFuzzer harness: io::ReadRinexNav on arbitrary bytes, from a file and
// from an endless stream that repeats the input for ever (a FIFO or socket
// that never closes): the reader must end on its own limits either way.
#include <istream>
#include <streambuf>
#include <string>

#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

// Delivers `data` again and again, never the end of the stream.
class RepeatingBuf : public std::streambuf {
 public:
  RepeatingBuf(const std::uint8_t* data, std::size_t size) {
    while (block_.size() < 4096) block_.append(reinterpret_cast<const char*>(data), size);
  }

 protected:
  int_type underflow() override {
    setg(block_.data(), block_.data(), block_.data() + block_.size());
    return traits_type::to_int_type(block_[0]);
  }

 private:
  std::string block_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  fuzz::Run(data, size, ".nav", [](const std::string& path) {
    io::WarningLog warnings;
    (void)io::ReadRinexNav(path, &warnings);
  });
  if (size == 0) return 0;
  RepeatingBuf buf(data, size);
  std::istream endless(&buf);
  io::WarningLog warnings;
  io::RinexNavLimits limits;
  limits.max_lines = 2000;  // small, so that each run stays fast
  try {
    (void)io::ReadRinexNav(endless, "endless", &warnings, limits);
    // Returning at all means the stream hit NUL padding: it never ends.
  } catch (const io::ParseError&) {
  }
  return 0;
}
