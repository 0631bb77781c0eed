// ObsSource: anything that yields one receiver's observation epochs in time
// order, one at a time (RINEX file, UBX log, RTCM stream).
#pragma once

#include <string>

#include "dualheading/io/nav_data.h"
#include "dualheading/io/obs_epoch.h"

namespace dualheading::io {

class ObsSource {
 public:
  virtual ~ObsSource() = default;
  // Fills `epoch` with the next observation epoch; false at the end of data.
  // Throws ParseError only when nothing more can be read.
  virtual bool Next(ObsEpoch* epoch) = 0;
  // Name of the underlying file or stream, for messages.
  virtual const std::string& name() const = 0;
  // Moves navigation data decoded from the stream since the last call (UBX
  // SFRBX, RTCM ephemeris messages) into `out`; formats without any add
  // nothing.
  virtual void DrainNavData(NavData* /*out*/) {}
};

}  // namespace dualheading::io
