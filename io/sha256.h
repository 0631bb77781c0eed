// SHA-256 (FIPS 180-4) of bytes and of files, as lowercase hex: the
// --provenance sidecar records each input's digest so that a result can be
// matched to the exact logs it came from (size and mtime change on copy and
// do not tell two edits of one file apart).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dualheading::io {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, std::size_t size_bytes);
  void Update(std::string_view bytes) { Update(bytes.data(), bytes.size()); }
  // The 64 hex digits; the object is spent afterwards.
  std::string HexDigest();

 private:
  void Block(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

// Digest of a whole file read in 1 MiB pieces (memory bounded whatever the
// size); nullopt when it cannot be opened or read.
std::optional<std::string> Sha256OfFile(const std::string& path);

}  // namespace dualheading::io
