// GridSearch: Fibonacci lattice evaluation, local minima, polish, selection.
#include "dualheading/solver/heading/grid_search.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"
#include "dualheading/solver/heading/code_baseline.h"

namespace dualheading::solver {
namespace {

constexpr double kGoldenAngle_rad = 2.399963229728653;  // pi (3 - sqrt 5)
const double kSinGolden = std::sin(kGoldenAngle_rad);
const double kCosGolden = std::cos(kGoldenAngle_rad);
// Adding and subtracting 1.5 * 2^52 rounds a double to the nearest integer
// with plain SSE2 arithmetic, which the compiler vectorises (std::round does
// not without SSE4.1). Exact for |x| < 2^51, ample for DD cycles.
constexpr double kRoundMagic = 6755399441055744.0;

// Lattice index range [first, last] whose z lies in [z_min, z_max].
void BandIndices(double z_min, double z_max, long long total, long long* first, long long* last) {
  *first = std::max(0LL, static_cast<long long>(std::ceil((1.0 - z_max) * total / 2.0 - 0.5)));
  *last =
      std::min(total - 1, static_cast<long long>(std::floor((1.0 - z_min) * total / 2.0 - 0.5)));
}

// The DD covariance that DoubleDifferencer and DdSimulator form is, per group
// of rows sharing a reference satellite, D + c v v^T (D diagonal, c the
// reference's SD variance in its own cycles, v_i = lambda_ref / lambda_i:
// 1 but for GLONASS FDMA) and zero between groups. Sherman-Morrison then
// gives r^T Q^-1 r = sum_g [sum_i r_i^2 / d_i - k_g (sum_i v_i r_i / d_i)^2]
// with k_g = 1 / (1 / c_g + sum_i v_i^2 / d_i): O(n) per lattice point
// instead of the O(n^2) triangular whitening, the same value up to rounding.
// `valid` is false for any other covariance, which then takes the whitening.
struct GroupedCovariance {
  bool valid = false;
  Eigen::VectorXd inv_d, v;
  std::vector<int> begin, end;  // rows [begin, end) of each group
  std::vector<double> k;

  explicit GroupedCovariance(const DdSystem& system) {
    const Eigen::MatrixXd& q = system.covariance_cycles2;
    const int n = system.NumRows();
    if (n == 0 || q.rows() != n || q.cols() != n) return;
    for (int i = 0; i < n; ++i) {
      if (i == 0 || system.rows[i].group != system.rows[i - 1].group) {
        for (int g = 0; g < static_cast<int>(begin.size()); ++g)
          if (system.rows[begin[g]].group == system.rows[i].group) return;  // not contiguous
        if (i > 0) end.push_back(i);
        begin.push_back(i);
      }
    }
    end.push_back(n);
    inv_d.resize(n);
    v.resize(n);
    for (int i = 0; i < n; ++i) v(i) = system.RefScale(i);
    for (std::size_t g = 0; g < begin.size(); ++g) {
      const int b = begin[g], e = end[g];
      const double c = e - b > 1 ? q(b + 1, b) / (v(b + 1) * v(b)) : 0.0;
      if (!(c >= 0.0)) return;
      const double tol = 1e-12 * c;
      double sum_inv_d = 0.0;
      for (int i = b; i < e; ++i) {
        for (int j = 0; j < n; ++j) {
          if (j == i) continue;
          const double expected = (j >= b && j < e) ? c * v(i) * v(j) : 0.0;
          if (!(std::abs(q(i, j) - expected) <= tol)) return;
        }
        const double d = q(i, i) - c * v(i) * v(i);
        if (!(d > 0.0)) return;
        inv_d(i) = 1.0 / d;
        sum_inv_d += v(i) * v(i) * inv_d(i);
      }
      k.push_back(c > 0.0 ? 1.0 / (1.0 / c + sum_inv_d) : 0.0);
    }
    valid = true;
  }

