// Fusion proofs for GaoSmoother on the simulated paper loop
// (solver::VehicleTrajectory, solver::SimulateImu with Table I gyro noise and a
// Gauss-Markov bias, solver::SimulateWheels) with 1 Hz dual-GNSS heading fixes
// whose sigma is the solver's single-epoch Cramer-Rao bound
// (solver::CramerRao on the DD system of a fixed 8-satellite GPS L1 sky for
// the true 1 m baseline; a fixed solution's heading error sits at that bound,
// so each fix is truth + CRB * N(0, 1)). A 60 s outage in the middle.
//
// (a) with fixes, the fused heading RMSE is below the CRB;
// (b) through the outage the heading error stays within the eq. 2-style
//     prediction. Eq. 2 is v times the time integral of the heading error:
//     v * int_0^t N sqrt(tau) dtau = v 2 N t^1.5 / 3 and v * int_0^t B tau dtau
//     = v B t^2 / 2, so the heading sigma it integrates is
//       sigma_psi(tau) = sqrt(sigma_0^2 + N^2 tau + (B tau)^2),
//     tau the time since the last fix, sigma_0 the smoother's sigma at the
//     outage start, N and B from nav::ErrorBudget (B = BIS / 0.664);
// (c) the smoother's sigma is consistent: 90-99 % of the steps within 2 sigma,
//     pooled over seeds (errors along one run are strongly correlated).
// (a) and (b) are also checked once on the whole chain: GnssSimulator epochs
// through solver::HeadingPipeline, its fixes and sigmas into the smoother.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "dualheading/io/angles.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/nav/fusion/error_budget.h"
#include "dualheading/nav/fusion/gao_smoother.h"
#include "dualheading/solver/dd/cramer_rao.h"
#include "dualheading/solver/heading/heading_pipeline.h"
#include "dualheading/solver/sim/dd_simulation.h"
#include "dualheading/solver/sim/gnss_simulator.h"
#include "dualheading/solver/sim/trajectory.h"
#include "test_paths.h"

namespace dualheading::nav {
namespace {

constexpr double kGapBegin = 110.0, kGapEnd = 170.0;  // scenario seconds, driving
constexpr double kBaseline = 1.0;

struct FusionRun {
  solver::VehicleTrajectory traj;
  std::vector<io::ImuSample> imu;
  std::vector<io::WheelSample> wheels;
  std::vector<HeadingMeasurement> fixes;
  double crb_rms_deg = 0.0, fix_rmse_deg = 0.0;

