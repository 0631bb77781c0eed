// RinexObsWriter: writes RINEX 3.04 observation files (header + epochs) from
// a RinexObsHeader and ObsEpochs, e.g. for simulated base and rover logs.
#pragma once

#include <cstdio>
#include <string>

#include "dualheading/io/obs_epoch.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"

namespace dualheading::io {

class RinexObsWriter {
 public:
  struct Options {
    // Written to PGM / RUN BY / DATE when the header has no program name.
    std::string program = "dualheading";
  };

  // Creates `path` and writes the header. Only observation codes of the
  // kinds C, L, D, S are written (others, like "X1", have no ObsEpoch field).
  // Throws ParseError (line 0) if the file cannot be created.
  RinexObsWriter(const std::string& path, const RinexObsHeader& header);
  RinexObsWriter(const std::string& path, const RinexObsHeader& header, const Options& options);
  ~RinexObsWriter();
  RinexObsWriter(const RinexObsWriter&) = delete;
  RinexObsWriter& operator=(const RinexObsWriter&) = delete;

  // Appends one epoch. Satellites of systems without observation types in
  // the header are left out, values that do not fit F14.3 are written blank;
  // both are counted in values_dropped(). Throws ParseError on a write error.
  void Write(const ObsEpoch& epoch);
  // Flushes and closes; throws ParseError on a write error. Called by the
  // destructor (which swallows errors) if not called before.
  void Close();

  std::size_t epochs_written() const { return epochs_written_; }
  std::size_t values_dropped() const { return values_dropped_; }

 private:
  void WriteHeader(const Options& options);
  void Line(const std::string& content, const char* label);

  std::string path_;
  RinexObsHeader header_;
  std::FILE* file_ = nullptr;
  std::size_t epochs_written_ = 0;
  std::size_t values_dropped_ = 0;
  std::string buf_;
};

}  // namespace dualheading::io
