// SdAmbiguitySmoother: the running mean of code-minus-phase SD ambiguities
// converges like 1 / sqrt(n) and restarts on slips, gaps and jumps.
#include "dualheading/solver/dd/sd_ambiguity_smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dualheading::solver {
namespace {

const io::SatId kSat{io::GnssSystem::kGlonass, 3};
const io::Signal kG1{'1', 'C'};
const io::GnssTime kT0 = io::GnssTime::FromWeekTow(2000, 100.0);

TEST(SdAmbiguitySmoother, MeanOfNoisyCodeConvergesToTheInteger) {
  SdAmbiguitySmoother smoother;
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 2.5);  // ~0.45 m SD code at G1
  double mean = 0.0;
  for (int i = 0; i < 200; ++i)
    mean = smoother.Update(kSat, kG1, kT0 + i, 123456.0 + noise(rng), false);
  EXPECT_NEAR(mean, 123456.0, 4.0 * 2.5 / std::sqrt(200.0));
  EXPECT_EQ(smoother.Epochs(kSat, kG1), 200);
}

TEST(SdAmbiguitySmoother, SlipGapAndJumpRestartTheMean) {
  SdAmbiguitySmoother smoother;
  for (int i = 0; i < 10; ++i) smoother.Update(kSat, kG1, kT0 + i, 100.0, false);
  // A slip: the new ambiguity alone.
  EXPECT_DOUBLE_EQ(smoother.Update(kSat, kG1, kT0 + 10, 105.0, true), 105.0);
  EXPECT_EQ(smoother.Epochs(kSat, kG1), 1);
  // A gap longer than max_gap_s.
  EXPECT_DOUBLE_EQ(smoother.Update(kSat, kG1, kT0 + 30, 107.0, false), 107.0);
  // A jump beyond max_jump_cycles (an unflagged slip or clock step).
  smoother.Update(kSat, kG1, kT0 + 31, 107.0, false);
  EXPECT_DOUBLE_EQ(smoother.Update(kSat, kG1, kT0 + 32, 207.0, false), 207.0);
  EXPECT_EQ(smoother.jumps(), 1);
  // Forget: the next value starts a new mean.
  smoother.Forget(kSat, kG1);
  EXPECT_EQ(smoother.Epochs(kSat, kG1), 0);
  EXPECT_DOUBLE_EQ(smoother.Update(kSat, kG1, kT0 + 33, 50.0, false), 50.0);
}

TEST(SdAmbiguitySmoother, SignalsAndSatellitesAreSeparate) {
  SdAmbiguitySmoother smoother;
  const io::Signal g2{'2', 'C'};
  const io::SatId other{io::GnssSystem::kGlonass, 4};
  smoother.Update(kSat, kG1, kT0, 10.0, false);
  EXPECT_DOUBLE_EQ(smoother.Update(kSat, g2, kT0, -20.0, false), -20.0);
  EXPECT_DOUBLE_EQ(smoother.Update(other, kG1, kT0, 30.0, false), 30.0);
  EXPECT_DOUBLE_EQ(smoother.Update(kSat, kG1, kT0 + 1, 12.0, false), 11.0);
}

TEST(SdAmbiguitySmoother, LongRunsBecomeAnExponentialAverage) {
  SdAmbiguitySmoother::Options options;
  options.max_epochs = 10;
  SdAmbiguitySmoother smoother(options);
  for (int i = 0; i < 50; ++i) smoother.Update(kSat, kG1, kT0 + i, 0.0, false);
  EXPECT_EQ(smoother.Epochs(kSat, kG1), 10);
  // Code multipath drifting by 10 cycles is followed with weight 1/10.
  EXPECT_NEAR(smoother.Update(kSat, kG1, kT0 + 50, 10.0, false), 1.0, 1e-12);
}

TEST(SdAmbiguitySmoother, OptionsAreChecked) {
  std::string why;
  EXPECT_TRUE(SdAmbiguitySmoother::Options{}.IsValid(&why));
  SdAmbiguitySmoother::Options o;
  o.max_gap_s = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.max_jump_cycles = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.max_epochs = 0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dualheading::solver
