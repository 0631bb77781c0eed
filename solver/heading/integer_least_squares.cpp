// LAMBDA integer least squares: factorisation, reduction and k-best search.
#include "dualheading/solver/heading/integer_least_squares.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dualheading::solver {
namespace {

// The zig-zag direction of Schnorr-Euchner enumeration: first towards the
// side of the conditional estimate.
double SideOf(double y) { return y >= 0.0 ? 1.0 : -1.0; }

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// One integer Gauss transform Z <- Z (I - mu e_i e_j^T), i > j, chosen to make
// |L(i,j)| <= 1/2. Only column j of L (rows >= i) changes.
void GaussTransform(int i, int j, Decorrelation& dec) {
  const double mu = std::round(dec.l(i, j));
  if (mu == 0.0) return;
  const int n = static_cast<int>(dec.d.size());
  dec.l.col(j).tail(n - i) -= mu * dec.l.col(i).tail(n - i);
  dec.z.col(j) -= mu * dec.z.col(i);
  dec.z_inverse.row(i) += mu * dec.z_inverse.row(j);
  dec.z_hat(j) -= mu * dec.z_hat(i);
}

// Swap entries k and k+1 and refactor the 2x2 block so that L stays unit
// lower triangular: with eta = L(k+1,k), delta = d_k + eta^2 d_{k+1} becomes
// the new d_{k+1}, d_k d_{k+1} / delta the new d_k.
void Permute(int k, double delta, Decorrelation& dec) {
  const int n = static_cast<int>(dec.d.size());
  const double eta = dec.l(k + 1, k);
  const double lambda = dec.d(k + 1) * eta / delta;
  dec.d(k) = dec.d(k) * dec.d(k + 1) / delta;
  dec.d(k + 1) = delta;
  if (k > 0) {
    const Eigen::RowVectorXd a = dec.l.row(k).head(k);
    const Eigen::RowVectorXd b = dec.l.row(k + 1).head(k);
    dec.l.row(k).head(k) = b - eta * a;
    dec.l.row(k + 1).head(k) = (1.0 - lambda * eta) * a + lambda * b;
  }
  dec.l(k + 1, k) = lambda;
  for (int r = k + 2; r < n; ++r) std::swap(dec.l(r, k), dec.l(r, k + 1));
  dec.z.col(k).swap(dec.z.col(k + 1));
  dec.z_inverse.row(k).swap(dec.z_inverse.row(k + 1));
  std::swap(dec.z_hat(k), dec.z_hat(k + 1));
}

}  // namespace

