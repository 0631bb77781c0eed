// Tests of SatelliteNoiseModel: learned scale, significance gate, clamps,
// forgetting, the fallback of satellites without history.
#include "dualheading/solver/heading/satellite_noise_model.h"

#include <gtest/gtest.h>

#include <random>

namespace dualheading::solver {
namespace {

using Key = SatelliteNoiseModel::Key;
const Key kG5{io::SatId{io::GnssSystem::kGps, 5}, io::Signal{'1', 'C'}};
const Key kG7{io::SatId{io::GnssSystem::kGps, 7}, io::Signal{'1', 'C'}};
const Key kE3{io::SatId{io::GnssSystem::kGalileo, 3}, io::Signal{'1', 'C'}};

io::GnssTime At(double s) { return io::GnssTime::FromWeekTow(2300, 1000.0 + s); }

TEST(SatelliteNoiseModelTest, LearnsTheVarianceRatioOfANoisySatellite) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  SatelliteNoiseModel m;
  for (int k = 0; k < 300; ++k) {
    const double z_quiet = n01(rng), z_noisy = 2.0 * n01(rng);  // sigma 2x the model
    m.Add(kG5, At(k), z_quiet * z_quiet);
    m.Add(kG7, At(k), z_noisy * z_noisy);
  }
  EXPECT_DOUBLE_EQ(m.Scale(kG5, 1.0), 1.0);  // nominal: not changed at all
  EXPECT_NEAR(m.Scale(kG7, 1.0), 4.0, 1.0);
}

TEST(SatelliteNoiseModelTest, ClampsForgetsAndFallsBack) {
  SatelliteNoiseModel::Options o;
  o.memory_s = 10.0;
  SatelliteNoiseModel m(o);
  for (int k = 0; k < 50; ++k) m.Add(kG5, At(k), 1e4);  // a wrong integer's residuals
  EXPECT_DOUBLE_EQ(m.Scale(kG5, 1.0), o.max_scale);
  // 10 memories later at the nominal noise the excursion is forgotten.
  for (int k = 50; k < 150; ++k) m.Add(kG5, At(k), 1.0);
  EXPECT_DOUBLE_EQ(m.Scale(kG5, 1.0), 1.0);
  // No history: the fallback; too little history (min_weight): the fallback.
  EXPECT_DOUBLE_EQ(m.Scale(kE3, 2.5), 2.5);
  m.Add(kE3, At(150), 50.0);
  EXPECT_DOUBLE_EQ(m.Scale(kE3, 2.5), 2.5);
  // Meaningless input is ignored; Forget and Clear drop the history.
  m.Add(kG7, At(150), -1.0);
  m.Add(kG7, At(150), std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(m.Scale(kG7, 3.0), 3.0);
  m.Forget(kG5);
  EXPECT_DOUBLE_EQ(m.Scale(kG5, 3.0), 3.0);
  m.Clear();
  EXPECT_DOUBLE_EQ(m.TypicalScale(), 1.0);
}

TEST(SatelliteNoiseModelTest, TypicalScaleIsTheMedian) {
  SatelliteNoiseModel m;
  for (int k = 0; k < 100; ++k) {
    m.Add(kG5, At(k), 1.0);
    m.Add(kG7, At(k), 4.0);
    m.Add(kE3, At(k), 6.0);
  }
  EXPECT_NEAR(m.TypicalScale(), 4.0, 1e-9);
}

TEST(SatelliteNoiseModelTest, PruneDropsSatellitesLongOutOfView) {
  SatelliteNoiseModel m;  // memory 60 s
  for (int k = 0; k < 50; ++k) m.Add(kG5, At(k), 9.0);
  for (int k = 0; k < 400; ++k) m.Add(kG7, At(k), 1.0);
  m.Prune(At(200));
  EXPECT_GT(m.Scale(kG5, 1.0), 1.0);  // 150 s ago: kept
  m.Prune(At(400));
  EXPECT_DOUBLE_EQ(m.Scale(kG5, 2.0), 2.0);  // 350 s > 5 memories: dropped
  EXPECT_DOUBLE_EQ(m.TypicalScale(), 1.0);
}

TEST(SatelliteNoiseModelTest, InvalidOptionsAreReported) {
  std::string why;
  EXPECT_TRUE(SatelliteNoiseModel::Options().IsValid(&why)) << why;
  SatelliteNoiseModel::Options o;
  o.memory_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("memory_s"), std::string::npos);
  o = {};
  o.max_scale = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_scale"), std::string::npos);
  o = {};
  o.significance_sigma = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.min_weight = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dualheading::solver
