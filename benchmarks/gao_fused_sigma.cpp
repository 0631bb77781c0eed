// Monte-Carlo of the fused heading's accuracy and the honesty of its sigma
// (issue 15) on the paper's simulated loop (nav::FusedHeadingExperiment:
// Table I gyro stamped at the end of each 5 ms interval, 50 Hz wheel ticks),
// for the smoother (one batch) and the two causal estimators - the live
// chain's nav::OnlineHeadingFilter and the smoother's window at lag 0
// advancing one step:
//   - dead reckoning after a standstill alignment: nine standstill fixes
//     sharing one 0.4 deg error; 2-sigma coverage while driving and the
//     position error at the farthest point against eq. 3;
//   - fixes throughout (1 Hz, 0.1 deg: Gauss-Markov 0.05 deg / 10 s plus
//     white) with a 60 s outage: heading RMSE against the per-fix sigma,
//     2-sigma coverage with fixes and inside the outage, and the outage's
//     growth against the gyro-only prediction.
// Those are told the simulated model. Also, not judged: the filter and the
// smoother with their default options (white fixes while moving, one error
// per standstill) and the smoother with every fix taken as independent, to
// show what the model changes. Prints a Markdown report.
//
//   gao_fused_sigma [--runs-dr N] [--runs-fix N] [--seed S] [--no-causal | --causal-only]
//                   [--no-lag0] [--white-fixes] [--causal-window-steps W]
// --no-lag0 leaves the smoother's lag-0 row out (~2.6 s of CPU per run).
// --white-fixes: the fixes throughout are white (0.1 deg, no Gauss-Markov
// part), the case of the issue's own numbers.
// Exit code 0 if every criterion holds for every judged estimator, 1 if not,
// 2 on bad usage.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "dualheading/nav/experiment/fused_heading_experiment.h"

