// ImuPreprocessor: per-sample sensor error correction of the paper's Fig. 2
// preprocessing, from an io::ImuCalibration (io/json/imu_calibration_file.h):
//   measured = (I + S + C) * true + offset
//   true     = (I + S + C)^-1 * (measured - offset)
// for the gyro and (when calibrated) the accelerometer, with S the diagonal
// scale-factor error and C the zero-diagonal cross-axis sensitivity. The
// inverse is computed once; a singular or ill-conditioned distortion matrix
// makes the preprocessor unusable instead of amplifying noise silently.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/json/imu_calibration_file.h"

namespace dualheading::nav {

struct ImuPreprocessorOptions {
  // Correct the accelerometer too (when the calibration has an accel block).
  bool correct_accel = true;
  // Reject a distortion matrix whose 1-norm condition number exceeds this
  // (a real I + S + C is close to 1; a large value means a broken file).
  double max_condition_number = 10.0;
  bool IsValid(std::string* why) const;
};

class ImuPreprocessor {
 public:
  using Options = ImuPreprocessorOptions;

  struct Summary {
    bool usable = false;      // the calibration could be inverted
    std::string message;      // why not, empty when usable
    std::size_t samples = 0;  // samples corrected by the last Apply(vector)
    double gyro_condition_number = 0.0;
    double accel_condition_number = 0.0;
    bool accel_corrected = false;
    std::string BriefReport() const;
  };

  explicit ImuPreprocessor(const io::ImuCalibration& calibration,
                           const Options& options = Options());

  bool usable() const { return summary_.usable; }
  const Summary& summary() const { return summary_; }

  // One sample: gyro and accel corrected, time unchanged. When !usable() the
  // sample is returned unchanged (check usable() first).
  io::ImuSample Apply(const io::ImuSample& measured) const;
  // Every sample (empty when !usable()); `summary` (optional) receives the
  // Summary with the count.
  std::vector<io::ImuSample> Apply(const std::vector<io::ImuSample>& measured,
                                   Summary* summary = nullptr) const;

  const Eigen::Matrix3d& gyro_correction() const { return gyro_inverse_; }

 private:
  io::ImuCalibration calibration_;
  Options options_;
  Summary summary_;
  bool correct_accel_ = false;
  Eigen::Matrix3d gyro_inverse_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d accel_inverse_ = Eigen::Matrix3d::Identity();
};

}  // namespace dualheading::nav
