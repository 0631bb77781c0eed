// TextLineReader: a buffer of its own filled with ReadAvailable (so a live
// stream is read as it arrives), lines found with memchr and copied once, and
// a scan of each line for NUL padding.
#include "dualheading/io/text_line_reader.h"

#include <cstring>
#include <exception>
#include <utility>

#include "dualheading/io/stream/byte_stream.h"

namespace dualheading::io {
namespace {

// Bytes read per refill beyond the longest line.
constexpr std::size_t kReadChunk = 65536;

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
      buf_(max_line_bytes + 2 + kReadChunk) {}

bool TextLineReader::Fill() {
  if (eof_) return false;
  if (pos_ > 0) {
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    end_ -= pos_;
    scanned_ -= pos_;
    pos_ = 0;
  }
  std::size_t got = 0;
  try {
    got = ReadAvailable(*in_, buf_.data() + end_, buf_.size() - end_);
  } catch (const std::exception& e) {
    // A filebuf throws on a read error (a directory opened as a file).
    throw ParseError(name_, line_ + 1, std::string("cannot read: ") + e.what());
  }
  end_ += got;
  if (got == 0) eof_ = true;
  return got > 0;
}

bool TextLineReader::Next(std::string* line) {
  if (ended_) return false;
  // A line may have the limit plus a '\r' before its '\n'.
  const std::size_t longest = max_line_bytes_ + 1;
  const char* nl = nullptr;
  while (true) {
    nl = static_cast<const char*>(std::memchr(buf_.data() + scanned_, '\n', end_ - scanned_));
    if (nl != nullptr || end_ - pos_ > longest) break;
    scanned_ = end_;  // never scan the same bytes twice
    if (!Fill()) break;
  }
  std::size_t n = nl != nullptr ? static_cast<std::size_t>(nl - (buf_.data() + pos_)) : end_ - pos_;
  const bool too_long = n > longest;
  if (too_long) n = longest + 1;
  if (nl == nullptr && n == 0) {  // the end of the stream, after a line end
    ended_ = true;
    return false;
  }
  ++line_;
  const char* p = buf_.data() + pos_;
  if (HasNulPadding(p, n, nl == nullptr || too_long)) {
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
  unterminated_ = nl == nullptr;
  line->assign(p, n);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  pos_ += n + (nl != nullptr ? 1 : 0);
  scanned_ = pos_;
  if (unterminated_) ended_ = true;
  return true;
}

}  // namespace dualheading::io