namespace {

using dualheading::nav::FusedHeadingExperiment;
using dualheading::nav::FusedHeadingRun;
using dualheading::nav::GaoSmootherOptions;

// One row's estimator: the smoother (batch or lag 0) or the online filter.
struct Estimator {
  GaoSmootherOptions smoother;
  bool filter = false;
  FusedHeadingRun Run(const FusedHeadingExperiment& ex, unsigned long long seed, double e0) const {
    return filter ? ex.Run(seed, e0, ex.FilterOptions(smoother)) : ex.Run(seed, e0, smoother);
  }
};

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Pooled over runs: 2-sigma coverage and RMS error of the states `pick` selects.
struct Region {
  long covered = 0, n = 0;
  std::vector<double> errors;
  void Add(double err, double sigma) {
    covered += std::abs(err) <= 2.0 * sigma ? 1 : 0;
    ++n;
    errors.push_back(err);
  }
  double Coverage() const { return n > 0 ? static_cast<double>(covered) / n : 0.0; }
};

struct DrFigures {
  Region drive;
  std::vector<double> far_m;
  double seconds = 0.0;
  int failed = 0;
};

struct FixFigures {
  Region with_fixes, outage;
  std::vector<double> growth_deg;
  double seconds = 0.0;
  int failed = 0;
};

DrFigures RunDeadReckoning(const FusedHeadingExperiment& ex, int runs, unsigned long long seed,
                           Estimator est) {
  DrFigures f;
  // Stratified start errors: the RMS of the dominant eq. 1 term does not
  // scatter with the draw (see benchmarks/gao_monte_carlo.cpp).
  const std::vector<double> e0 = ex.paper().HeadingErrors(runs, /*stratified=*/true, seed);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) {
    const FusedHeadingRun r = est.Run(ex, seed * 1000003ULL + static_cast<unsigned long long>(i),
                                      e0[static_cast<std::size_t>(i)]);
    if (!r.ok) {
      std::fprintf(stderr, "dead-reckoning run %d: %s\n", i, r.message.c_str());
      ++f.failed;
      continue;
    }
    for (std::size_t k = 0; k < r.time_s.size(); ++k)
      if (r.time_s[k] >= ex.scenario().standstill_fixes_end_s + 0.5)
        f.drive.Add(r.error_deg[k], r.sigma_deg[k]);
    f.far_m.push_back(r.far_error_m);
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

FixFigures RunFixesThroughout(const FusedHeadingExperiment& ex, int runs, unsigned long long seed,
                              Estimator est) {
  FixFigures f;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) {
    const double e0 = ex.scenario().fix_error.gm_sigma_deg * n01(rng);
    const FusedHeadingRun r =
        est.Run(ex, seed * 2000003ULL + static_cast<unsigned long long>(i), e0);
    if (!r.ok) {
      std::fprintf(stderr, "fixes-throughout run %d: %s\n", i, r.message.c_str());
      ++f.failed;
      continue;
    }
    for (std::size_t k = 0; k < r.time_s.size(); ++k)
      (ex.InOutage(r.time_s[k]) ? f.outage : f.with_fixes).Add(r.error_deg[k], r.sigma_deg[k]);
    f.growth_deg.push_back(std::abs(r.error_outage_end_deg - r.error_outage_begin_deg));
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

bool InCoverageBand(double c) { return c >= 0.90 && c <= 0.98; }

}  // namespace

int main(int argc, char** argv) {
  int runs_dr = 100, runs_fix = 50, window = 30;
  unsigned long long seed = 1;
  bool with_causal = true, causal_only = false, with_lag0 = true, white_fixes = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs-dr" && i + 1 < argc) {
      runs_dr = std::atoi(argv[++i]);
    } else if (a == "--runs-fix" && i + 1 < argc) {
      runs_fix = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--no-causal") {
      with_causal = false;
    } else if (a == "--causal-only") {
      causal_only = true;
    } else if (a == "--no-lag0") {
      with_lag0 = false;
    } else if (a == "--white-fixes") {
      white_fixes = true;
    } else if (a == "--causal-window-steps" && i + 1 < argc) {
      window = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: gao_fused_sigma [--runs-dr N] [--runs-fix N] [--seed S] [--no-causal | "
                   "--causal-only] [--no-lag0] [--white-fixes] [--causal-window-steps W]\n");
      return 2;
    }
  }
  if (causal_only && !with_causal) {
    std::fprintf(stderr, "--no-causal and --causal-only exclude each other\n");
    return 2;
  }
  if (runs_dr < 2 || runs_fix < 2 || window < 2 || window > 100000) {
    std::fprintf(stderr,
                 "--runs-dr and --runs-fix must be >= 2, --causal-window-steps in [2, 1e5]\n");
    return 2;
  }
  const FusedHeadingExperiment dr(dualheading::nav::StandstillAlignmentScenario());
  dualheading::nav::FusedHeadingScenario throughout;
  if (white_fixes) throughout.fix_error = {0.0, 10.0, 0.1};
  const FusedHeadingExperiment fx{throughout};
  if (!dr.ok() || !fx.ok()) {
    std::fprintf(stderr, "trajectory: %s\n", dr.paper().trajectory().message().c_str());
    return 1;
  }
  const auto& fe = fx.scenario().fix_error;
  const double fix_sigma = fe.TotalSigmaDeg();
  const double outage_s = fx.scenario().outage_duration_s;
  const double pred = dr.GyroOnlyGrowthSigmaDeg(outage_s);
  const double eq3 = dr.paper().FarBudget().sigma_pos_m;

