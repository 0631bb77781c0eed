// FreeLengthFit: unconstrained least squares of the baseline, per-group
// whitening (the DD covariance is block diagonal by group).
#include "dualheading/solver/heading/free_length_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace dualheading::solver {

FreeLengthFit FreeLengthFit::FromNormal(const Eigen::Matrix3d& normal, const Eigen::Vector3d& g,
                                        double c, int rows) {
  FreeLengthFit fit;
  fit.rows = rows;
  if (rows < 4) return fit;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(normal);
  if (eig.info() != Eigen::Success) return fit;
  const Eigen::Vector3d lam = eig.eigenvalues();  // ascending
  if (!(lam(0) > 1e-12 * lam(2))) return fit;
  const Eigen::Matrix3d v = eig.eigenvectors();
  const Eigen::Matrix3d cov = v * lam.cwiseInverse().asDiagonal() * v.transpose();
  fit.b_enu_m = cov * g;
  fit.length_m = fit.b_enu_m.norm();
  if (!(fit.length_m > 0.0)) return fit;
  const Eigen::Vector3d u = fit.b_enu_m / fit.length_m;
  fit.sigma_m = std::sqrt(u.dot(cov * u));
  fit.ssr = std::max(0.0, c - g.dot(fit.b_enu_m));
  fit.ok = fit.b_enu_m.allFinite() && std::isfinite(fit.sigma_m) && std::isfinite(fit.ssr);
  return fit;
}

FreeLengthFit FreeLengthFit::Compute(const DdSystem& system, const Eigen::VectorXd& integers) {
  const int n = system.NumRows();
  if (integers.size() != n || system.covariance_cycles2.rows() != n ||
      system.covariance_cycles2.cols() != n)
    return FreeLengthFit{};
  std::map<int, std::vector<int>> by_group;
  for (int i = 0; i < n; ++i)
    if (std::isfinite(integers(i))) by_group[system.rows[i].group].push_back(i);
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  double c = 0.0;
  int rows = 0;
  for (const auto& [group, idx] : by_group) {
    const int k = static_cast<int>(idx.size());
    Eigen::MatrixXd cov(k, k), h(k, 3);
    Eigen::VectorXd y(k);
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) cov(a, b) = system.covariance_cycles2(idx[a], idx[b]);
      h.row(a) = system.rows[idx[a]].h_enu_cpm.transpose();
      y(a) = system.rows[idx[a]].dd_cycles - integers(idx[a]);
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(cov);
    if (llt.info() != Eigen::Success) return FreeLengthFit{};
    const Eigen::MatrixXd hw = llt.matrixL().solve(h);
    const Eigen::VectorXd yw = llt.matrixL().solve(y);
    normal += hw.transpose() * hw;
    g += hw.transpose() * yw;
    c += yw.squaredNorm();
    rows += k;
  }
  return FromNormal(normal, g, c, rows);
}

}  // namespace dualheading::solver
