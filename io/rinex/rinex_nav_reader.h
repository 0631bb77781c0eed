// RINEX navigation reader: RINEX 2.10/2.11 GPS (and GLONASS) nav and RINEX
// 3.02-3.05 mixed nav (GPS, QZSS, Galileo I/NAV+F/NAV, BeiDou D1/D2, GLONASS;
// SBAS and NavIC records are skipped) into io::NavData with all times in GPST.
#pragma once

#include <istream>
#include <string>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/nav_data.h"

namespace dualheading::io {

// Reads the whole file. Throws ParseError (file, line) when the file is
// missing, is not a RINEX navigation file, has an unsupported version or no
// END OF HEADER. A record with an unreadable number in a field that is used
// (orbit, clock, week, health, group delay, ...) is dropped with a warning
// naming file and line; unreadable spare fields are tolerated and counted in
// NavData::ignored_bad_fields; a blank or bad fit interval means 4 h (GPS).
// A truncated record (end of file or a new record inside it) is dropped with
// a warning. `warnings` may be null.
NavData ReadRinexNav(const std::string& path, WarningLog* warnings = nullptr);

// A body that yields no readable record for this many lines in a row is
// refused (ParseError): random bytes behind a plausible header.
inline constexpr long kMaxUnusableNavLinesInARow = 1000;

struct RinexNavLimits {
  // Lines read at most; a longer input is refused (ParseError). A week of
  // broadcast records of every system is about a million lines, so the
  // default only stops an endless stream.
  long max_lines = 50'000'000;
};

// The same from an open stream (`name` goes into messages). Lines are capped
// at kMaxTextLineBytes, the first line must be RINEX VERSION / TYPE, the
// header must end within kMaxHeaderLines lines and NUL padding ends the
// input with a warning (io/text_line_reader.h), so an endless or hostile
// stream ends in bounded memory and time.
NavData ReadRinexNav(std::istream& in, const std::string& name, WarningLog* warnings,
                     const RinexNavLimits& limits = {});

}  // namespace dualheading::io
