// SphereFit::Minimize: secular equation of the sphere-constrained quadratic.
#include "dualheading/solver/heading/sphere_fit.h"

#include <algorithm>
#include <cmath>

namespace dualheading::solver {

SphereFit SphereFit::Minimize(const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& eigen,
                              const Eigen::Vector3d& g, double c, double length_m) {
  SphereFit fit;
  if (eigen.info() != Eigen::Success || !(length_m > 0.0)) return fit;
  const Eigen::Vector3d lam = eigen.eigenvalues();  // ascending
  const Eigen::Vector3d gh = eigen.eigenvectors().transpose() * g;
  // x(t)_i = gh_i / (lam_i - lam_0 + t), t = lam_0 - mu > 0; |x(t)| falls with t.
  auto norm_at = [&](double t) {
    double s = 0.0;
    for (int i = 0; i < 3; ++i) s += std::pow(gh(i) / (lam(i) - lam(0) + t), 2);
    return std::sqrt(s);
  };
  double lo = std::abs(gh(0)) / length_m, hi = gh.norm() / length_m;
  if (!(hi > 0.0)) return fit;
  lo = std::max(lo, 1e-12 * hi);
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (norm_at(mid) > length_m ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x(i) = gh(i) / (lam(i) - lam(0) + t);
  // The hard case (gh_0 = 0) leaves |x| < L: the rest lies along v_0.
  x *= length_m / x.norm();
  fit.b = eigen.eigenvectors() * x;
  fit.ssr = std::max(0.0, c - 2.0 * gh.dot(x) + (lam.array() * x.array().square()).sum());
  fit.ok = fit.b.allFinite() && std::isfinite(fit.ssr);
  return fit;
}

}  // namespace dualheading::solver