  // r^T Q^-1 r of one residual vector.
  double Cost(const double* r) const {
    double total = 0.0;
    for (std::size_t g = 0; g < begin.size(); ++g) {
      double s1 = 0.0, s2 = 0.0;
      for (int i = begin[g]; i < end[g]; ++i) {
        const double t = r[i] * inv_d(i);
        s1 += t * r[i];
        s2 += v(i) * t;
      }
      total += s1 - k[g] * s2 * s2;
    }
    return total;
  }
};

// Min ||y - A b||^2 over |b| = L by Gauss-Newton in the tangent plane, with
// the integers rounded at the start point and re-rounded after convergence.
struct Polisher {
  const WrappedPhaseCost& cost;
  Eigen::Matrix<double, Eigen::Dynamic, 3> a;  // W H
  Eigen::Matrix3d ata;
  double length_m;

  Polisher(const WrappedPhaseCost& c, double length)
      : cost(c), a(c.whitening().triangularView<Eigen::Lower>() * c.h()), length_m(length) {
    ata = a.transpose() * a;
  }

  Eigen::Vector3d Run(const Eigen::Vector3d& u_start) const {
    Eigen::Vector3d u = u_start.normalized();
    Eigen::VectorXd n = cost.NearestIntegers(length_m * u);
    for (int round = 0; round < 3; ++round) {
      const Eigen::VectorXd y = cost.whitening().triangularView<Eigen::Lower>() * (cost.dd() - n);
      const Eigen::Vector3d aty = a.transpose() * y;
      for (int it = 0; it < 8; ++it) {
        // Tangent basis at u.
        const Eigen::Vector3d any =
            std::abs(u.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
        const Eigen::Vector3d t1 = u.cross(any).normalized();
        const Eigen::Vector3d t2 = u.cross(t1);
        Eigen::Matrix<double, 3, 2> t;
        t << t1, t2;
        const Eigen::Vector3d g = aty - ata * (length_m * u);  // A^T r
        const Eigen::Matrix2d jtj = length_m * length_m * t.transpose() * ata * t;
        const Eigen::Vector2d step = jtj.ldlt().solve(length_m * t.transpose() * g);
        u = (u + t * step).normalized();
        if (step.norm() < 1e-12) break;
      }
      const Eigen::VectorXd n_new = cost.NearestIntegers(length_m * u);
      if (n_new == n) break;
      n = n_new;
    }
    return length_m * u;
  }
};

// Polishes the best lattice minima (by lattice cost, `minima` sorted), then
// keeps distinct ones by polished cost as the seeds.
void PolishAndPick(const WrappedPhaseCost& cost, double length_m,
                   const GridSearch::Options& options, double spacing,
                   const Eigen::Matrix<double, 3, Eigen::Dynamic>& dirs,
                   const std::vector<double>& costs, const std::vector<long long>& minima,
                   GridSearch::Result* result) {
  struct Candidate {
    Eigen::Vector3d u;
    double cost;
  };
  std::vector<Candidate> candidates;
  const Polisher polisher(cost, length_m);
  const std::size_t num_polish =
      std::min<std::size_t>(minima.size(), static_cast<std::size_t>(options.polish_candidates));
  for (std::size_t c = 0; c < minima.size(); ++c) {
    Eigen::Vector3d u = dirs.col(minima[c]);
    double c_cost = costs[minima[c]];
    if (c < num_polish) {
      const Eigen::Vector3d b = polisher.Run(u);
      const double polished = cost(b);
      if (polished <= c_cost) {
        u = b.normalized();
        c_cost = polished;
      }
    } else if (candidates.size() >= static_cast<std::size_t>(options.max_seeds) &&
               c >= num_polish) {
      break;
    }
    candidates.push_back({u, c_cost});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  const double min_sep = options.min_separation_spacings * spacing;
  std::vector<Eigen::Vector3d> kept;
  for (const Candidate& c : candidates) {
    bool distinct = true;
    for (const auto& k : kept)
      if ((k - c.u).norm() <= min_sep) distinct = false;
    if (!distinct) continue;
    kept.push_back(c.u);
    SearchSeed seed;
    seed.azimuth_rad = std::atan2(c.u.x(), c.u.y());
    if (seed.azimuth_rad < 0) seed.azimuth_rad += 2.0 * io::kPi;
    seed.elevation_rad = std::asin(std::clamp(c.u.z(), -1.0, 1.0));
    seed.cost = c.cost;
    result->seeds.push_back(seed);
    if (static_cast<int>(result->seeds.size()) >= options.max_seeds) break;
  }
}

// Fibonacci index offsets that can hold a neighbour within sqrt(neighbour_chord2)
// of a lattice point in the band [z_min, z_max] (see Run).
std::vector<long long> NeighbourOffsets(long long total, double spacing, double z_min, double z_max,
                                        double neighbour_chord2) {
  const double max_dz = 1.5 * spacing;
  const double rho_min = std::sqrt(std::max(0.0, 1.0 - std::max(z_min * z_min, z_max * z_max)));
  std::vector<long long> fib;
  for (long long a = 1, b = 2; a < total; std::swap(a, b), b += a) {
    const double dz = 2.0 * static_cast<double>(a) / static_cast<double>(total);
    if (dz > max_dz) break;
    const double daz = std::fmod(static_cast<double>(a) * kGoldenAngle_rad, 2.0 * io::kPi);
    const double bound = dz * dz + 2.0 * rho_min * rho_min * (1.0 - std::cos(daz));
    // The margin covers rounding in the lattice's directions (~1e-14).
    if (bound * (1.0 - 1e-9) - 1e-12 > neighbour_chord2) continue;
    fib.push_back(a);
  }
  return fib;
}

}  // namespace

bool GridSearch::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (max_seeds < 1) return fail("max_seeds must be >= 1");
  if (!(pitch_min_deg >= -90.0 && pitch_max_deg <= 90.0 && pitch_min_deg < pitch_max_deg))
    return fail("need -90 <= pitch_min_deg < pitch_max_deg <= 90");
  if (!(spacing_factor > 0.0 && spacing_factor <= 1.0)) return fail("spacing_factor in (0, 1]");
  if (max_points < 16) return fail("max_points must be >= 16");
  if (!(min_separation_spacings >= 0.0)) return fail("min_separation_spacings must be >= 0");
  if (polish_candidates < 0) return fail("polish_candidates must be >= 0");
  if (!(code_region_sigmas >= 0.0 && code_region_sigmas <= 1e3))
    return fail("code_region_sigmas in [0, 1000]");
  if (!(code_region_min_length_m >= 0.0)) return fail("code_region_min_length_m must be >= 0");
  return true;
}

double GridSearch::CostPeriod_rad(const DdSystem& system, double length_m) {
  double h_max = 0.0;
  for (const auto& r : system.rows) h_max = std::max(h_max, r.h_enu_cpm.norm());
  if (h_max <= 0.0 || length_m <= 0.0) return 0.0;
  return 1.0 / (h_max * length_m);
}

void GridSearch::LatticePoint(long long i, long long total_points, double* azimuth_rad,
                              double* elevation_rad) {
  const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(total_points);
  *elevation_rad = std::asin(std::clamp(z, -1.0, 1.0));
  // i * golden angle mod 2 pi, reduced in integer steps to keep precision.
  double az = std::fmod(static_cast<double>(i) * kGoldenAngle_rad, 2.0 * io::kPi);
  if (az < 0) az += 2.0 * io::kPi;
  *azimuth_rad = az;
}

namespace {

// Directions of lattice points [i0, i0 + m) into out (3 x m, column major).
// Azimuth i * golden angle: exact at i0, then turned by the golden angle per
// point (a rotation recurrence; 256 steps add ~1e-14 rad, against
// sin/cos/fmod per point).
void BlockDirections(long long i0, int m, long long total, double* out) {
  const double az0 = std::fmod(static_cast<double>(i0) * kGoldenAngle_rad, 2.0 * io::kPi);
  double sin_az = std::sin(az0), cos_az = std::cos(az0);
  for (int j = 0; j < m; ++j) {
    const long long i = i0 + j;
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(total);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    double* d = out + 3 * j;
    d[0] = rho * sin_az;
    d[1] = rho * cos_az;
    d[2] = z;
    const double s = sin_az * kCosGolden + cos_az * kSinGolden;
    cos_az = cos_az * kCosGolden - sin_az * kSinGolden;
    sin_az = s;
  }
}

constexpr long long kBlock = 256;

// The wrapped cost of blocks of directions: H B and W R as matrix products
// (without the grouped covariance the n x n triangular whitening dominates).
struct CostKernel {
  const GroupedCovariance& grouped;
  const Eigen::MatrixXd& w;
  Eigen::Matrix<double, Eigen::Dynamic, 3> h_l;
  Eigen::VectorXd dd;

