// OpenObsSource: opens an observation log of any supported format, chosen by
// its content (not its name): RINEX 2/3 observation files and u-blox UBX logs.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/obs_source.h"

namespace dualheading::io {

enum class ObsFormat { kRinex, kUbx, kRtcm3, kUnknown };
const char* ObsFormatName(ObsFormat format);

// The format of a log starting with `head`: RINEX needs its complete first
// line, UBX and RTCM 3 their sync (after any text). kUnknown while undecided.
ObsFormat DetectObsFormatFromHead(std::string_view head);
// Looks at the first bytes of `path`. Throws ParseError (line 0) if it
// cannot be opened.
ObsFormat DetectObsFormat(const std::string& path);

// Throws ParseError naming the file when it cannot be read or the format is
// unknown.
std::unique_ptr<ObsSource> OpenObsSource(const std::string& path, WarningLog* warnings);

}  // namespace dualheading::io
