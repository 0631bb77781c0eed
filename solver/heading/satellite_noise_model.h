// SatelliteNoiseModel: how much noisier than the nominal DD phase model each
// (satellite, signal) really is, learned from the residuals of the tracked
// fits. Multipath that varies over tens of seconds makes a few satellites'
// residuals several sigma for a minute at a time; with the nominal variances
// the held-integer fit then fails its chi^2 test and the fix is dropped,
// although its integers are right. The tracker scales each row's variance by
// the learned factor, so its tests and the reported covariance follow the
// noise the satellite actually shows.
#pragma once

#include <map>
#include <string>
#include <utility>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/io/signal.h"

namespace dualheading::solver {

class SatelliteNoiseModel {
 public:
  struct Options {
    // Forgetting time [s]: a residual weighs exp(-1) after this long. Longer
    // than the multipath correlation time (20-40 s) so one slow excursion is
    // averaged with its neighbours, short enough to follow a satellite as it
    // rises out of the multipath.
    double memory_s = 60.0;
    // Residuals (in forgetting-weighted epochs) before a satellite's own
    // scale is used; until then it gets the median scale of the others.
    double min_weight = 5.0;
    // Upper bound of the variance scale (sigma x3 by default). The scale
    // is never below 1: the nominal model stays the floor of the tests, and
    // a wrong integer (a residual of ~1 cycle) remains tens of sigma.
    double max_scale = 9.0;
    // A scale is applied only when its mean z^2 exceeds 1 by this many of
    // its own standard deviations, sqrt(2 / weight).
    double significance_sigma = 6.0;

    bool IsValid(std::string* error) const;
  };
  using Key = std::pair<io::SatId, io::Signal>;

  SatelliteNoiseModel() : SatelliteNoiseModel(Options()) {}
  explicit SatelliteNoiseModel(const Options& options) : options_(options) {}

  // One residual of `key` at `time`, normalised by its nominal sigma and
  // corrected for the fit's own parameters (z^2 * rows / (rows - params)).
  void Add(const Key& key, const io::GnssTime& time, double z2);
  // Variance multiplier of `key` in [1, max_scale]; `fallback` (e.g.
  // TypicalScale()) while it has too little history.
  double Scale(const Key& key, double fallback) const;
  // Median scale over the keys with enough history (1 if none).
  double TypicalScale() const;
  // Drops satellites not seen for 5 memories (set, or out of lock), so the
  // median describes the satellites in view.
  void Prune(const io::GnssTime& now);
  void Forget(const Key& key) { states_.erase(key); }
  void Clear() { states_.clear(); }
  const Options& options() const { return options_; }

 private:
  struct State {
    double sum_z2 = 0.0;
    double weight = 0.0;
    io::GnssTime time;
  };
  double Significant(const State& s) const;

  Options options_;
  std::map<Key, State> states_;
};

}  // namespace dualheading::solver
