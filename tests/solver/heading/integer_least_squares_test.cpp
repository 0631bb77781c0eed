// LAMBDA integer least squares against brute-force enumeration on small
// random problems, and the invariants of the decorrelation.
#include "dualheading/solver/heading/integer_least_squares.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <utility>
#include <vector>

namespace dualheading::solver {
namespace {

// Random SPD matrix with eigenvalues log-uniform in [1, condition] * scale and
// random eigenvectors: condition 1e4..1e6 gives the elongated, strongly
// correlated ellipsoids of GNSS float ambiguities.
Eigen::MatrixXd RandomSpd(int n, double condition, double scale, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd u = qr.householderQ();
  std::uniform_real_distribution<double> e(0.0, std::log(condition));
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) lambda(i) = scale * std::exp(e(rng));
  lambda(0) = scale;  // pin the spread so the condition number is as asked
  if (n > 1) lambda(n - 1) = scale * condition;
  Eigen::MatrixXd q = u * lambda.asDiagonal() * u.transpose();
  return 0.5 * (q + q.transpose());
}

double QuadraticForm(const Eigen::VectorXd& a, const Eigen::VectorXd& z,
                     const Eigen::MatrixXd& q_inv) {
  const Eigen::VectorXd r = a - z;
  return r.dot(q_inv * r);
}

struct BruteForce {
  std::vector<std::pair<double, Eigen::VectorXd>> best;  // ascending
  long long enumerated = 0;
};

// Every integer vector in a box that provably contains the k best. The
// enumeration runs over y in the basis B (integer, unimodular, so x = B^-T y
// covers every integer vector exactly once): with chi2 an upper bound of the
// k-th best norm (k norms of simple candidates), any y with norm <= chi2
// satisfies |y_hat_i - y_i| <= sqrt(chi2 (B^T Q B)_ii). Norms are taken in
// the original space. B = I is the plain brute force; for badly conditioned Q
// its box is astronomically large, so B = the LAMBDA Z (whose unimodularity
// is tested separately) keeps the box small while still checking the search.
std::optional<BruteForce> EnumerateBest(const Eigen::VectorXd& a, const Eigen::MatrixXd& q, int k,
                                        const Eigen::MatrixXd& basis, long long max_points) {
  const int n = static_cast<int>(a.size());
  const Eigen::MatrixXd q_inv = q.inverse();
  const Eigen::MatrixXd to_x = basis.inverse().transpose().array().round().matrix();
  const Eigen::VectorXd y_hat = basis.transpose() * a;
  const Eigen::MatrixXd q_y = basis.transpose() * q * basis;
  std::vector<double> simple;
  const Eigen::VectorXd r = y_hat.array().round().matrix();
  simple.push_back(QuadraticForm(a, to_x * r, q_inv));
  for (int i = 0; i < n; ++i) {
    for (double s : {-1.0, 1.0}) {
      Eigen::VectorXd y = r;
      y(i) += s;
      simple.push_back(QuadraticForm(a, to_x * y, q_inv));
    }
  }
  std::sort(simple.begin(), simple.end());
  const double chi2 = simple[k - 1] * (1.0 + 1e-9);
  Eigen::VectorXd lo(n), hi(n);
  double points = 1.0;
  for (int i = 0; i < n; ++i) {
    const double w = std::sqrt(chi2 * q_y(i, i));
    lo(i) = std::ceil(y_hat(i) - w);
    hi(i) = std::floor(y_hat(i) + w);
    points *= hi(i) - lo(i) + 1.0;
  }
  if (points > static_cast<double>(max_points)) return std::nullopt;
  BruteForce bf;
  Eigen::VectorXd y = lo;
  while (true) {
    ++bf.enumerated;
    const Eigen::VectorXd x = to_x * y;
    const double norm = QuadraticForm(a, x, q_inv);
    if (norm <= chi2) bf.best.emplace_back(norm, x);
    int i = 0;
    while (i < n && y(i) == hi(i)) {
      y(i) = lo(i);
      ++i;
    }
    if (i == n) break;
    y(i) += 1.0;
  }
  std::sort(bf.best.begin(), bf.best.end(),
            [](const auto& u, const auto& v) { return u.first < v.first; });
  return bf;
}

struct Problem {
  Eigen::VectorXd a;
  Eigen::MatrixXd q;
};

Problem MakeProblem(int n, double condition, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  const double scale = condition > 100.0 ? 0.02 : 0.3;
  Problem p;
  p.a.resize(n);
  for (int i = 0; i < n; ++i) p.a(i) = u(rng);
  p.q = RandomSpd(n, condition, scale, rng);
  return p;
}

TEST(LtdlDecompose, ReconstructsCovariance) {
  std::mt19937 rng(1);
  for (int n = 1; n <= 8; ++n) {
    const Eigen::MatrixXd q = RandomSpd(n, 1e3, 0.1, rng);
    const LtdlFactor f = LtdlDecompose(q);
    ASSERT_TRUE(f.ok);
    EXPECT_TRUE(f.l.isLowerTriangular(0.0));
    EXPECT_TRUE((f.l.diagonal().array() == 1.0).all());
    EXPECT_TRUE((f.d.array() > 0.0).all());
    const Eigen::MatrixXd back = f.l.transpose() * f.d.asDiagonal() * f.l;
    EXPECT_LT((back - q).norm(), 1e-12 * q.norm()) << "n=" << n;
    // D(n-1) is the unconditional variance of the last entry.
    EXPECT_NEAR(f.d(n - 1), q(n - 1, n - 1), 1e-15);
  }
}

TEST(LtdlDecompose, RejectsNonPositiveDefiniteAndAsymmetric) {
  Eigen::MatrixXd q(2, 2);
  q << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_FALSE(LtdlDecompose(q).ok);
  q << 1.0, 0.5, 0.0, 1.0;
  EXPECT_FALSE(LtdlDecompose(q).ok);
  EXPECT_FALSE(LtdlDecompose(Eigen::MatrixXd::Zero(3, 3)).ok);
}

TEST(Decorrelate, UnimodularAndPreservesDeterminant) {
  std::mt19937 rng(2);
  int total_permutations = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 9;  // 2..10
    const double condition = trial % 2 ? 1e6 : 10.0;
    const Eigen::MatrixXd q = RandomSpd(n, condition, 0.05, rng);
    Eigen::VectorXd a = Eigen::VectorXd::Random(n) * 30.0;
    const Decorrelation dec = Decorrelate(a, q);
    ASSERT_TRUE(dec.ok) << dec.message;
    total_permutations += dec.num_permutations;
    // Integer, unimodular, with an exact integer inverse.
    EXPECT_TRUE((dec.z.array() == dec.z.array().round()).all());
    EXPECT_TRUE((dec.z_inverse.array() == dec.z_inverse.array().round()).all());
    EXPECT_TRUE((dec.z * dec.z_inverse).isIdentity(0.0));
    EXPECT_NEAR(std::abs(dec.z.determinant()), 1.0, 1e-9);
    // Q_z = Z^T Q Z = L^T D L, det Q_z = prod D = det Q.
    const Eigen::MatrixXd qz = dec.z.transpose() * q * dec.z;
    const Eigen::MatrixXd ltdl = dec.l.transpose() * dec.d.asDiagonal() * dec.l;
    EXPECT_LT((qz - ltdl).norm(), 1e-9 * qz.norm());
    EXPECT_NEAR(dec.d.prod() / q.determinant(), 1.0, 1e-6);
    EXPECT_LT((dec.z_hat - dec.z.transpose() * a).norm(), 1e-9 * (1.0 + a.norm()));
    // Reduced: size-reduced below the diagonal, no improving permutation left.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < i; ++j) EXPECT_LE(std::abs(dec.l(i, j)), 0.5 + 1e-12);
    }
    for (int k = 0; k + 1 < n; ++k) {
      const double delta = dec.d(k) + dec.l(k + 1, k) * dec.l(k + 1, k) * dec.d(k + 1);
      EXPECT_GE(delta, dec.d(k + 1) * (1.0 - 1e-8));
    }
    // Decorrelation works: Q_z is not more correlated than Q.
    if (condition > 100.0) {
      EXPECT_LE(qz.diagonal().prod(), q.diagonal().prod() * (1.0 + 1e-9));
    }
  }
  EXPECT_GT(total_permutations, 0);
}

