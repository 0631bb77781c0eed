// CodeBaseline: DD code least squares.
#include "dualheading/solver/heading/code_baseline.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

namespace dualheading::solver {

bool CodeBaseline::InvertSpd(const Eigen::MatrixXd& m, Eigen::MatrixXd* inverse) {
  if (m.rows() == 0 || !m.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  if (eig.info() != Eigen::Success) return false;
  const double max_ev = eig.eigenvalues().maxCoeff();
  if (!(eig.eigenvalues().minCoeff() > 1e-12 * max_ev)) return false;
  *inverse = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
             eig.eigenvectors().transpose();
  return true;
}

CodeBaseline::Result CodeBaseline::Compute(const DdSystem& system) {
  Result r;
  const int n = system.NumRows();
  std::vector<int> code_rows;
  const Eigen::MatrixXd& qc = system.code_covariance_m2;
  if (qc.rows() == n && qc.cols() == n) {
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(system.rows[i].dd_code_m)) code_rows.push_back(i);
    }
  }
  const int m = static_cast<int>(code_rows.size());
  r.num_rows = m;
  if (m < 3) {
    r.message = "the float solution needs DD code rows (have " + std::to_string(m) + ", need 3)";
    return r;
  }
  Eigen::MatrixXd g(m, 3), qc_sub(m, m);
  Eigen::VectorXd rho(m);
  for (int a = 0; a < m; ++a) {
    const DdRow& row = system.rows[code_rows[a]];
    g.row(a) = row.wavelength_m * row.h_enu_cpm.transpose();
    rho(a) = row.dd_code_m;
    for (int b = 0; b < m; ++b) qc_sub(a, b) = qc(code_rows[a], code_rows[b]);
  }
  Eigen::MatrixXd qc_inv;
  if (!InvertSpd(qc_sub, &qc_inv)) {
    r.message = "code DD covariance not positive definite";
    return r;
  }
  r.information_per_m2 = g.transpose() * qc_inv * g;
  Eigen::MatrixXd q_b;
  if (!InvertSpd(r.information_per_m2, &q_b)) {
    r.message = "code rows do not determine the baseline (geometry rank < 3)";
    return r;
  }
  r.covariance_m2 = q_b;
  r.rhs_per_m = g.transpose() * qc_inv * rho;
  // Same operation order as the joint normal equations had before this
  // class: the float baseline is bit-identical.
  r.b_enu_m = q_b * g.transpose() * qc_inv * rho;
  const Eigen::VectorXd res = rho - g * r.b_enu_m;
  r.ssr = res.dot(qc_inv * res);
  r.ok = true;
  return r;
}

}  // namespace dualheading::solver
