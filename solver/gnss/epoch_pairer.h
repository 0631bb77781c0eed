// EpochPairer: walks two receivers' epoch streams and pairs each base epoch
// with the rover epoch of the same time tag (within a tolerance), holding at
// most one rover epoch of look-ahead so memory stays constant.
#pragma once

#include <optional>

#include "dualheading/io/obs_source.h"

namespace dualheading::solver {

class EpochPairer {
 public:
  struct Options {
    // Largest |T_rover - T_base| [s] still paired. Receivers that keep
    // their own clocks tag epochs up to ~1 ms apart.
    double max_tag_difference_s = 0.005;
  };
  struct Counts {
    long base_epochs = 0;
    long paired = 0;
    long base_only = 0;   // base epochs without a rover partner
    long rover_only = 0;  // rover epochs skipped without a base partner
    // Time tags of the first and last rover epoch read (the rover is read
    // only as far as the base goes), for "the logs do not overlap" messages.
    std::optional<io::GnssTime> first_rover_time, last_rover_time;
  };

  EpochPairer(io::ObsSource& base, io::ObsSource& rover) : base_(base), rover_(rover) {}
  EpochPairer(io::ObsSource& base, io::ObsSource& rover, const Options& options)
      : base_(base), rover_(rover), options_(options) {}

  // Next base epoch; `rover` is set when a partner exists, reset otherwise.
  // False at the end of the base stream.
  bool Next(io::ObsEpoch* base, std::optional<io::ObsEpoch>* rover);
  const Counts& counts() const { return counts_; }

 private:
  io::ObsSource& base_;
  io::ObsSource& rover_;
  Options options_;
  std::optional<io::ObsEpoch> pending_rover_;
  // Storage of a rover epoch no longer needed, reused for the next read: the
  // readers keep vector capacity across epochs (RinexObsReader) or hand it
  // back to their thread (PrefetchObsSource).
  io::ObsEpoch spare_rover_;
  bool rover_done_ = false;
  Counts counts_;
};

}  // namespace dualheading::solver