void ExpectMatchesBruteForce(double condition, int num_candidates, unsigned seed) {
  std::mt19937 rng(seed);
  int compared = 0, plain = 0;
  long long nodes = 0, enumerated = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + trial % 5;  // 2..6
    const Problem p = MakeProblem(n, condition, rng);
    std::optional<BruteForce> bf =
        EnumerateBest(p.a, p.q, num_candidates, Eigen::MatrixXd::Identity(n, n), 1'000'000);
    if (bf) {
      ++plain;
    } else {
      const Decorrelation dec = Decorrelate(p.a, p.q);
      ASSERT_TRUE(dec.ok);
      bf = EnumerateBest(p.a, p.q, num_candidates, dec.z, 1'000'000);
    }
    ASSERT_TRUE(bf.has_value());
    ASSERT_GE(static_cast<int>(bf->best.size()), num_candidates);
    const IntegerCandidates c = SearchIntegers(p.a, p.q, num_candidates);
    ASSERT_TRUE(c.ok) << c.message;
    ASSERT_EQ(static_cast<int>(c.candidates.size()), num_candidates);
    for (int i = 0; i < num_candidates; ++i) {
      EXPECT_EQ(c.candidates[i], bf->best[i].second)
          << "n=" << n << " trial=" << trial << " candidate " << i;
      EXPECT_NEAR(c.squared_norms[i], bf->best[i].first, 1e-7 * (1.0 + bf->best[i].first));
    }
    nodes += c.nodes_visited;
    enumerated += bf->enumerated;
    ++compared;
  }
  EXPECT_EQ(compared, 100);
  if (condition < 100.0) {
    EXPECT_EQ(plain, compared);
  }
  std::printf(
      "condition %.0e, k=%d: %d problems (%d in the plain basis), search nodes %lld vs brute "
      "force %lld\n",
      condition, num_candidates, compared, plain, nodes, enumerated);
}

