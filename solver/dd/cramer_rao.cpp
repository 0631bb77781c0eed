// CramerRao: Fisher information of (heading, pitch) on the sphere.
#include "dualheading/solver/dd/cramer_rao.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"

namespace dualheading::solver {

double CramerRao::HeadingDeg(const Eigen::Vector3d& b) {
  return io::Wrap360_deg(std::atan2(b.x(), b.y()) * io::kRadToDeg);
}

double CramerRao::PitchDeg(const Eigen::Vector3d& b) {
  return std::atan2(b.z(), std::hypot(b.x(), b.y())) * io::kRadToDeg;
}

Eigen::Matrix<double, 2, 3> CramerRao::HeadingPitchJacobian(const Eigen::Vector3d& b) {
  const double e = b.x(), n = b.y(), u = b.z();
  const double rho2 = e * e + n * n;
  const double rho = std::sqrt(rho2);
  const double r2 = rho2 + u * u;
  Eigen::Matrix<double, 2, 3> j;
  j << n / rho2, -e / rho2, 0.0,                           // heading = atan2(E, N)
      -u * e / (rho * r2), -u * n / (rho * r2), rho / r2;  // pitch = atan2(U, rho)
  return j;
}

CramerRao::Result CramerRao::Compute(const DdSystem& system, const Eigen::Vector3d& b_enu_m) {
  Result result;
  const int n = system.NumRows();
  const double length = b_enu_m.norm();
  if (n < 2 || !(length > 0.0)) return result;
  const double y = std::atan2(b_enu_m.x(), b_enu_m.y());
  const double p = std::atan2(b_enu_m.z(), std::hypot(b_enu_m.x(), b_enu_m.y()));
  Eigen::Matrix<double, 3, 2> db;  // d b / d(heading, pitch)
  db << length * std::cos(p) * std::cos(y), -length * std::sin(p) * std::sin(y),
      -length * std::cos(p) * std::sin(y), -length * std::sin(p) * std::cos(y), 0.0,
      length * std::cos(p);
  Eigen::MatrixXd h(n, 3);
  for (int i = 0; i < n; ++i) h.row(i) = system.rows[i].h_enu_cpm.transpose();
  const Eigen::MatrixXd j = h * db;
  const Eigen::LLT<Eigen::MatrixXd> q(system.covariance_cycles2);
  if (q.info() != Eigen::Success) return result;
  const Eigen::Matrix2d fisher = j.transpose() * q.solve(j);
  const double det = fisher.determinant();
  if (!(det > 1e-12 * fisher.squaredNorm())) return result;
  result.covariance_deg2 = fisher.inverse() * (io::kRadToDeg * io::kRadToDeg);
  result.sigma_heading_deg = std::sqrt(result.covariance_deg2(0, 0));
  result.sigma_pitch_deg = std::sqrt(result.covariance_deg2(1, 1));
  result.valid = true;
  return result;
}

}  // namespace dualheading::solver
