// RINEX navigation reader: RINEX 2.10/2.11 GPS (and GLONASS) nav and RINEX
// 3.02-3.05 mixed nav (GPS, QZSS, Galileo I/NAV+F/NAV, BeiDou D1/D2, GLONASS;
// SBAS and NavIC records are skipped) into io::NavData with all times in GPST.
#pragma once

#include <string>

#include "io/diagnostics.h"
#include "io/nav_data.h"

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

}  // namespace dualheading::io
