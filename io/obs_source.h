// ObsSource: anything that yields one receiver's observation epochs in time
// order, one at a time (RINEX file, UBX log, RTCM stream).
#pragma once

#include <string>

#include "io/obs_epoch.h"

namespace dualheading::io {

class ObsSource {
 public:
  virtual ~ObsSource() = default;
  // Fills `epoch` with the next observation epoch; false at the end of data.
  // Throws ParseError only when nothing more can be read.
  virtual bool Next(ObsEpoch* epoch) = 0;
  // Name of the underlying file or stream, for messages.
  virtual const std::string& name() const = 0;
};

}  // namespace dualheading::io