  struct Scratch {
    Eigen::MatrixXd r, wr;
    Scratch(int n, bool grouped) : r(n, kBlock), wr(grouped ? 0 : n, kBlock) {}
  };

  // Costs of the m <= kBlock directions at dirs (3 x m) into costs.
  void Evaluate(const double* dirs, int m, double* costs, Scratch* s) const {
    const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> u(dirs, 3, m);
    auto rb = s->r.leftCols(m);
    rb.noalias() = -h_l * u;
    rb.colwise() += dd;
    rb.array() -= (rb.array() + kRoundMagic) - kRoundMagic;
    if (grouped.valid) {
      for (int j = 0; j < m; ++j) costs[j] = grouped.Cost(rb.col(j).data());
    } else {
      auto wrb = s->wr.leftCols(m);
      wrb.noalias() = w.triangularView<Eigen::Lower>() * rb;
      for (int j = 0; j < m; ++j) costs[j] = wrb.col(j).squaredNorm();
    }
  }
};

// Threads only pay off on big lattices: below this a thread team's start-up
// and, on a loaded machine, its spin-waiting cost more than the work.
constexpr long long kMinParallelPoints = 16384;

// Local minima of costs over lattice points [0, count) of one index range.
// Neighbours in a Fibonacci lattice sit at Fibonacci index offsets (its
// parastichies), so only those offsets need checking; a neighbour is one
// within 1.5 spacings. Points with an infinite cost (outside the code region)
// are never minima. Returns the minima sorted by cost.
std::vector<long long> LocalMinima(const std::vector<double>& costs,
                                   const Eigen::Matrix<double, 3, Eigen::Dynamic>& dirs,
                                   long long count, long long total, double spacing, double z_min,
                                   double z_max, bool parallel, std::vector<char>* is_min) {
  // Offset f moves z by 2 f / total and the azimuth by f * golden angle, so
  // the chord^2 between points f apart is at least dz^2 + 2 rho_min^2
  // (1 - cos daz) with rho_min the band's smallest cos(pitch): offsets whose
  // bound exceeds the neighbour distance are never neighbours and are not
  // tried (most of them: typically 3-4 of ~13 remain).
  const double neighbour_chord2 = std::pow(1.5 * spacing, 2);
  const std::vector<long long> fib =
      NeighbourOffsets(total, spacing, z_min, z_max, neighbour_chord2);
  if (static_cast<long long>(is_min->size()) < count) is_min->resize(count);
  char* flags = is_min->data();
#pragma omp parallel for schedule(static) if (parallel)
  for (long long k = 0; k < count; ++k) {
    bool minimum = std::isfinite(costs[k]);
    for (long long f : fib) {
      if (!minimum) break;
      for (long long j : {k - f, k + f}) {
        if (j < 0 || j >= count) continue;
        if (costs[j] >= costs[k]) continue;
        if ((dirs.col(j) - dirs.col(k)).squaredNorm() <= neighbour_chord2) {
          minimum = false;
          break;
        }
      }
    }
    flags[k] = minimum;
  }
  std::vector<long long> minima;
  for (long long k = 0; k < count; ++k)
    if (flags[k]) minima.push_back(k);
  std::sort(minima.begin(), minima.end(),
            [&](long long a, long long b) { return costs[a] < costs[b]; });
  return minima;
}

// The part of the sphere the DD code allows: directions u with
// (L u - b_code)^T info (L u - b_code) <= 1, info the code information
// matrix over (k^2 max(1, variance factor)); and the z range that holds it.
struct CodeRegion {
  bool valid = false;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  double z_lo = -1.0, z_hi = 1.0;

