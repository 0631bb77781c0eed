// SphereRefiner: the local, integer-fixed refinement of one search seed with
// Ceres. Integers are rounded at the seed, N = round(dd - H b_seed); the
// whitened residuals W (dd - N - H b) (W = L^-1, Q = L L^T) are minimised
//   - fixed length: over b = L u with u on ceres::SphereManifold<3>, so |b| = L
//     exactly, or
//   - free length (length_sigma_m > 0): over a free 3-vector b with the prior
//     residual (|b| - L) / length_sigma_m.
// After convergence the integers are re-rounded at b-hat and the problem is
// solved again if they changed. The (heading, pitch) covariance comes from
// ceres::Covariance's ambient block of u (or b), projected with the Jacobian
// of (heading, pitch): the tangent block of SphereManifold would be 4x too
// large (API_NOTES pitfall 4).
#pragma once

#include <Eigen/Core>
#include <string>

#include "dualheading/solver/dd/dd_system.h"
#include "dualheading/solver/heading/search_seed.h"

namespace dualheading::solver {

class SphereRefiner {
 public:
  // What a composing solver passes through unchanged (HeadingSolver holds
  // only this; length prior and covariance it sets itself).
  struct Tuning {
    // Ceres limits; the problem is tiny (2-3 parameters, n residuals).
    int max_iterations = 50;
    double function_tolerance = 1e-12;
    double gradient_tolerance = 1e-14;
    double parameter_tolerance = 1e-12;
    // Re-round-and-re-solve passes allowed when b-hat implies other integers.
    int max_reroundings = 3;
  };
  struct Options : Tuning {
    // 0: baseline length fixed (sphere); > 0: length free with this prior sigma [m].
    double length_sigma_m = 0.0;
    // Run ceres::Covariance on the result (costs ~as much as the solve).
    bool compute_covariance = true;

    bool IsValid(std::string* error) const;
  };

  struct Result {
    bool converged = false;  // Ceres converged and the integers were stable
    Eigen::Vector3d b_enu_m = Eigen::Vector3d::Zero();
    Eigen::VectorXd integers;  // N per row [cycles], integral values
    // Sum of squared whitened residuals (chi^2), the length prior included.
    double ssr = 0.0;
    double heading_deg = 0.0;  // [0, 360)
    double pitch_deg = 0.0;
    bool covariance_valid = false;
    Eigen::Matrix2d covariance_deg2 = Eigen::Matrix2d::Zero();  // (heading, pitch)
    Eigen::Matrix3d covariance_b_m2 = Eigen::Matrix3d::Zero();  // ambient, rank 2 if fixed
    int num_iterations = 0;                                     // Ceres iterations, all passes
    int num_reroundings = 0;                                    // passes after the first
    std::string message;  // Ceres' report of the last pass, or the failure
  };

  // Refines from a seed direction (azimuth/elevation); integers are rounded there.
  static Result Refine(const DdSystem& system, double length_m, const SearchSeed& seed,
                       const Options& options);
  // Refines from a baseline with given integers (e.g. kept by a tracker).
  static Result RefineWithIntegers(const DdSystem& system, double length_m,
                                   const Eigen::Vector3d& b_start_enu_m,
                                   const Eigen::VectorXd& integers, const Options& options);
};

}  // namespace dualheading::solver
