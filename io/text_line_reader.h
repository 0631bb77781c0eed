// TextLineReader: the bounded line reading every text reader in io/ shares
// (RINEX obs/nav, SP3, the CSV formats). A line longer than any of these
// formats writes is a ParseError, so an endless stream without line ends
// (/dev/zero, a binary file) costs one buffer, not all memory; a run of NUL
// bytes (the zero-filled tail of a preallocated or sparse log that was not
// closed cleanly) ends the file at once with one counted warning instead of
// being scanned to its end.
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

// Longest line a text reader accepts [bytes]. RINEX lines are 80 characters
// (a RINEX 3 observation record is 3 + 16 per type, about 1 kB for 60 types)
// and the CSV formats write well under 1 kB: 16 kB is generous slack.
inline constexpr std::size_t kMaxTextLineBytes = 16384;
// This many consecutive NUL bytes in a text file (which never holds a NUL)
// can only be padding: the file ends there [bytes].
inline constexpr std::size_t kNulPaddingRunBytes = 8;
// Lines a text reader reads before it must have recognised its format (the
// RINEX header, the CSV column names): a file that is not the format is
// rejected there instead of being read to its end.
inline constexpr long kMaxHeaderLines = 10000;

class TextLineReader {
 public:
  // Reads from `in` (not owned), ahead of the lines returned (the stream is
  // the reader's alone); `name` and the line number go into errors and into
  // the padding warning in `warnings` (may be null).
  TextLineReader(std::istream* in, std::string name, WarningLog* warnings,
                 std::size_t max_line_bytes = kMaxTextLineBytes);

  // Next line without its "\n" or "\r\n"; false at the end of the stream or
  // at NUL padding (warned once, with the line where it starts). Throws
  // ParseError (name, line) for a line longer than the limit.
  bool Next(std::string* line);
  // 1-based number of the line Next() returned last.
  long line() const { return line_; }
  // True when the last line returned had no line end (the file was cut).
  bool last_line_unterminated() const { return unterminated_; }
  // True when the stream ended at NUL padding.
  bool ended_at_nul_padding() const { return nul_padding_; }

 private:
  // Moves the unread bytes to the front and reads what the stream has;
  // false at its end.
  bool Fill();

  std::istream* in_;
  std::string name_;
  WarningLog* warnings_;
  std::size_t max_line_bytes_;
  // buf_[pos_, end_) is read and not yet returned; [pos_, scanned_) holds no
  // line end.
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0, scanned_ = 0;
  bool eof_ = false;
  long line_ = 0;
  bool unterminated_ = false;
  bool nul_padding_ = false;
  bool ended_ = false;
};

}  // namespace dualheading::io