  CodeRegion(const DdSystem& system, double length_m, double sigmas) {
    if (!(sigmas > 0.0)) return;
    const CodeBaseline::Result code = CodeBaseline::Compute(system);
    // Four rows at least: the variance factor needs a degree of freedom.
    if (!code.ok || code.num_rows < 4 || !code.b_enu_m.allFinite()) return;
    const double factor = std::max(1.0, code.ssr / (code.num_rows - 3));
    const double scale = sigmas * sigmas * factor;
    b = code.b_enu_m;
    info = code.information_per_m2 / scale;
    const double half_z = std::sqrt(code.covariance_m2(2, 2) * scale);
    z_lo = (b.z() - half_z) / length_m;
    z_hi = (b.z() + half_z) / length_m;
    valid = std::isfinite(half_z) && z_lo <= 1.0 && z_hi >= -1.0;
  }
  bool Contains(const double* u, double length_m) const {
    const Eigen::Vector3d d = length_m * Eigen::Map<const Eigen::Vector3d>(u) - b;
    return d.dot(info * d) <= 1.0;
  }
};

}  // namespace

GridSearch::Result GridSearch::Run(const DdSystem& system, double length_m,
                                   const Options& options) {
  Result result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.message = "invalid options: " + error;
    return result;
  }
  if (system.NumRows() < 1 || !(length_m > 0.0)) {
    result.message = "no DD rows or baseline length <= 0";
    return result;
  }
  const WrappedPhaseCost cost(system);
  const int n = cost.NumRows();
  result.period_rad = CostPeriod_rad(system, length_m);

