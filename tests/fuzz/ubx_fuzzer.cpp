// libFuzzer harness: io::UbxReader (frames, RAWX epochs, SFRBX ephemerides) on
// arbitrary bytes. Random mutations almost never keep a UBX checksum valid, so
// when the low bit of the first byte is set every complete frame found in the
// input gets its checksum recomputed first: the message decoders behind the
// framer then see damaged payloads too.
#include <vector>

#include "dualheading/io/ubx/ubx_reader.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

void FixChecksums(std::vector<std::uint8_t>* b) {
  std::vector<std::uint8_t>& v = *b;
  for (std::size_t i = 0; i + 8 <= v.size();) {
    if (v[i] != 0xB5 || v[i + 1] != 0x62) {
      ++i;
      continue;
    }
    const std::size_t len = v[i + 4] | (static_cast<std::size_t>(v[i + 5]) << 8);
    if (i + 8 + len > v.size()) break;
    std::uint8_t a = 0, c = 0;
    for (std::size_t k = i + 2; k < i + 6 + len; ++k) {
      a = static_cast<std::uint8_t>(a + v[k]);
      c = static_cast<std::uint8_t>(c + a);
    }
    v[i + 6 + len] = a;
    v[i + 7 + len] = c;
    i += 8 + len;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dualheading;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size > 0 && (data[0] & 1u)) FixChecksums(&bytes);
  return fuzz::Run(bytes.data(), bytes.size(), ".ubx", [](const std::string& path) {
    io::WarningLog warnings;
    io::UbxReader reader(path, &warnings);
    io::ObsEpoch epoch;
    io::NavData nav;
    while (reader.Next(&epoch)) {
    }
    reader.DrainNavData(&nav);
  });
}
