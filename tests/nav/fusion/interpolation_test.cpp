// Tests of nav::Interpolate: interior, sample points, held ends, repeated stamps.
#include "dualheading/nav/fusion/interpolation.h"

#include <gtest/gtest.h>

namespace dualheading::nav {
namespace {

TEST(Interpolate, LinearBetweenSamplesAndExactAtThem) {
  const std::vector<double> t{0.0, 1.0, 3.0}, v{10.0, 20.0, 0.0};
  EXPECT_DOUBLE_EQ(Interpolate(t, v, 0.5), 15.0);
  EXPECT_DOUBLE_EQ(Interpolate(t, v, 2.0), 10.0);
  EXPECT_DOUBLE_EQ(Interpolate(t, v, 1.0), 20.0);
  EXPECT_NEAR(Interpolate(t, v, 2.999), 0.01, 1e-12);
}

TEST(Interpolate, HoldsEndValuesOutsideTheSamples) {
  const std::vector<double> t{1.0, 2.0}, v{-1.0, 5.0};
  EXPECT_EQ(Interpolate(t, v, -100.0), -1.0);
  EXPECT_EQ(Interpolate(t, v, 1.0), -1.0);
  EXPECT_EQ(Interpolate(t, v, 2.0), 5.0);
  EXPECT_EQ(Interpolate(t, v, 1e9), 5.0);
}

TEST(Interpolate, SingleSampleAndRepeatedStampDoNotDivideByZero) {
  EXPECT_EQ(Interpolate({4.0}, {7.0}, 3.0), 7.0);
  EXPECT_EQ(Interpolate({4.0}, {7.0}, 5.0), 7.0);
  // upper_bound steps past equal stamps, so the segment used never has zero length.
  const std::vector<double> t{0.0, 1.0, 1.0, 2.0}, v{0.0, 1.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(Interpolate(t, v, 1.5), 3.5);
  EXPECT_DOUBLE_EQ(Interpolate(t, v, 0.5), 0.5);
}

}  // namespace
}  // namespace dualheading::nav
