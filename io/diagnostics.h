// Error policy of the io layer: fatal problems throw ParseError naming file
// and line; recoverable ones are counted in a WarningLog and reading goes on.
#pragma once

#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace dualheading::io {

class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, long line, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
        file_(std::move(file)),
        line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }  // 1-based; 0 when not line oriented

 private:
  std::string file_;
  long line_;
};

// Counts every warning; keeps the first `max_kept` messages verbatim so a
// damaged multi-hour log does not grow memory. Readers on their own threads
// (PrefetchObsSource) may share one log.
class WarningLog {
 public:
  explicit WarningLog(std::size_t max_kept = 100) : max_kept_(max_kept) {}
  void Add(const std::string& file, long line, const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    if (messages_.size() < max_kept_)
      messages_.push_back(file + ":" + std::to_string(line) + ": " + message);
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
  mutable std::mutex mutex_;
  std::size_t max_kept_;
  std::size_t count_ = 0;
  std::vector<std::string> messages_;
};

}  // namespace dualheading::io
