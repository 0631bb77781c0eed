// SdAmbiguitySmoother: running estimate of a satellite's single-difference
// carrier ambiguity from code minus phase, for GLONASS FDMA double
// differences (DESIGN.md "GLONASS FDMA").
//
// The single differences (rover - base, computed ranges removed) of phase
// [cycles] and code [m] of one satellite on one signal are
//   SDphi = -e.b / lambda + c dt / lambda + dN + eps_phi,
//   SDP   = -e.b          + c dt          + eps_P,
// so SDphi - SDP / lambda = dN + eps: the geometry and the receiver clocks
// cancel, and what is left is the SD ambiguity dN (an integer, but not one
// the code can resolve: eps_P / lambda is ~2 cycles per epoch). A GLONASS DD
// needs it only scaled by (lambda_k - lambda_ref) / lambda_k <= 4.6e-3, so
// a few cycles of error cost a few hundredths of a cycle; averaged over the
// epochs the satellite is tracked, much less.
//
// The mean restarts when the phase may have slipped (LLI on either
// receiver), after a gap, or when a value leaves the mean by more than
// max_jump_cycles (an unflagged slip or a receiver clock step that moved the
// phase and code differently). Memory is bounded by the number of
// (satellite, signal)s: entries not seen for max_gap_s are dropped.
#pragma once

#include <map>
#include <string>
#include <utility>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/io/signal.h"

namespace dualheading::solver {

class SdAmbiguitySmoother {
 public:
  struct Options {
    // Epochs further apart than this [s] restart the mean.
    double max_gap_s = 10.0;
    // A value this far [cycles] from the running mean restarts it.
    double max_jump_cycles = 15.0;
    // The mean stops growing at this many epochs (then an exponential
    // average of that length), so that slow code multipath is followed.
    int max_epochs = 300;

    bool IsValid(std::string* error) const;
  };

  SdAmbiguitySmoother() = default;
  explicit SdAmbiguitySmoother(const Options& options) : options_(options) {}

  // Adds one epoch's code-minus-phase value of (sat, signal) and returns the
  // running mean [cycles]. `slip`: LLI slip bit on either receiver.
  double Update(const io::SatId& sat, const io::Signal& signal, const io::GnssTime& time,
                double sd_ambiguity_cycles, bool slip);
  // Restarts the mean of (sat, signal): its phase may have slipped.
  void Forget(const io::SatId& sat, const io::Signal& signal) { entries_.erase({sat, signal}); }
  // Epochs in the current mean of (sat, signal), 0 if none.
  int Epochs(const io::SatId& sat, const io::Signal& signal) const;
  // Mean restarts for a jump so far (slips and gaps not counted).
  long jumps() const { return jumps_; }

 private:
  struct Entry {
    io::GnssTime last;
    double mean_cycles = 0.0;
    int epochs = 0;
  };
  Options options_;
  std::map<std::pair<io::SatId, io::Signal>, Entry> entries_;
  io::GnssTime last_prune_;
  long jumps_ = 0;
};

}  // namespace dualheading::solver