  explicit FusionRun(unsigned seed) : traj(Vehicle(), 30.0) {
    const double dur = traj.duration_s();
    imu = solver::SimulateImu(traj, io::ScenarioImu{}, 0.0, dur, 48.0, seed);
    wheels = solver::SimulateWheels(traj, io::ScenarioWheels{}, 0.0, dur);
    std::mt19937 sky_rng(99);  // one sky for every run
    const auto sky = solver::DdSimulator::RandomSky(8, 15.0, sky_rng);
    solver::DdSimulator::Options dd;
    dd.add_noise = false;  // only the geometry and covariance are used
    std::mt19937 rng(seed * 31u + 7u);
    std::normal_distribution<double> n01(0.0, 1.0);
    double s_crb = 0.0, s_fix = 0.0;
    int n = 0;
    for (double t = 1.0; t < dur; t += 1.0) {
      if (t >= kGapBegin && t < kGapEnd) continue;
      const double psi = traj.StateAt(t).heading_deg;
      const Eigen::Vector3d b = solver::DdSimulator::Baseline(kBaseline, psi, 0.0);
      const auto sim = solver::DdSimulator::Simulate(sky, b, dd, rng);
      const auto crb = solver::CramerRao::Compute(sim.system, b);
      if (!crb.valid) continue;
      HeadingMeasurement h;
      h.time_s = t;
      const double err = crb.sigma_heading_deg * n01(rng);
      h.heading_deg = io::Wrap360_deg(psi + err);
      h.sigma_deg = crb.sigma_heading_deg;
      h.status = HeadingMeasurement::Status::kFixed;
      fixes.push_back(h);
      s_crb += crb.sigma_heading_deg * crb.sigma_heading_deg;
      s_fix += err * err;
      ++n;
    }
    crb_rms_deg = std::sqrt(s_crb / n);
    fix_rmse_deg = std::sqrt(s_fix / n);
  }
  static io::ScenarioVehicle Vehicle() {
    io::ScenarioVehicle v;
    v.start_wait_s = 10.0;
    return v;
  }
};

GaoSmoother::Options SmootherOptions(bool batch) {
  GaoSmoother::Options o;  // Table I z gyro: N 1.54 mdps/rtHz, BIS 0.46 dph
  o.batch = batch;
  return o;
}

struct Pooled {
  int within_2sigma = 0, steps = 0;
  int gap_within_pred = 0, gap_steps = 0;
  double max_gap_ratio = 0.0;
};

void Evaluate(const FusionRun& run, const GaoSmoother::Result& r, double* rmse_deg, Pooled* pool,
              unsigned seed) {
  const ErrorBudget eb = ErrorBudget::Compute(ErrorBudgetInput{});
  const double n_dps_rts = ErrorBudgetInput{}.gyro.arw_mdps_rthz * 1e-3;
  const double b_dps = eb.bias_instability_dph / 3600.0;
  double sigma0 = 0.0;
  for (const auto& s : r.states)
    if (s.time_s <= kGapBegin - 1.0) sigma0 = s.sigma_heading_deg;  // last fix at gap - 1 s
  double s2 = 0.0, worst_gap = 0.0;
  int n = 0;
  for (const auto& s : r.states) {
    const double err = io::AngleDiff_deg(s.heading_deg, run.traj.StateAt(s.time_s).heading_deg);
    ++pool->steps;
    if (std::abs(err) <= 2.0 * s.sigma_heading_deg) ++pool->within_2sigma;
    if (s.time_s > kGapBegin - 1.0 && s.time_s < kGapEnd) {
      const double tau = s.time_s - (kGapBegin - 1.0);
      const double pred =
          std::sqrt(sigma0 * sigma0 + n_dps_rts * n_dps_rts * tau + std::pow(b_dps * tau, 2));
      worst_gap = std::max(worst_gap, std::abs(err) / pred);
      ++pool->gap_steps;
      if (std::abs(err) <= 2.0 * pred) ++pool->gap_within_pred;
    } else if (s.time_s >= 1.0) {
      s2 += err * err;
      ++n;
    }
  }
  *rmse_deg = std::sqrt(s2 / n);
  pool->max_gap_ratio = std::max(pool->max_gap_ratio, worst_gap);
  std::printf(
      "seed %u: fused RMSE %.4f deg with fixes (CRB RMS %.4f, raw fixes %.4f), "
      "sigma_0 %.4f deg, worst gap |err| / prediction %.2f\n",
      seed, *rmse_deg, run.crb_rms_deg, run.fix_rmse_deg, sigma0, worst_gap);
}

class GaoFusion : public ::testing::TestWithParam<bool> {};

TEST_P(GaoFusion, BelowCrbBoundedThroughOutageAndConsistent) {
  const bool batch = GetParam();
  Pooled pool;
  const unsigned seeds = 6;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const FusionRun run(seed);
    ASSERT_TRUE(run.traj.ok());
    const auto r = GaoSmoother(SmootherOptions(batch)).Run(run.imu, run.wheels, run.fixes);
    ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
    ASSERT_TRUE(r.summary.covariance_ok);
    double rmse = 0.0;
    Evaluate(run, r, &rmse, &pool, seed);
    // (a) below the single-epoch bound, per seed.
    EXPECT_LT(rmse, run.crb_rms_deg) << "seed " << seed;
  }
  const double within = static_cast<double>(pool.within_2sigma) / pool.steps;
  const double gap_within = static_cast<double>(pool.gap_within_pred) / pool.gap_steps;
  std::printf(
      "%s: %.1f%% of steps within 2 sigma; outage: %.1f%% within 2x prediction, worst "
      "%.2f x prediction\n",
      batch ? "batch" : "window", 100.0 * within, 100.0 * gap_within, pool.max_gap_ratio);
  // (b) through the outage.
  EXPECT_LE(pool.max_gap_ratio, 3.0);
  EXPECT_GE(gap_within, 0.9);
  // (c) sigma consistency.
  EXPECT_GE(within, 0.90);
  EXPECT_LE(within, 0.99);
}
INSTANTIATE_TEST_SUITE_P(BatchAndWindow, GaoFusion, ::testing::Bool());

// (a) and (b) on the whole chain: solver::GnssSimulator (multi-GNSS, 1 m
// baseline, the city loop, with its IMU and wheel logs, both receivers out for
// 60 s) -> solver::HeadingPipeline (continuous mode) -> GaoSmoother with the
// pipeline's own fixes and sigmas. One run, so (c) is only printed here.
TEST(GaoFusionPipeline, FusedHeadingBeatsTheSolversSingleEpochBound) {
  const io::NavData nav = io::ReadRinexNav(test::DataPath("real/septentrio_static_1m/base.nav"));
  solver::Scenario sc;
  sc.lat_deg = 35.1347;
  sc.lon_deg = 136.9776;
  sc.height_m = 105.0;
  sc.start = io::GnssTime::FromCalendar({2024, 6, 24, 8, 30, 0.0});
  sc.baseline_length_m = 1.0;
  sc.motion.kind = io::ScenarioMotion::Kind::kVehicle;
  sc.motion.heading_deg = 30.0;
  sc.motion.vehicle.start_wait_s = 10.0;
  sc.duration_s = 285.0;
  sc.rate_hz = 1.0;
  sc.seed = 3;
  sc.outages.push_back({io::ScenarioReceiver::kBoth, kGapBegin, kGapEnd});
  const solver::GnssSimulator sim(nav);
  const auto sr = sim.Run(sc);
  ASSERT_TRUE(sr.ok) << sr.message;
  ASSERT_FALSE(sr.imu.empty());
  ASSERT_FALSE(sr.wheels.empty());
  solver::HeadingPipeline::Options po;
  po.mode = solver::HeadingMode::kContinuous;
  po.heading.baseline_length_m = sc.baseline_length_m;
  solver::HeadingPipeline pipeline(po, sim.ephemeris());
  std::map<double, const io::ObsEpoch*> rover;
  for (const auto& e : sr.rover) rover[e.time.Tow()] = &e;
  std::map<long, double> truth;  // by tenth of a second
  for (const auto& t : sr.truth) truth[std::lround(t.time.Tow() * 10.0)] = t.heading_deg;
  std::vector<HeadingMeasurement> fixes;
  std::vector<double> crb;
  double s2_fix = 0.0;
  for (std::size_t i = 0; i < sr.base.size(); ++i) {
    const auto it = rover.find(sr.base[i].time.Tow());
    const auto res = pipeline.Process(sr.base[i], it == rover.end() ? nullptr : it->second);
    if (res.fix.status != solver::FixStatus::kFixed) continue;
    HeadingMeasurement h;
    h.time_s = sr.base[i].time.Tow();
    h.heading_deg = res.fix.heading_deg;
    h.sigma_deg = res.fix.sigma_heading_deg();
    h.status = HeadingMeasurement::Status::kFixed;
    fixes.push_back(h);
    crb.push_back(res.fix.crb_heading_deg);
    const double e =
        io::AngleDiff_deg(h.heading_deg, truth.at(std::lround(sr.base[i].time.Tow() * 10.0)));
    s2_fix += e * e;
  }
  ASSERT_GT(fixes.size(), 200u);
  const double t0 = sr.base.front().time.Tow();
  for (const auto& f : fixes) EXPECT_FALSE(f.time_s - t0 >= kGapBegin && f.time_s - t0 < kGapEnd);
  std::nth_element(crb.begin(), crb.begin() + crb.size() / 2, crb.end());
  const double crb_median = crb[crb.size() / 2];
  const double fix_rmse = std::sqrt(s2_fix / fixes.size());

  const auto r = GaoSmoother(SmootherOptions(true)).Run(sr.imu, sr.wheels, fixes);
  ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
  const ErrorBudget eb = ErrorBudget::Compute(ErrorBudgetInput{});
  const double n_dps_rts = ErrorBudgetInput{}.gyro.arw_mdps_rthz * 1e-3;
  const double b_dps = eb.bias_instability_dph / 3600.0;
  double s2 = 0.0, sigma0 = 0.0, worst_gap = 0.0;
  int n = 0, within = 0, total = 0;
  for (const auto& st : r.states) {
    const auto it = truth.find(std::lround(st.time_s * 10.0));
    if (it == truth.end()) continue;
    const double e = io::AngleDiff_deg(st.heading_deg, it->second);
    const double t = st.time_s - t0;
    ++total;
    if (std::abs(e) <= 2.0 * st.sigma_heading_deg) ++within;
    if (t <= kGapBegin - 1.0) sigma0 = st.sigma_heading_deg;
    if (t > kGapBegin - 1.0 && t < kGapEnd) {
      const double tau = t - (kGapBegin - 1.0);
      worst_gap = std::max(worst_gap,
                           std::abs(e) / std::sqrt(sigma0 * sigma0 + n_dps_rts * n_dps_rts * tau +
                                                   std::pow(b_dps * tau, 2)));
      continue;
    }
    s2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 200);
  const double fused_rmse = std::sqrt(s2 / n);
  std::printf(
      "pipeline: %zu fixed epochs, fix RMSE %.4f deg, median CRB %.4f deg; fused RMSE "
      "%.4f deg at %d epochs with fixes; outage worst |err| / prediction %.2f; %.1f%% of "
      "epochs within 2 sigma\n%s\n",
      fixes.size(), fix_rmse, crb_median, fused_rmse, n, worst_gap, 100.0 * within / total,
      r.summary.BriefReport().c_str());
  EXPECT_LE(worst_gap, 3.0);
  EXPECT_LT(fused_rmse, crb_median);
  EXPECT_LT(fused_rmse, fix_rmse);
}

}  // namespace
}  // namespace dualheading::nav
