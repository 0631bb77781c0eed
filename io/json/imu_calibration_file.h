// ImuCalibrationFile: per-sensor IMU calibration (the paper's Fig. 2
// preprocessing: offset, scale factor and cross-axis sensitivity) in JSON,
// one entry per sensor so an IMU array (the paper's RE-IMU: 14 MEMS IMUs)
// fits in one file.
//
// Error model of each triad (gyro and accelerometer), applied by
// nav::ImuPreprocessor:
//   measured = (I + S + C) * true + offset
//   true     = (I + S + C)^-1 * (measured - offset)
// with S = diag(scale_factor_error) (dimensionless, 0 = nominal scale;
// 0.01 = the sensor reads 1 % high) and C the cross-axis sensitivity matrix
// with zero diagonal: C(i, j) is how much of the true rate about axis j
// appears on axis i. Axes are body axes x forward, y left, z up as in
// io/csv/imu_csv.h.
//
// Format (UTF-8 JSON; "#" comments are not allowed):
//   {
//     "format": "dualheading-imu-calibration",      optional, checked if present
//     "version": 1,                                  optional, must be 1
//     "sensors": [                                   required, at least one
//       {
//         "id": "imu00",                             required, unique string
//         "gyro": {                                  required
//           "offset_dps":   [bx, by, bz],            exactly one of offset_dps
//           "offset_radps": [bx, by, bz],              or offset_radps
//           "scale_factor_error": [sx, sy, sz],      required, dimensionless
//           "cross_axis": [[0, cxy, cxz],            required, 3x3, zero diagonal
//                          [cyx, 0, cyz],
//                          [czx, czy, 0]]
//         },
//         "accel": {                                 optional (absent: identity)
//           "offset_mps2": [bx, by, bz],             required in the block
//           "scale_factor_error": [sx, sy, sz],      required
//           "cross_axis": [[...], [...], [...]]      required
//         }
//       }
//     ]
//   }
// Unknown keys are rejected (a misspelt key must not silently mean "zero").
// Every number must be finite; |scale_factor_error| and |cross_axis| entries
// must be below 0.5 (larger ones are a unit mistake, e.g. ppm or percent).
// Read throws io::ParseError naming the file, the line for JSON syntax
// errors (NaN and Infinity are not JSON and fail there) and the key path
// (e.g. "sensors[2].gyro.cross_axis") for content errors.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

struct ImuCalibration {
  std::string id;
  Eigen::Vector3d gyro_offset_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale_factor_error = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_cross_axis = Eigen::Matrix3d::Zero();  // zero diagonal
  // False when the file has no "accel" block: the accelerometer is used as
  // measured (the fields below stay at the identity calibration).
  bool has_accel = false;
  Eigen::Vector3d accel_offset_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale_factor_error = Eigen::Vector3d::Zero();
  Eigen::Matrix3d accel_cross_axis = Eigen::Matrix3d::Zero();

  // I + S + C: maps true to measured (before the offset).
  Eigen::Matrix3d GyroDistortion() const;
  Eigen::Matrix3d AccelDistortion() const;
};

class ImuCalibrationFile {
 public:
  static constexpr const char* kFormatName = "dualheading-imu-calibration";
  static constexpr double kMaxRelativeError = 0.5;

  // All sensors in file order. Throws ParseError (see above).
  static std::vector<ImuCalibration> Read(const std::string& path);
  // Parses JSON text; `name` is used in error messages.
  static std::vector<ImuCalibration> Parse(const std::string& text, const std::string& name);
  // Writes the format above (gyro offsets in deg/s); false if the file
  // cannot be written.
  static bool Write(const std::string& path, const std::vector<ImuCalibration>& sensors);
  // The sensor with this id, or nullptr.
  static const ImuCalibration* Find(const std::vector<ImuCalibration>& sensors,
                                    const std::string& id);
};

}  // namespace dualheading::io