TEST(SearchIntegers, BestTwoMatchBruteForceWellConditioned) {
  ExpectMatchesBruteForce(10.0, 2, 11);
}
TEST(SearchIntegers, BestTwoMatchBruteForceBadlyConditioned) {
  ExpectMatchesBruteForce(1e5, 2, 12);
}
TEST(SearchIntegers, BestFiveMatchBruteForce) { ExpectMatchesBruteForce(1e3, 5, 13); }

TEST(SearchIntegers, LargeAmbiguitiesGiveShiftedAnswer) {
  std::mt19937 rng(5);
  const Problem p = MakeProblem(5, 1e4, rng);
  const IntegerCandidates small = SearchIntegers(p.a, p.q);
  Eigen::VectorXd shift(5);
  shift << 1e6, -2e6, 345678, 7e5, -9e5;
  const IntegerCandidates large = SearchIntegers(p.a + shift, p.q);
  ASSERT_TRUE(small.ok && large.ok);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(large.candidates[i], small.candidates[i] + shift);
    EXPECT_NEAR(large.squared_norms[i], small.squared_norms[i],
                1e-6 * (1.0 + small.squared_norms[i]));
  }
}

TEST(SearchIntegers, OneDimension) {
  Eigen::VectorXd a(1);
  a << 2.3;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Constant(1, 1, 0.04);
  const IntegerCandidates c = SearchIntegers(a, q, 3);
  ASSERT_TRUE(c.ok);
  ASSERT_EQ(c.candidates.size(), 3u);
  EXPECT_EQ(c.candidates[0](0), 2.0);
  EXPECT_EQ(c.candidates[1](0), 3.0);
  EXPECT_EQ(c.candidates[2](0), 1.0);
  EXPECT_NEAR(c.squared_norms[0], 0.09 / 0.04, 1e-12);
  EXPECT_NEAR(c.squared_norms[1], 0.49 / 0.04, 1e-12);
}

TEST(SearchIntegers, ReportsBadInput) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(3);
  EXPECT_FALSE(SearchIntegers(a, Eigen::MatrixXd::Identity(2, 2)).ok);
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(3, 3);
  q(2, 2) = -1.0;
  const IntegerCandidates c = SearchIntegers(a, q);
  EXPECT_FALSE(c.ok);
  EXPECT_FALSE(c.message.empty());
  EXPECT_FALSE(SearchIntegers(a, Eigen::MatrixXd::Identity(3, 3), 0).ok);
  a(1) = std::nan("");
  EXPECT_FALSE(SearchIntegers(a, Eigen::MatrixXd::Identity(3, 3)).ok);
  EXPECT_FALSE(SearchIntegers(Eigen::VectorXd(), Eigen::MatrixXd()).ok);
}

}  // namespace
}  // namespace dualheading::solver
