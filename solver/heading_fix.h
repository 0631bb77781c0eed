// HeadingFix: one epoch's heading solution as the rest of the system sees it
// (a value type, no solver dependencies).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/gnss_time.h"
#include "io/sat_id.h"

namespace dualheading::solver {

// kFixed: integers validated; kFloat: best candidate, validation failed (do
// not trust); kNone: nothing usable (too few rows, search/refine failed).
enum class FixStatus { kFixed, kFloat, kNone };
std::string ToString(FixStatus status);  // "fixed", "float", "none"

struct HeadingFix {
  io::GnssTime time;
  FixStatus status = FixStatus::kNone;
  // Vehicle attitude: the baseline's heading/pitch minus the mounting offsets.
  double heading_deg = 0.0;                                   // [0, 360), clockwise from north
  double pitch_deg = 0.0;                                     // up positive
  Eigen::Vector3d baseline_enu_m = Eigen::Vector3d::Zero();   // rover - base antenna
  double length_m = 0.0;                                      // |baseline_enu_m|
  Eigen::Matrix2d covariance_deg2 = Eigen::Matrix2d::Zero();  // (heading, pitch)
  double ratio = 0.0;  // SSR_2 / SSR_1 (+inf if there was no second candidate)
  double ssr = 0.0;    // chi^2 of the best candidate
  int num_sats = 0;
  int num_rows = 0;
  Eigen::VectorXd ambiguities;        // DD integers per row [cycles]
  std::vector<io::SatId> sats, refs;  // per row
  double crb_heading_deg = std::numeric_limits<double>::quiet_NaN();  // Cramer-Rao sigma
  double crb_pitch_deg = std::numeric_limits<double>::quiet_NaN();

  double sigma_heading_deg() const { return std::sqrt(covariance_deg2(0, 0)); }
  double sigma_pitch_deg() const { return std::sqrt(covariance_deg2(1, 1)); }
};

}  // namespace dualheading::solver
