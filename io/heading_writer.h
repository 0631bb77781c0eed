// HeadingWriter: streams heading solutions to a file or stdout as CSV (the
// columns HeadingCsv reads) or JSON lines with the same field names, one
// line per epoch, flushed per line so a live consumer sees each epoch.
#pragma once

#include <cstdio>
#include <string>

#include "io/heading_csv.h"

namespace dualheading::io {

enum class HeadingFormat { kCsv, kJsonLines };

class HeadingWriter {
 public:
  // `path` "-" writes to stdout. Throws ParseError (line 0) if it cannot open.
  HeadingWriter(const std::string& path, HeadingFormat format);
  ~HeadingWriter();
  HeadingWriter(const HeadingWriter&) = delete;
  HeadingWriter& operator=(const HeadingWriter&) = delete;

  void Write(const HeadingRecord& record);
  // Formats one record without the trailing newline.
  static std::string Format(const HeadingRecord& record, HeadingFormat format);

 private:
  std::FILE* file_ = nullptr;
  bool owns_ = false;
  HeadingFormat format_;
};

}  // namespace dualheading::io