  // Lattice size: area per point = spacing^2, whole sphere 4 pi.
  double z_min = std::sin(options.pitch_min_deg * io::kDegToRad);
  double z_max = std::sin(options.pitch_max_deg * io::kDegToRad);
  double spacing = options.spacing_factor * result.period_rad;
  long long total = static_cast<long long>(std::ceil(4.0 * io::kPi / (spacing * spacing)));
  const double band_fraction = (z_max - z_min) / 2.0;
  if (band_fraction * total > options.max_points) {
    total = static_cast<long long>(options.max_points / band_fraction);
  }
  total = std::max(total, 16LL);
  spacing = std::sqrt(4.0 * io::kPi / total);
  result.spacing_rad = spacing;
  long long first = 0, last = -1;
  BandIndices(z_min, z_max, total, &first, &last);
  long long count = last - first + 1;
  if (count <= 0) {
    result.message = "pitch band holds no lattice point";
    return result;
  }
  result.num_points = static_cast<int>(count);
  result.num_band_points = static_cast<int>(count);

  // Lattices up to kReusedPoints reuse this thread's buffers: allocating and
  // first touching fresh pages cost about a third of a 2 m search.
  constexpr long long kReusedPoints = 1 << 17;
  thread_local std::vector<double> reused_costs;
  thread_local Eigen::Matrix<double, 3, Eigen::Dynamic> reused_dirs;
  thread_local std::vector<char> reused_is_min;
  std::vector<double> local_costs;
  Eigen::Matrix<double, 3, Eigen::Dynamic> local_dirs;
  std::vector<char> local_is_min;
  const bool reuse = count <= kReusedPoints;
  std::vector<double>& costs = reuse ? reused_costs : local_costs;
  Eigen::Matrix<double, 3, Eigen::Dynamic>& dirs = reuse ? reused_dirs : local_dirs;
  std::vector<char>& is_min = reuse ? reused_is_min : local_is_min;

