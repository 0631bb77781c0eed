// DoubleDifferencer on the real Septentrio pair: with the RTK truth baseline
// every DD phase is an integer to within the noise, but only when computed
// ranges are taken at each receiver's own sampling instant.
#include "solver/double_difference.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "io/rinex_nav_reader.h"
#include "io/rinex_obs_reader.h"
#include "solver/epoch_pairer.h"
#include "test_paths.h"

namespace dualheading::solver {
namespace {

const Eigen::Vector3d kTruthEnu(-0.2232, -0.9647, 0.0096);

struct RealEpoch {
  io::ObsEpoch base, rover;
  SppSolution base_spp, rover_spp;
};

class DoubleDifferenceReal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = test::DataPath("real/septentrio_static_1m/");
    store_ = new EphemerisStore();
    store_->Add(io::ReadRinexNav(dir + "base.nav"));
    io::RinexObsReader base(dir + "base.obs"), rover(dir + "rover.obs");
    EpochPairer pairer(base, rover);
    epochs_ = new std::vector<RealEpoch>();
    io::ObsEpoch b;
    std::optional<io::ObsEpoch> r;
    const SppSolver spp;
    for (int i = 0; pairer.Next(&b, &r); ++i) {
      if (!r || i % 30 != 0) continue;  // 11 epochs spread over the 5 minutes
      epochs_->push_back({b, *r, spp.Solve(b, *store_), spp.Solve(*r, *store_)});
    }
  }
  static void TearDownTestSuite() {
    delete store_;
    delete epochs_;
  }
  // Largest |DD - h.b_true - N| over rows, N the nearest integer.
  static double MaxFraction(const DdSystem& dd) {
    double worst = 0;
    for (const DdRow& row : dd.rows) {
      const double r = row.dd_cycles - row.h_enu_cpm.dot(kTruthEnu);
      worst = std::max(worst, std::abs(r - std::round(r)));
    }
    return worst;
  }
  static EphemerisStore* store_;
  static std::vector<RealEpoch>* epochs_;
};
EphemerisStore* DoubleDifferenceReal::store_ = nullptr;
std::vector<RealEpoch>* DoubleDifferenceReal::epochs_ = nullptr;

TEST_F(DoubleDifferenceReal, IntegerAtTruthWithOwnSamplingInstants) {
  ASSERT_EQ(epochs_->size(), 11u);
  const DoubleDifferencer differencer;
  for (const RealEpoch& e : *epochs_) {
    ASSERT_TRUE(e.base_spp.valid && e.rover_spp.valid);
    DoubleDifferencer::Summary s;
    const DdSystem dd = differencer.Form(e.base, e.rover, e.base_spp, e.rover_spp, *store_, &s);
    EXPECT_GE(dd.NumRows(), 60) << e.base.time.ToString();
    EXPECT_GE(s.groups, 8);  // GPS L1/L2/L5, Galileo E1/E5a/E5b, BeiDou B1I/B2I/B3I
    EXPECT_LT(MaxFraction(dd), 0.12) << e.base.time.ToString();
    // These receivers are not synchronised: they sample ~0.5 ms apart.
    EXPECT_NEAR(s.sampling_offset_s, -0.52e-3, 0.05e-3);
    EXPECT_LT(s.doppler_check_max_cycles, 0.01);
    // One reference per group, the highest satellite of its group.
    for (const DdRow& row : dd.rows) EXPECT_LE(row.elevation_rad, row.ref_elevation_rad);
    // Covariance: symmetric positive definite, correlated within a group.
    EXPECT_TRUE(dd.covariance_cycles2.isApprox(dd.covariance_cycles2.transpose()));
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(dd.covariance_cycles2).info(), Eigen::Success);
    EXPECT_GT(dd.covariance_cycles2(0, 1), 0.0);
  }
}

TEST_F(DoubleDifferenceReal, IgnoringTheSamplingOffsetBreaksTheIntegers) {
  const DoubleDifferencer differencer;
  double worst = 0;
  for (const RealEpoch& e : *epochs_) {
    SppSolution base = e.base_spp, rover = e.rover_spp;
    base.clock_bias_s.clear();
    rover.clock_bias_s.clear();
    worst = std::max(worst, MaxFraction(differencer.Form(e.base, e.rover, base, rover, *store_)));
  }
  EXPECT_GT(worst, 0.25);
}

TEST_F(DoubleDifferenceReal, BandAndSystemSelection) {
  DoubleDifferencer::Options options;
  options.systems = {io::GnssSystem::kGps};
  options.bands[io::GnssSystem::kGps] = "1";
  const DoubleDifferencer differencer(options);
  const RealEpoch& e = epochs_->front();
  DoubleDifferencer::Summary s;
  const DdSystem dd = differencer.Form(e.base, e.rover, e.base_spp, e.rover_spp, *store_, &s);
  EXPECT_EQ(s.groups, 1);
  ASSERT_GE(dd.NumRows(), 6);
  for (const DdRow& row : dd.rows) {
    EXPECT_EQ(row.sat.system, io::GnssSystem::kGps);
    EXPECT_EQ(row.signal.band, '1');
    EXPECT_NEAR(row.wavelength_m, 0.190293672798, 1e-9);
  }
  EXPECT_LT(MaxFraction(dd), 0.1);
}

TEST_F(DoubleDifferenceReal, HalfCycleFlaggedPhasesAreDropped) {
  RealEpoch e = epochs_->front();
  int flagged = 0;
  for (io::SatObs& sat : e.rover.sats) {
    if (sat.sat.system != io::GnssSystem::kGps) continue;
    for (io::SignalObs& sig : sat.signals) {
      if (sig.signal.band == '1') {
        sig.phase_lli |= io::kLliHalfCycle;
        ++flagged;
      }
    }
  }
  ASSERT_GT(flagged, 0);
  const DoubleDifferencer differencer;
  DoubleDifferencer::Summary s;
  const DdSystem dd = differencer.Form(e.base, e.rover, e.base_spp, e.rover_spp, *store_, &s);
  // Flagged satellites below the mask are never looked at.
  EXPECT_GE(s.half_cycle_flagged, 6);
  EXPECT_LE(s.half_cycle_flagged, flagged);
  for (const DdRow& row : dd.rows)
    EXPECT_FALSE(row.sat.system == io::GnssSystem::kGps && row.signal.band == '1');
}

TEST_F(DoubleDifferenceReal, NoCommonSatellitesGivesAnEmptySystem) {
  RealEpoch e = epochs_->front();
  e.rover.sats.clear();
  const DoubleDifferencer differencer;
  DoubleDifferencer::Summary s;
  const DdSystem dd = differencer.Form(e.base, e.rover, e.base_spp, e.rover_spp, *store_, &s);
  EXPECT_EQ(dd.NumRows(), 0);
  EXPECT_FALSE(s.message.empty());
}

}  // namespace
}  // namespace dualheading::solver