  std::printf(
      "## Fused heading sigma: %d dead-reckoning runs, %d runs with fixes, seed %llu, causal "
      "window %d steps\n\n",
      runs_dr, runs_fix, seed, window);
  std::printf(
      "Dead reckoning: standstill fixes at 1 Hz for t < %.1f s with a Gauss-Markov error "
      "(%.2f deg, tau %.0f s, stratified start) plus %.2f deg white, then none. Fixes "
      "throughout: 1 Hz, Gauss-Markov %.3f deg / tau %.0f s plus %.4f deg white (%.3f deg "
      "per fix), outage [%.0f, %.0f) s. Judged estimators are told the simulated model. Gyro-only "
      "growth over %.0f s: sqrt(N^2 T + (B T)^2) = %.4f deg (1 sigma); eq. 3 at the farthest "
      "point %.2f m.\n\n",
      dr.scenario().standstill_fixes_end_s, dr.scenario().fix_error.gm_sigma_deg,
      dr.scenario().fix_error.gm_time_s, dr.scenario().fix_error.white_sigma_deg, fe.gm_sigma_deg,
      fe.gm_time_s, fe.white_sigma_deg, fix_sigma, fx.scenario().outage_begin_s,
      fx.scenario().outage_begin_s + outage_s, outage_s, pred, eq3);
  std::printf(
      "| estimator | DR 2σ coverage | far point RMS / eq. 3 | RMSE with fixes [deg] | RMSE / "
      "fix σ | 2σ coverage with fixes | 2σ coverage in outage | outage growth median / "
      "(0.674 × gyro-only σ) | time per run [s] |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  bool pass = true;
  struct Config {
    const char* name;
    bool causal, filter, model, share, judged;
  };
  std::vector<Config> configs;
  if (!causal_only) configs.push_back({"smoother (batch)", false, false, true, true, true});
  if (with_causal) configs.push_back({"causal filter (live chain)", true, true, true, true, true});
  if (with_causal && with_lag0)
    configs.push_back({"causal smoother (lag 0)", true, false, true, true, true});
  if (with_causal)
    configs.push_back({"causal filter, default options", true, true, false, true, false});
  if (!causal_only) {
    configs.push_back({"smoother, default options", false, false, false, true, false});
    configs.push_back({"smoother, every fix independent", false, false, false, false, false});
  }
  for (const Config& c : configs) {
    // Each scenario's estimator is told its own fix error model (or not).
    Estimator e_dr{dr.EstimatorOptions(c.causal && !c.filter, c.model, window), c.filter};
    Estimator e_fx{fx.EstimatorOptions(c.causal && !c.filter, c.model, window), c.filter};
    e_dr.smoother.standstill_fixes_share_error = e_fx.smoother.standstill_fixes_share_error =
        c.share;
    const DrFigures d = RunDeadReckoning(dr, runs_dr, seed, e_dr);
    const FixFigures f = RunFixesThroughout(fx, runs_fix, seed, e_fx);
    const double far_ratio = Rms(d.far_m) / eq3;
    const double rmse = Rms(f.with_fixes.errors);
    const double growth = Median(f.growth_deg) / (0.6745 * pred);
    const double per_run = (d.seconds + f.seconds) / (runs_dr + runs_fix);
    std::printf("| %s | %.3f | %.3f | %.4f | %.3f | %.3f | %.3f | %.2f | %.2f |\n", c.name,
                d.drive.Coverage(), far_ratio, rmse, rmse / fix_sigma, f.with_fixes.Coverage(),
                f.outage.Coverage(), growth, per_run);
    if (!c.judged) continue;
    const bool ok = d.failed == 0 && f.failed == 0 && InCoverageBand(d.drive.Coverage()) &&
                    std::abs(far_ratio - 1.0) <= 0.2 && rmse <= 0.3 * fix_sigma &&
                    InCoverageBand(f.with_fixes.Coverage()) &&
                    InCoverageBand(f.outage.Coverage()) && growth <= 2.0;
    pass = pass && ok;
  }
  std::printf(
      "\nCriteria (judged rows): 2σ coverage in [0.90, 0.98] in each region, far point within "
      "20 %% of eq. 3, RMSE <= 0.3 × fix σ, outage growth <= 2: %s\n",
      pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
