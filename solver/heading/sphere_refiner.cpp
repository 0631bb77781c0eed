// SphereRefiner: Ceres problem on the sphere (or free length with a prior).
#include "dualheading/solver/heading/sphere_refiner.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>

#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/cramer_rao.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"

namespace dualheading::solver {
namespace {

// r = y - A x with the analytic Jacobian -A; x is u (A = W H L) or b (A = W H).
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(Eigen::MatrixXd a, Eigen::VectorXd y) : a_(std::move(a)), y_(std::move(y)) {
    set_num_residuals(static_cast<int>(y_.size()));
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> x(parameters[0]);
    Eigen::Map<Eigen::VectorXd>(residuals, y_.size()) = y_ - a_ * x;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(jacobians[0], y_.size(),
                                                                            3) = -a_;
    }
    return true;
  }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd y_;
};

// (|b| - L) / sigma.
class LengthPrior final : public ceres::SizedCostFunction<1, 3> {
 public:
  LengthPrior(double length_m, double sigma_m) : length_m_(length_m), sigma_m_(sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> b(parameters[0]);
    const double norm = b.norm();
    residuals[0] = (norm - length_m_) / sigma_m_;
    if (jacobians && jacobians[0]) {
      const Eigen::Vector3d g =
          norm > 0 ? Eigen::Vector3d(b / (norm * sigma_m_)) : Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) jacobians[0][k] = g(k);
    }
    return true;
  }

 private:
  double length_m_, sigma_m_;
};

}  // namespace

bool SphereRefiner::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(function_tolerance > 0 && gradient_tolerance > 0 && parameter_tolerance > 0))
    return fail("tolerances must be > 0");
  if (!(length_sigma_m >= 0.0)) return fail("length_sigma_m must be >= 0");
  if (max_reroundings < 0) return fail("max_reroundings must be >= 0");
  return true;
}

SphereRefiner::Result SphereRefiner::Refine(const DdSystem& system, double length_m,
                                            const SearchSeed& seed, const Options& options) {
  const Eigen::Vector3d b =
      length_m * WrappedPhaseCost::Direction(seed.azimuth_rad, seed.elevation_rad);
  Eigen::VectorXd n(system.NumRows());
  for (int i = 0; i < system.NumRows(); ++i)
    n(i) = std::round(system.rows[i].dd_cycles - system.rows[i].h_enu_cpm.dot(b));
  return RefineWithIntegers(system, length_m, b, n, options);
}

SphereRefiner::Result SphereRefiner::RefineWithIntegers(const DdSystem& system, double length_m,
                                                        const Eigen::Vector3d& b_start_enu_m,
                                                        const Eigen::VectorXd& integers,
                                                        const Options& options) {
  Result result;
  std::string error;
  const int n = system.NumRows();
  if (!options.IsValid(&error)) {
    result.message = "invalid options: " + error;
    return result;
  }
  if (n < 2 || integers.size() != n || !(length_m > 0.0) || !(b_start_enu_m.norm() > 0.0)) {
    result.message = "need >= 2 rows, one integer per row, length > 0 and a nonzero start";
    return result;
  }
  if (system.covariance_cycles2.rows() != n || system.covariance_cycles2.cols() != n) {
    result.message = "covariance size does not match the rows";
    return result;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(system.covariance_cycles2);
  if (llt.info() != Eigen::Success) {
    result.message = "DD covariance is not positive definite";
    return result;
  }
  const Eigen::MatrixXd l = llt.matrixL();
  const Eigen::MatrixXd w = l.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd h(n, 3);
  Eigen::VectorXd dd(n);
  for (int i = 0; i < n; ++i) {
    h.row(i) = system.rows[i].h_enu_cpm.transpose();
    dd(i) = system.rows[i].dd_cycles;
  }
  const Eigen::MatrixXd wh = w * h;
  const bool fixed_length = options.length_sigma_m <= 0.0;

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = 1;

  Eigen::VectorXd n_int = integers.array().round().matrix();
  // x is u (|u| = 1) with a fixed length, else b itself.
  Eigen::Vector3d x = fixed_length ? Eigen::Vector3d(b_start_enu_m.normalized())
                                   : Eigen::Vector3d(b_start_enu_m.normalized() * length_m);
  std::unique_ptr<ceres::Problem> problem;
  ceres::Solver::Summary summary;
  bool stable = false;
  for (int pass = 0; pass <= options.max_reroundings; ++pass) {
    problem = std::make_unique<ceres::Problem>();
    const Eigen::VectorXd y = w * (dd - n_int);
    problem->AddResidualBlock(
        new LinearResidual(fixed_length ? Eigen::MatrixXd(wh * length_m) : wh, y), nullptr,
        x.data());
    if (fixed_length) {
      problem->SetManifold(x.data(), new ceres::SphereManifold<3>());
    } else {
      problem->AddResidualBlock(new LengthPrior(length_m, options.length_sigma_m), nullptr,
                                x.data());
    }
    ceres::Solve(solver_options, problem.get(), &summary);
    result.num_iterations += static_cast<int>(summary.iterations.size());
    result.num_reroundings = pass;
    const Eigen::Vector3d b = fixed_length ? Eigen::Vector3d(length_m * x) : x;
    const Eigen::VectorXd n_new = (dd - h * b).array().round().matrix();
    if (n_new == n_int) {
      stable = true;
      break;
    }
    if (pass == options.max_reroundings) break;
    n_int = n_new;
  }
  result.b_enu_m = fixed_length ? Eigen::Vector3d(length_m * x) : x;
  result.integers = n_int;
  result.ssr = 2.0 * summary.final_cost;
  result.heading_deg = CramerRao::HeadingDeg(result.b_enu_m);
  result.pitch_deg = CramerRao::PitchDeg(result.b_enu_m);
  result.message = summary.BriefReport();
  result.converged =
      summary.IsSolutionUsable() && summary.termination_type == ceres::CONVERGENCE && stable;
  if (!stable) result.message += "; integers still changing after re-rounding";

  if (options.compute_covariance && summary.IsSolutionUsable()) {
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = ceres::DENSE_SVD;
    cov_options.null_space_rank = 0;
    ceres::Covariance covariance(cov_options);
    std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> cov_x;
    if (covariance.Compute(blocks, problem.get()) &&
        covariance.GetCovarianceBlock(x.data(), x.data(), cov_x.data())) {
      // Ambient covariance of u (fixed) or b (free); the (heading, pitch)
      // Jacobian is the same for u and b since it ignores the radial part.
      const Eigen::Matrix3d cov = cov_x;
      result.covariance_b_m2 = fixed_length ? Eigen::Matrix3d(cov * length_m * length_m) : cov;
      const Eigen::Matrix<double, 2, 3> j = CramerRao::HeadingPitchJacobian(x);
      result.covariance_deg2 = j * cov * j.transpose() * (io::kRadToDeg * io::kRadToDeg);
      result.covariance_valid = result.covariance_deg2.allFinite();
    }
  }
  return result;
}

}  // namespace dualheading::solver
