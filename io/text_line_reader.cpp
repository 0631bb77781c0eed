// TextLineReader: istream::getline into a fixed buffer, so no line can grow
// past the limit, and a scan of each line for NUL padding.
#include "io/text_line_reader.h"

#include <cstring>
#include <utility>

namespace dualheading::io {
namespace {

// True when `p[0, n)` holds a run of kNulPaddingRunBytes NULs, or ends in NULs
// that reach the end of a line that was cut (by the length limit or the end
// of the stream) rather than ended.
bool HasNulPadding(const char* p, std::size_t n, bool cut) {
  const char* nul = static_cast<const char*>(std::memchr(p, '\0', n));
  while (nul != nullptr) {
    std::size_t run = 0;
    const std::size_t at = static_cast<std::size_t>(nul - p);
    while (at + run < n && p[at + run] == '\0') ++run;
    if (run >= kNulPaddingRunBytes || (cut && at + run == n)) return true;
    const std::size_t next = at + run;
    nul = static_cast<const char*>(std::memchr(p + next, '\0', n - next));
  }
  return false;
}

}  // namespace

TextLineReader::TextLineReader(std::istream* in, std::string name, WarningLog* warnings,
                               std::size_t max_line_bytes)
    : in_(in),
      name_(std::move(name)),
      warnings_(warnings),
      max_line_bytes_(max_line_bytes),
      buf_(max_line_bytes + 2) {}

bool TextLineReader::Next(std::string* line) {
  if (ended_ || !*in_) return false;
  // Room for the limit plus one byte (the '\r' of a full-length line) plus the
  // terminating NUL istream::getline writes.
  const std::streamsize room = static_cast<std::streamsize>(buf_.size());
  in_->getline(buf_.data(), room);
  const std::size_t got = static_cast<std::size_t>(in_->gcount());
  const bool too_long = in_->fail() && !in_->eof() && got + 1 == buf_.size();
  const bool at_eof = in_->eof();
  if (got == 0 && at_eof) {
    ended_ = true;
    return false;
  }
  ++line_;
  // gcount counts the extracted '\n'; the buffer holds the line without it.
  const bool delimited = !too_long && !at_eof;
  const std::size_t n = delimited ? got - 1 : got;
  if (HasNulPadding(buf_.data(), n, !delimited)) {
    nul_padding_ = true;
    ended_ = true;
    if (warnings_)
      warnings_->Add(name_, line_,
                     "NUL bytes from here on (zero-filled tail of a file that was not closed "
                     "cleanly): the rest of the file is ignored");
    return false;
  }
  if (too_long)
    throw ParseError(name_, line_,
                     "line longer than " + std::to_string(max_line_bytes_) +
                         " bytes: not a text file of this format");
  unterminated_ = at_eof;
  line->assign(buf_.data(), n);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  if (at_eof) ended_ = true;
  return true;
}

}  // namespace dualheading::io
