// CsvTable: the shared line reader behind the sensor CSV formats (imu_csv,
// wheel_csv, heading_csv): a named-column header, blank and '#' lines skipped,
// strict number parsing, and a small reorder window so rows logged slightly
// out of time order are put back in order.
#pragma once

#include <cstddef>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/text_line_reader.h"

namespace dualheading::io {

// One data row: its 1-based line number and the comma-separated fields,
// trimmed of surrounding blanks.
struct CsvRow {
  long line = 0;
  std::vector<std::string> fields;
};

class CsvTable {
 public:
  // Opens `path` and reads the header (the first line that is neither blank nor
  // a '#' comment). Throws ParseError when the file cannot be opened, has no
  // header, or the header repeats a column or has an empty name.
  // Lines are read through TextLineReader (capped at kMaxTextLineBytes; NUL
  // padding ends the file with a warning in `warnings`, which may be null);
  // the header must come within kMaxHeaderLines lines and be text (a binary
  // or random file is refused at its first line).
  explicit CsvTable(const std::string& path, WarningLog* warnings = nullptr);
  // The same over a stream that may still be arriving (io::ByteStream: a
  // FIFO, a followed file, TCP), not owned; `name` goes into the errors.
  CsvTable(std::istream* in, const std::string& name, WarningLog* warnings = nullptr);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  long header_line() const { return header_line_; }
  // Index of column `name`, or -1 if the header has no such column.
  int Find(const std::string& name) const;
  // Indices of `names` in the header, in that order. Throws ParseError for a
  // missing column and, unless `allow_extra_columns`, for a column neither in
  // `names` nor in `ignored` (a misspelt column would otherwise be silently
  // ignored).
  std::vector<std::size_t> RequireColumns(const std::vector<std::string>& names,
                                          bool allow_extra_columns = false,
                                          const std::vector<std::string>& ignored = {}) const;

  // Next non-blank, non-comment row. A row whose field count differs from the
  // header is returned anyway; the format reader decides (and warns).
  bool Next(CsvRow* row);

 private:
  void ReadHeader();

  std::string path_;
  std::ifstream file_;
  TextLineReader lines_;
  std::vector<std::string> columns_;
  long line_ = 0;
  long header_line_ = 0;
};

// Strict parse of a whole field as a finite double ("nan", "inf", "", "1.2x"
// are rejected).
bool ParseFiniteDouble(const std::string& field, double* value);
// Strict parse of a whole field as a signed 64-bit integer.
bool ParseInt64(const std::string& field, long long* value);

// Restores time order of rows that arrive at most `window` rows late: rows
// are held in a buffer of `window` and released smallest time first. A row
// older than one already released (too late for the window), or with the same
// time as the last released one, is dropped with a warning.
template <typename Sample>
class ReorderWindow {
 public:
  ReorderWindow(std::size_t window, std::string file, WarningLog* warnings)
      : window_(window), file_(std::move(file)), warnings_(warnings) {}

  void Push(Sample s, long line, std::vector<Sample>* out) {
    buffer_.push_back({std::move(s), line});
    if (buffer_.size() > window_) ReleaseOne(out);
  }
  void Flush(std::vector<Sample>* out) {
    while (!buffer_.empty()) ReleaseOne(out);
  }
  std::size_t reordered() const { return reordered_; }

 private:
  struct Held {
    Sample sample;
    long line;
  };
  void ReleaseOne(std::vector<Sample>* out) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < buffer_.size(); ++i)
      if (buffer_[i].sample.time_s < buffer_[best].sample.time_s) best = i;
    if (best != 0) ++reordered_;
    Held h = std::move(buffer_[best]);
    buffer_.erase(buffer_.begin() + static_cast<std::ptrdiff_t>(best));
    if (!out->empty() && h.sample.time_s <= out->back().time_s) {
      if (warnings_ != nullptr)
        warnings_->Add(file_, h.line,
                       h.sample.time_s == out->back().time_s
                           ? "duplicate time, row skipped"
                           : "row too far out of time order, skipped");
      return;
    }
    out->push_back(std::move(h.sample));
  }

  std::size_t window_;
  std::string file_;
  WarningLog* warnings_;
  std::vector<Held> buffer_;
  std::size_t reordered_ = 0;
};

// The row loop every sensor CSV reader shares: rows with a field count other
// than the header's are skipped with a warning; `parse(row, &sample)` returns
// nullptr for a good row or the warning text for a row to skip; good samples
// go through a ReorderWindow of `window` rows.
template <typename Sample, typename ParseRow>
std::vector<Sample> ReadRows(CsvTable& table, std::size_t window, WarningLog* warnings,
                             ParseRow parse) {
  std::vector<Sample> out;
  ReorderWindow<Sample> reorder(window, table.path(), warnings);
  CsvRow row;
  while (table.Next(&row)) {
    const char* problem = row.fields.size() != table.columns().size()
                              ? "wrong number of fields, row skipped"
                              : nullptr;
    Sample sample;
    if (problem == nullptr) problem = parse(row, &sample);
    if (problem != nullptr) {
      if (warnings != nullptr) warnings->Add(table.path(), row.line, problem);
      continue;
    }
    reorder.Push(std::move(sample), row.line, &out);
  }
  reorder.Flush(&out);
  return out;
}

// Samples one at a time from a CsvTable over a stream (the live readers of
// the sensor formats): the row checks of ReadRows, without its reorder window
// (a held row is a delayed row): a row not later than the previous sample is
// skipped with ReorderWindow's warning.
template <typename Sample>
class CsvSampleStream {
 public:
  using ParseRow = std::function<const char*(const CsvRow&, Sample*)>;
  CsvSampleStream(CsvTable* table, ParseRow parse, WarningLog* warnings)
      : table_(table), parse_(std::move(parse)), warnings_(warnings) {}
  // Next good sample; false at the end of the stream.
  bool Next(Sample* sample) {
    CsvRow row;
    while (table_->Next(&row)) {
      const char* problem = row.fields.size() != table_->columns().size()
                                ? "wrong number of fields, row skipped"
                                : nullptr;
      Sample s;
      if (problem == nullptr) problem = parse_(row, &s);
      if (problem == nullptr && any_ && !(s.time_s > last_time_s_))
        problem = s.time_s == last_time_s_ ? "duplicate time, row skipped"
                                           : "row too far out of time order, skipped";
      if (problem != nullptr) {
        if (warnings_ != nullptr) warnings_->Add(table_->path(), row.line, problem);
        continue;
      }
      any_ = true;
      last_time_s_ = s.time_s;
      *sample = std::move(s);
      return true;
    }
    return false;
  }

 private:
  CsvTable* table_;
  ParseRow parse_;
  WarningLog* warnings_;
  bool any_ = false;
  double last_time_s_ = 0.0;
};

}  // namespace dualheading::io
