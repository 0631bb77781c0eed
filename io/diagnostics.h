// Error policy of the io layer: fatal problems throw ParseError naming file
// and line (byte offset for binary inputs); recoverable ones are counted in a
// WarningLog and reading goes on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dualheading::io {

// NULs in a row outside any frame of a binary log (UBX, RTCM 3) that can
// only be padding: frames carry zeros only inside their length, and no
// receiver fills 4 kB between frames with them. The reader ends there.
inline constexpr std::size_t kNulPaddingBinaryBytes = 4096;

// "file: byte offset N: ", the location prefix of messages about binary
// inputs (UBX, RTCM 3), which have no lines.
inline std::string OffsetLocation(const std::string& file, std::uint64_t offset) {
  return file + ": byte offset " + std::to_string(offset) + ": ";
}

// "file:line: ", or "file: " for line 0 (the whole file, or not line
// oriented).
inline std::string LineLocation(const std::string& file, long line) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, long line, const std::string& message)
      : std::runtime_error(LineLocation(file, line) + message),
        file_(std::move(file)),
        line_(line) {}
  // For binary inputs: "file: byte offset N: message", line() 0.
  static ParseError AtOffset(std::string file, std::uint64_t offset, const std::string& message) {
    return ParseError(std::move(file), offset, message, OffsetTag{});
  }
  const std::string& file() const { return file_; }
  long line() const { return line_; }  // 1-based; 0 when not line oriented
  // Byte offset of a binary input's problem, when it was given one.
  std::optional<std::uint64_t> offset() const { return offset_; }

 private:
  struct OffsetTag {};
  ParseError(std::string file, std::uint64_t offset, const std::string& message, OffsetTag)
      : std::runtime_error(OffsetLocation(file, offset) + message),
        file_(std::move(file)),
        line_(0),
        offset_(offset) {}

  std::string file_;
  long line_;
  std::optional<std::uint64_t> offset_;
};

// Counts every warning; keeps the first `max_kept` messages verbatim so a
// damaged multi-hour log does not grow memory. Readers on their own threads
// (PrefetchObsSource) may share one log.
class WarningLog {
 public:
  explicit WarningLog(std::size_t max_kept = 100) : max_kept_(max_kept) {}
  // `line` 0: a warning about the whole file ("file: message"; a ":0:"
  // would point editors and users at a line that does not exist).
  void Add(const std::string& file, long line, const std::string& message) {
    AddFormatted(LineLocation(file, line) + message);
  }
  // A warning about a binary input, located by byte offset.
  void AddAtOffset(const std::string& file, std::uint64_t offset, const std::string& message) {
    AddFormatted(OffsetLocation(file, offset) + message);
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  std::vector<std::string> messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }

 private:
  void AddFormatted(std::string text) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    if (messages_.size() < max_kept_) messages_.push_back(std::move(text));
  }

  mutable std::mutex mutex_;
  std::size_t max_kept_;
  std::size_t count_ = 0;
  std::vector<std::string> messages_;
};

}  // namespace dualheading::io