  const GroupedCovariance grouped(system);
  const CostKernel kernel{grouped, cost.whitening(), cost.h() * length_m, cost.dd()};
  bool parallel = options.parallel && count >= kMinParallelPoints;

  // Long baselines: the z range of the code region, its points' directions,
  // and the costs of the points inside only (outside: +inf, never a minimum).
  const CodeRegion region(
      system, length_m,
      length_m >= options.code_region_min_length_m ? options.code_region_sigmas : 0.0);
  if (region.valid) {
    long long r_first = 0, r_last = -1;
    const double r_z_min = std::max(z_min, region.z_lo), r_z_max = std::min(z_max, region.z_hi);
    BandIndices(r_z_min, r_z_max, total, &r_first, &r_last);
    const long long r_count = std::max(0LL, r_last - r_first + 1);
    if (dirs.cols() < r_count) dirs.resize(3, r_count);
    for (long long i0 = r_first; i0 <= r_last; i0 += kBlock)
      BlockDirections(i0, static_cast<int>(std::min(kBlock, r_last + 1 - i0)), total,
                      dirs.col(i0 - r_first).data());
    std::vector<long long> inside;
    for (long long k = 0; k < r_count; ++k)
      if (region.Contains(dirs.col(k).data(), length_m)) inside.push_back(k);
    // Worth it only when it leaves out most of the band; else the plain path.
    if (2 * static_cast<long long>(inside.size()) < count) {
      result.code_region_used = true;
      first = r_first;
      count = r_count;
      z_min = r_z_min;
      z_max = r_z_max;
      result.num_points = static_cast<int>(inside.size());
      const long long num_in = static_cast<long long>(inside.size());
      Eigen::Matrix<double, 3, Eigen::Dynamic> in_dirs(3, num_in);
      for (long long a = 0; a < num_in; ++a) in_dirs.col(a) = dirs.col(inside[a]);
      std::vector<double> in_costs(num_in);
      parallel = options.parallel && num_in >= kMinParallelPoints;
      const long long num_blocks = (num_in + kBlock - 1) / kBlock;
#pragma omp parallel if (parallel)
      {
        CostKernel::Scratch scratch(n, grouped.valid);
#pragma omp for schedule(static)
        for (long long blk = 0; blk < num_blocks; ++blk) {
          const long long a0 = blk * kBlock;
          kernel.Evaluate(in_dirs.col(a0).data(), static_cast<int>(std::min(kBlock, num_in - a0)),
                          in_costs.data() + a0, &scratch);
        }
      }
      costs.assign(std::max<long long>(count, static_cast<long long>(costs.size())),
                   std::numeric_limits<double>::infinity());
      for (long long a = 0; a < num_in; ++a) costs[inside[a]] = in_costs[a];
    }
  }

  if (!result.code_region_used) {
    if (static_cast<long long>(costs.size()) < count) costs.resize(count);
    if (dirs.cols() < count) dirs.resize(3, count);
    const long long num_blocks = (count + kBlock - 1) / kBlock;
#pragma omp parallel if (parallel)
    {
      CostKernel::Scratch scratch(n, grouped.valid);
#pragma omp for schedule(static)
      for (long long blk = 0; blk < num_blocks; ++blk) {
        const long long i0 = first + blk * kBlock;
        const int m = static_cast<int>(std::min(kBlock, last + 1 - i0));
        double* d = dirs.col(i0 - first).data();
        BlockDirections(i0, m, total, d);
        kernel.Evaluate(d, m, costs.data() + (i0 - first), &scratch);
      }
    }
  }

  const std::vector<long long> minima =
      LocalMinima(costs, dirs, count, total, spacing, z_min, z_max, parallel, &is_min);
  result.num_local_minima = static_cast<int>(minima.size());
  PolishAndPick(cost, length_m, options, spacing, dirs, costs, minima, &result);
  if (result.seeds.empty()) result.message = "no local minimum in the pitch band";
  return result;
}

}  // namespace dualheading::solver
