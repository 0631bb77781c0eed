// LiveEpochPairer: the pairing of EpochPairer for epochs that arrive in real
// time from two streams: each base epoch is decided as soon as its rover
// partner is in, as soon as a later rover epoch shows there is none, or when
// the rover has not delivered it within a timeout (a stalled stream). No I/O
// and no clock: callers pass arrival times (any monotonic clock, seconds), so
// the logic is testable without threads.
#pragma once

#include <deque>
#include <optional>

#include "dualheading/io/obs_epoch.h"

namespace dualheading::solver {

class LiveEpochPairer {
 public:
  struct Options {
    // Largest |T_rover - T_base| [s] still paired (see EpochPairer).
    double max_tag_difference_s = 0.005;
    // Wall time [s] a base epoch waits for its rover partner before it is
    // given up (output without partner); its partner, if it comes later, is
    // dropped as late.
    double partner_timeout_s = 1.0;
    // Rover epochs kept while the base stream is silent; beyond this the
    // oldest are dropped (counted rover_only), so memory stays bounded.
    std::size_t max_waiting_rover = 1000;
  };
  struct Counts {
    long base_epochs = 0;
    long paired = 0;
    long base_only = 0;   // decided without partner: rover ahead or ended
    long timed_out = 0;   // decided without partner after partner_timeout_s
    long rover_only = 0;  // rover epochs with no base epoch
    long rover_late = 0;  // rover epochs whose base epoch had already timed out
  };
  struct Decision {
    io::ObsEpoch base;
    std::optional<io::ObsEpoch> rover;
    // Arrival time at which the decision became possible: the later of the
    // two epochs, the rover epoch proving there is no partner, or the timeout.
    double ready_s = 0;
    bool timed_out = false;
  };

  LiveEpochPairer() = default;
  explicit LiveEpochPairer(const Options& options) : options_(options) {}

  // Epochs of each stream in time order, with their arrival time.
  void AddBase(io::ObsEpoch epoch, double arrival_s);
  void AddRover(io::ObsEpoch epoch, double arrival_s);
  void EndBase() { base_ended_ = true; }
  void EndRover() { rover_ended_ = true; }

  // The next decided base epoch at time `now_s`, in base order; false when
  // the front base epoch still waits (or there is none).
  bool Pop(double now_s, Decision* out);
  // When the front base epoch times out, if one waits for its partner.
  std::optional<double> NextDeadline() const;
  // The base stream ended and every base epoch was decided.
  bool Finished() const { return base_ended_ && base_.empty(); }
  std::size_t waiting_base() const { return base_.size(); }
  const Counts& counts() const { return counts_; }

 private:
  struct Arrived {
    io::ObsEpoch epoch;
    double arrival_s;
  };

  Options options_;
  std::deque<Arrived> base_, rover_;
  bool base_ended_ = false, rover_ended_ = false;
  // Base time of the last epoch given up after a timeout: rover epochs up to
  // it are late, not rover-only.
  std::optional<io::GnssTime> last_timed_out_;
  Counts counts_;
};

}  // namespace dualheading::solver
