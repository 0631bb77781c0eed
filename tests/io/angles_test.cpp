// Tests of the angle helpers: ranges, exactness and the ±180° convention.
#include "dualheading/io/angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace dualheading::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Wrap360, FoldsIntoHalfOpenRange) {
  EXPECT_EQ(Wrap360_deg(0.0), 0.0);
  EXPECT_EQ(Wrap360_deg(360.0), 0.0);
  EXPECT_EQ(Wrap360_deg(720.0), 0.0);
  EXPECT_EQ(Wrap360_deg(-360.0), 0.0);
  EXPECT_EQ(Wrap360_deg(370.5), 10.5);
  EXPECT_EQ(Wrap360_deg(-10.5), 349.5);
  EXPECT_EQ(Wrap360_deg(-725.0), 355.0);
}

TEST(Wrap360, NeverReturns360) {
  // -1e-15 + 360 rounds to exactly 360.0: the old copies returned it.
  EXPECT_EQ(Wrap360_deg(-1e-15), 0.0);
  EXPECT_EQ(Wrap360_deg(-1e-14), 0.0);
  // The literal 360 - 1e-15 is 360.0 itself; the largest double below 360 stays.
  EXPECT_EQ(Wrap360_deg(360.0 - 1e-15), 0.0);
  const double below = std::nextafter(360.0, 0.0);
  EXPECT_EQ(Wrap360_deg(below), below);
  EXPECT_LT(Wrap360_deg(-std::numeric_limits<double>::denorm_min()), 360.0);
}

TEST(Wrap360, NegativeZeroIsPositiveZero) {
  const double w = Wrap360_deg(-0.0);
  EXPECT_EQ(w, 0.0);
  EXPECT_FALSE(std::signbit(w));
  EXPECT_FALSE(std::signbit(Wrap360_deg(-360.0)));
}

TEST(Wrap360, NanAndInfinityGiveNan) {
  EXPECT_TRUE(std::isnan(Wrap360_deg(kNaN)));
  EXPECT_TRUE(std::isnan(Wrap360_deg(kInf)));
  EXPECT_TRUE(std::isnan(Wrap360_deg(-kInf)));
}

TEST(Wrap180, FoldsIntoHalfOpenRangeWithPlus180ToMinus180) {
  EXPECT_EQ(Wrap180_deg(180.0), -180.0);
  EXPECT_EQ(Wrap180_deg(-180.0), -180.0);
  EXPECT_EQ(Wrap180_deg(540.0), -180.0);
  EXPECT_EQ(Wrap180_deg(-540.0), -180.0);
  EXPECT_EQ(Wrap180_deg(std::nextafter(180.0, 0.0)), std::nextafter(180.0, 0.0));
  EXPECT_EQ(Wrap180_deg(190.0), -170.0);
  EXPECT_EQ(Wrap180_deg(-190.0), 170.0);
  EXPECT_EQ(Wrap180_deg(359.0), -1.0);
  EXPECT_EQ(Wrap180_deg(360.0 - 1e-15), 0.0);
}

TEST(Wrap180, ExactForSmallAndLargeArguments) {
  // No detour through +180 that would round 1e-20 away.
  EXPECT_EQ(Wrap180_deg(1e-20), 1e-20);
  EXPECT_EQ(Wrap180_deg(-1e-20), -1e-20);
  EXPECT_EQ(Wrap180_deg(360.0 + 0.25), 0.25);
  EXPECT_EQ(Wrap180_deg(-360.0 * 1000 - 0.25), -0.25);
}

TEST(Wrap180, NegativeZeroNanInfinity) {
  EXPECT_FALSE(std::signbit(Wrap180_deg(-0.0)));
  EXPECT_FALSE(std::signbit(Wrap180_deg(-360.0)));
  EXPECT_TRUE(std::isnan(Wrap180_deg(kNaN)));
  EXPECT_TRUE(std::isnan(Wrap180_deg(kInf)));
}

TEST(AngleDiff, SignedAcrossNorthAndOppositeIsMinus180) {
  EXPECT_EQ(AngleDiff_deg(1.0, 359.0), 2.0);
  EXPECT_EQ(AngleDiff_deg(359.0, 1.0), -2.0);
  EXPECT_EQ(AngleDiff_deg(10.0, 190.0), -180.0);
  EXPECT_EQ(AngleDiff_deg(190.0, 10.0), -180.0);
  EXPECT_EQ(AngleDiff_deg(193.028, 193.028), 0.0);
  EXPECT_NEAR(AngleDiff_deg(-170.0, 170.0), 20.0, 1e-12);
  EXPECT_TRUE(std::isnan(AngleDiff_deg(kNaN, 0.0)));
  EXPECT_TRUE(std::isnan(AngleDiff_deg(0.0, kNaN)));
}

}  // namespace
}  // namespace dualheading::io
