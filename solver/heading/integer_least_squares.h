// Integer least squares by the LAMBDA method (Teunissen 1995): LtDL
// factorisation of the float ambiguity covariance, decorrelation by integer
// Gauss transforms and permutations (Z), and the search for the k best integer
// vectors with a shrinking ellipsoid in the depth-first, Schnorr-Euchner
// ordering of MLAMBDA (Chang, Yang & Zhou 2005).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dualheading::solver {

// Q = L^T D L with L unit lower triangular and D > 0 diagonal. This order
// (not L D L^T) makes D(n-1) the unconditional variance of the last entry and
// D(i) the variance of entry i conditioned on entries i+1..n-1, which is the
// order the search walks.
struct LtdlFactor {
  Eigen::MatrixXd l;  // unit lower triangular
  Eigen::VectorXd d;  // conditional variances, all > 0 when ok
  bool ok = false;    // false if Q is not symmetric positive definite
};
LtdlFactor LtdlDecompose(const Eigen::MatrixXd& covariance);

// The decorrelated problem z_hat = Z^T a_hat, Q_z = Z^T Q Z = L^T D L, with Z
// integer and unimodular (|det Z| = 1), |L(i,j)| <= 1/2 below the diagonal and
// D(k) + L(k+1,k)^2 D(k+1) >= D(k+1) for every k (no permutation would lower
// a later conditional variance).
struct Decorrelation {
  Eigen::MatrixXd z;          // integer, a -> z = Z^T a
  Eigen::MatrixXd z_inverse;  // integer, kept exactly alongside Z
  Eigen::MatrixXd l;
  Eigen::VectorXd d;
  Eigen::VectorXd z_hat;  // Z^T a_hat
  int num_permutations = 0;
  bool ok = false;
  std::string message;
};
Decorrelation Decorrelate(const Eigen::VectorXd& float_ambiguities,
                          const Eigen::MatrixXd& covariance);

struct IntegerSearchOptions {
  // How many of the best integer vectors to return (>= 1). Two are needed for
  // the ratio test.
  int num_candidates = 2;
  // Guard against pathological inputs: the search gives up (ok = false) after
  // visiting this many tree nodes.
  long long max_nodes = 50'000'000;
};

struct IntegerCandidates {
  // Best first; each an integer vector (stored as double) in the original
  // ambiguity space.
  std::vector<Eigen::VectorXd> candidates;
  // (a_hat - z)^T Q^-1 (a_hat - z) of each candidate, ascending.
  std::vector<double> squared_norms;
  int num_permutations = 0;  // of the decorrelation
  long long nodes_visited = 0;
  bool ok = false;
  std::string message;
};

// The num_candidates integer vectors closest to float_ambiguities in the
// metric of covariance^-1. Fails (ok = false, message) on size mismatch,
// non-finite input, a covariance that is not positive definite, or too few
// integer vectors (dimension 0 with more than one candidate requested).
IntegerCandidates SearchIntegers(const Eigen::VectorXd& float_ambiguities,
                                 const Eigen::MatrixXd& covariance, int num_candidates = 2);
IntegerCandidates SearchIntegers(const Eigen::VectorXd& float_ambiguities,
                                 const Eigen::MatrixXd& covariance,
                                 const IntegerSearchOptions& options);

}  // namespace dualheading::solver