LtdlFactor LtdlDecompose(const Eigen::MatrixXd& covariance) {
  LtdlFactor f;
  const int n = static_cast<int>(covariance.rows());
  if (covariance.cols() != n || !AllFinite(covariance)) return f;
  const double scale = n > 0 ? covariance.diagonal().cwiseAbs().maxCoeff() : 0.0;
  if (n > 0 && (covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return f;
  }
  // Peel off the last row: Q(n-1, n-1) is d_{n-1}, Q(n-1, j) / d_{n-1} is
  // L(n-1, j); subtracting d_{n-1} l l^T leaves the leading block.
  Eigen::MatrixXd a = covariance;
  f.l = Eigen::MatrixXd::Identity(n, n);
  f.d = Eigen::VectorXd::Zero(n);
  for (int i = n - 1; i >= 0; --i) {
    const double di = a(i, i);
    if (!(di > 1e-15 * scale) || !std::isfinite(di)) return f;
    f.d(i) = di;
    for (int j = 0; j < i; ++j) f.l(i, j) = a(i, j) / di;
    for (int j = 0; j < i; ++j) {
      for (int k = 0; k <= j; ++k) a(j, k) -= di * f.l(i, j) * f.l(i, k);
    }
  }
  f.ok = true;
  return f;
}

Decorrelation Decorrelate(const Eigen::VectorXd& float_ambiguities,
                          const Eigen::MatrixXd& covariance) {
  Decorrelation dec;
  const int n = static_cast<int>(float_ambiguities.size());
  if (covariance.rows() != n || covariance.cols() != n) {
    dec.message = "covariance size does not match the float ambiguities";
    return dec;
  }
  if (!float_ambiguities.allFinite()) {
    dec.message = "float ambiguities are not finite";
    return dec;
  }
  LtdlFactor f = LtdlDecompose(covariance);
  if (!f.ok) {
    dec.message = "ambiguity covariance is not symmetric positive definite";
    return dec;
  }
  dec.l = std::move(f.l);
  dec.d = std::move(f.d);
  dec.z = Eigen::MatrixXd::Identity(n, n);
  dec.z_inverse = Eigen::MatrixXd::Identity(n, n);
  dec.z_hat = float_ambiguities;

  // Permutation pass: only L(k+1,k) needs reducing before each swap test.
  // After a swap at k the pair above (k+1) has a new d_{k+1} and L(k+2,k+1),
  // so step back up; pairs further up are untouched. The relative margin
  // keeps rounding noise from swapping back and forth.
  constexpr double kSwapMargin = 1.0 - 1e-9;
  const long long max_swaps = 1000LL * std::max(1, n) * std::max(1, n);
  int k = n - 2;
  while (k >= 0) {
    GaussTransform(k + 1, k, dec);
    const double delta = dec.d(k) + dec.l(k + 1, k) * dec.l(k + 1, k) * dec.d(k + 1);
    if (delta < kSwapMargin * dec.d(k + 1)) {
      Permute(k, delta, dec);
      if (++dec.num_permutations > max_swaps) {
        dec.message = "decorrelation did not converge";
        return dec;
      }
      k = std::min(k + 1, n - 2);
    } else {
      --k;
    }
  }
  // Full size reduction, last column first so that every column i > j used
  // to reduce column j is already final.
  for (int j = n - 2; j >= 0; --j) {
    for (int i = j + 1; i < n; ++i) GaussTransform(i, j, dec);
  }
  dec.ok = true;
  return dec;
}

IntegerCandidates SearchIntegers(const Eigen::VectorXd& float_ambiguities,
                                 const Eigen::MatrixXd& covariance, int num_candidates) {
  IntegerSearchOptions options;
  options.num_candidates = num_candidates;
  return SearchIntegers(float_ambiguities, covariance, options);
}

IntegerCandidates SearchIntegers(const Eigen::VectorXd& float_ambiguities,
                                 const Eigen::MatrixXd& covariance,
                                 const IntegerSearchOptions& options) {
  IntegerCandidates out;
  const int n = static_cast<int>(float_ambiguities.size());
  const int p = options.num_candidates;
  if (p < 1) {
    out.message = "num_candidates must be at least 1";
    return out;
  }
  if (n == 0) {
    out.message = "no ambiguities to fix";
    return out;
  }
  if (!float_ambiguities.allFinite()) {
    out.message = "float ambiguities are not finite";
    return out;
  }
  // Search near zero: large ambiguities (thousands of cycles) would otherwise
  // cost precision in the conditional estimates.
  const Eigen::VectorXd offset = float_ambiguities.array().round().matrix();
  const Decorrelation dec = Decorrelate(float_ambiguities - offset, covariance);
  out.num_permutations = dec.num_permutations;
  if (!dec.ok) {
    out.message = dec.message;
    return out;
  }
  const Eigen::MatrixXd& l = dec.l;
  const Eigen::VectorXd& d = dec.d;
  const Eigen::VectorXd& z_hat = dec.z_hat;

  // Depth-first from level n-1 to 0; at level k, abar is the estimate of
  // entry k conditioned on the integers chosen above, partial[k] the cost of
  // the levels above k. Candidates at each level are visited in order of
  // distance from abar (zig-zag), so a level is abandoned at the first one
  // outside the ellipsoid, whose radius chi2 shrinks to the p-th best found.
  std::vector<double> abar(n), zc(n), step(n), partial(n);
  std::vector<std::pair<double, Eigen::VectorXd>> found;  // (norm, z), sorted
  double chi2 = std::numeric_limits<double>::infinity();
  int k = n - 1;
  partial[k] = 0.0;
  abar[k] = z_hat(k);
  zc[k] = std::round(abar[k]);
  double y = abar[k] - zc[k];
  step[k] = SideOf(y);
  while (true) {
    if (++out.nodes_visited > options.max_nodes) {
      out.message = "integer search exceeded its node budget";
      return out;
    }
    const double dist = partial[k] + y * y / d(k);
    if (dist < chi2) {
      if (k > 0) {
        --k;
        partial[k] = dist;
        double s = z_hat(k);
        for (int j = k + 1; j < n; ++j) s -= l(j, k) * (abar[j] - zc[j]);
        abar[k] = s;
        zc[k] = std::round(s);
        y = abar[k] - zc[k];
        step[k] = SideOf(y);
        continue;
      }
      Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(zc.data(), n);
      if (static_cast<int>(found.size()) < p) {
        found.emplace_back(dist, std::move(z));
      } else {
        found.back() = {dist, std::move(z)};
      }
      std::sort(found.begin(), found.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      if (static_cast<int>(found.size()) == p) chi2 = found.back().first;
      zc[0] += step[0];
      y = abar[0] - zc[0];
      step[0] = -step[0] - SideOf(step[0]);
    } else {
      if (k == n - 1) break;
      ++k;
      zc[k] += step[k];
      y = abar[k] - zc[k];
      step[k] = -step[k] - SideOf(step[k]);
    }
  }
  // Back to the original space: a = Z^-T z (exact: Z^-1 is an integer matrix).
  for (auto& [norm, z] : found) {
    Eigen::VectorXd a = (dec.z_inverse.transpose() * z).array().round().matrix() + offset;
    out.candidates.push_back(std::move(a));
    out.squared_norms.push_back(norm);
  }
  out.ok = true;
  out.message = "ok";
  return out;
}

}  // namespace dualheading::solver
