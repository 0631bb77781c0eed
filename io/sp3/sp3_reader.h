// SP3-c / SP3-d precise orbit files: satellite positions (m, ECEF) and
// clocks (s) per epoch, and Sp3Orbit, which interpolates them at any time.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"

namespace dualheading::io {

struct Sp3Sample {
  GnssTime time;  // GPST
  Eigen::Vector3d position_ecef_m = Eigen::Vector3d::Zero();
  double clock_s = 0.0;
  bool clock_valid = false;  // false for the 999999.999999 "no value" marker
};

struct Sp3Data {
  char version = 'c';  // 'c' or 'd'
  TimeScale time_scale = TimeScale::kGps;
  double interval_s = 0.0;                          // epoch spacing from the header
  std::vector<GnssTime> epochs;                     // GPST
  std::map<SatId, std::vector<Sp3Sample>> samples;  // ascending in time
};

// Reads an SP3-c or SP3-d file. Throws ParseError for a missing file, an
// unsupported version or a file without epochs; malformed position lines are
// skipped with a warning (file, line). Satellites with a zero position (the
// SP3 "missing" marker) get no sample at that epoch. `warnings` may be null.
Sp3Data ReadSp3(const std::string& path, WarningLog* warnings = nullptr);

// Lagrange interpolation of SP3 positions; clocks linearly between the two
// neighbouring epochs.
class Sp3Orbit {
 public:
  struct Options {
    // Polynomial order: order + 1 samples centred on t. 10 keeps the
    // interpolation error at the millimetre level for 15-min GNSS orbits.
    int interpolation_order = 10;
    // Largest gap between neighbouring samples accepted in the window.
    double max_gap_s = 1800.0;
  };

  explicit Sp3Orbit(Sp3Data data) : Sp3Orbit(std::move(data), Options()) {}
  Sp3Orbit(Sp3Data data, const Options& options);

  // nullopt when t is outside the samples of `sat` or the window has a gap.
  // Within order/2 samples of either end the window cannot be centred and
  // the error grows (decimetres to metres at the last interval).
  std::optional<Eigen::Vector3d> Position(const SatId& sat, const GnssTime& t) const;
  std::optional<double> Clock(const SatId& sat, const GnssTime& t) const;
  const Sp3Data& data() const { return data_; }

 private:
  Sp3Data data_;
  Options options_;
};

}  // namespace dualheading::io
