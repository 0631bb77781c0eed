// HeadingWriter: streams heading solutions to a file or stdout, one epoch at
// a time, flushed per epoch so a live consumer sees each epoch at once.
//
// Formats:
//  - kCsv: the 13 columns HeadingCsv reads (header line first), then
//    reason and chi2_ratio (HeadingCsv::kDiagnosticColumns), then any extra
//    columns (see below).
//  - kJsonLines: one JSON object per line with the same field names as the
//    CSV, extra columns included; `none` epochs carry null solution fields.
//  - kNmea: NMEA 0183 sentences, talker GN (multi-constellation), each
//    "$...*hh\r\n" with hh the XOR of the bytes between '$' and '*' in two
//    upper-case hex digits. Per epoch, in this order:
//      $GNHDT,h.hh,T*hh        true heading [deg]; the field is empty unless
//                              the epoch is fixed (HDT has no quality flag,
//                              so a consumer reading only HDT never gets a
//                              float heading).
//      $GNTHS,h.hh,M*hh        true heading with mode indicator M: A
//                              (autonomous) for fixed, E (estimated) for
//                              float, V (not valid, heading field empty) for
//                              none.
//      $GNXDR,A,p.pp,D,PITCH*hh  transducer measurement: type A (angular
//                              displacement), pitch [deg] (positive up from
//                              antenna 1 to antenna 2), unit D (degrees),
//                              name PITCH; the value is empty for none.
//    Heading and pitch have two decimals. NMEA carries neither time nor the
//    extra columns; consumers time-tag by arrival.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/output/output_file.h"

namespace dualheading::io {

enum class HeadingFormat { kCsv, kJsonLines, kNmea };

// A column after the standard and diagnostic ones: written with `decimals` decimals, a
// non-finite value as nan (CSV) or null (JSON).
struct ExtraColumn {
  std::string name;
  int decimals = 3;
};

class HeadingWriter {
 public:
  // `path` "-" writes to stdout. `output` says how (io::OutputFile); the
  // default writes `path` directly, as a live consumer following it needs;
  // a batch run passes atomic output (PATH.partial, renamed by Close()).
  // Throws OutputError if it cannot open or `path` is one of output.inputs.
  HeadingWriter(const std::string& path, HeadingFormat format,
                std::vector<ExtraColumn> extra_columns = {},
                const OutputFile::Options& output = DirectOutput());
  // Without Close(): closes, and removes an uncommitted partial file.
  ~HeadingWriter();
  HeadingWriter(const HeadingWriter&) = delete;
  HeadingWriter& operator=(const HeadingWriter&) = delete;

  // `extras` holds one value per extra column (missing ones are written as
  // non-finite); NMEA ignores them.
  // Throws OutputError naming the file when the write fails.
  void Write(const HeadingRecord& record, const std::vector<double>& extras = {});
  // Flushes and closes, checking every write and the close, and commits
  // (renames) a partial file; throws OutputError naming the file on failure.
  void Close();
  // Output options writing straight to the path (the constructor's default).
  static OutputFile::Options DirectOutput() {
    OutputFile::Options o;
    o.atomic = false;
    return o;
  }
  // Each line is flushed by default, so that whoever follows the file or pipe
  // sees every epoch at once (live use); a batch run turns that off and
  // writes in whole buffers.
  void set_flush_each_line(bool flush) { flush_each_line_ = flush; }
  // Formats one record without the trailing newline (NMEA: the sentences
  // joined by "\r\n", without the last one).
  static std::string Format(const HeadingRecord& record, HeadingFormat format,
                            const std::vector<ExtraColumn>& extra_columns = {},
                            const std::vector<double>& extras = {});
  // The CSV header line with the extra columns, without newline.
  static std::string CsvHeader(const std::vector<ExtraColumn>& extra_columns);
  // "$" + body + "*hh": the checksummed sentence of `body` (e.g. "GNHDT,1.00,T").
  static std::string NmeaSentence(const std::string& body);

 private:
  std::unique_ptr<OutputFile> out_;
  bool flush_each_line_ = true;
  HeadingFormat format_;
  std::vector<ExtraColumn> extra_columns_;
};

}  // namespace dualheading::io
