// ImuArray: combines the streams of several IMUs (the paper's RE-IMU averages
// 14 MEMS IMUs) into one stream: every sensor is resampled onto a common time
// base and the sensors available at each output instant are averaged.
// Independent white noise of N equal sensors drops by sqrt(N) (the angle
// random walk of the combined gyro); correlated errors (a common bias,
// vibration) do not average out, so calibrate each sensor first
// (nav::ImuPreprocessor).
#pragma once

#include <string>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"

namespace dualheading::nav {

struct ImuArrayOptions {
  enum class Resampling {
    // Linear interpolation between the two samples around the output time;
    // the sensor is missing there when they are more than max_gap_s apart.
    // Note: interpolating white noise between offset time stamps lowers and
    // correlates it (use kNearest for noise studies on offset clocks).
    kLinear,
    // The sensor's nearest sample, if within tolerance_s of the output time.
    kNearest,
  };
  Resampling resampling = Resampling::kLinear;
  // Output rate [Hz]; 0 = the time stamps of the first stream (gaps in the
  // first stream are then gaps in the output). With a rate, the output runs
  // from the earliest first sample to the latest last sample of all streams.
  double output_rate_hz = 0.0;
  // kLinear: largest spacing of two samples to interpolate between [s];
  // 0 = 1.5 x the stream's median sample interval (so one lost sample is a
  // dropout, not interpolated over).
  double max_gap_s = 0.0;
  // kNearest: largest distance to the nearest sample [s]; 0 = half the
  // stream's median sample interval.
  double tolerance_s = 0.0;
  // An output sample needs at least this many sensors, else it is dropped.
  int min_sensors = 1;
  bool IsValid(std::string* why) const;
};

class ImuArray {
 public:
  using Options = ImuArrayOptions;

  struct SensorReport {
    std::size_t input_samples = 0;
    std::size_t used = 0;     // output samples this sensor contributed to
    std::size_t missing = 0;  // output times it had no sample for (gap, dropout, outside)
    double median_interval_s = 0.0;
  };
  struct Summary {
    bool usable = false;  // at least one output sample
    std::string message;  // what went wrong, empty when fine
    int sensors = 0;
    std::size_t output_samples = 0;
    std::size_t candidate_times = 0;  // output times considered
    std::size_t dropped = 0;          // times with fewer than min_sensors sensors
    std::size_t full = 0;             // output samples with every sensor present
    std::vector<SensorReport> per_sensor;
    std::string BriefReport() const;
  };
  struct Result {
    std::vector<io::ImuSample> samples;  // time ordered
    Summary summary;
  };

  explicit ImuArray(const Options& options = Options()) : options_(options) {}

  // `streams[i]` is sensor i's samples in time order (as io::ImuCsv reads
  // them, already calibrated); streams may have different clocks, rates,
  // gaps and dropouts.
  Result Combine(const std::vector<std::vector<io::ImuSample>>& streams) const;

 private:
  Options options_;
};

}  // namespace dualheading::nav
