// UnwrapHeadingSeries: noisy float headings of a static log stay within
// 180 deg of the fixed heading (plain continuity unwrapping of the same
// series wanders over several turns), a turning vehicle's fixed headings
// are unwrapped continuously, none epochs are NaN, and without any fix the
// floats gather around their circular mean.
#include "dualheading/io/heading_unwrap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dualheading/io/angles.h"

namespace dualheading::io {
namespace {

HeadingRecord Rec(HeadingStatus status, double heading_deg) {
  HeadingRecord r;
  r.status = status;
  r.heading_deg = heading_deg;
  return r;
}

double Span(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  return hi - lo;
}

TEST(UnwrapHeadingSeries, FloatNoiseAddsNoTurns) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-170.0, 170.0);
  std::vector<HeadingRecord> r;
  std::vector<double> raw;
  for (int i = 0; i < 2000; ++i) {
    const bool fixed = i % 100 == 50;
    double h = fixed ? 350.0 : 350.0 + noise(rng);
    h = Wrap360_deg(h);
    r.push_back(Rec(fixed ? HeadingStatus::kFixed : HeadingStatus::kFloat, h));
    raw.push_back(h);
  }
  r.push_back(Rec(HeadingStatus::kNone, 0.0));
  const auto out = UnwrapHeadingSeries(r);
  ASSERT_EQ(out.size(), r.size());
  EXPECT_TRUE(std::isnan(out.back()));
  EXPECT_LE(Span(out), 340.0 + 1e-9);
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    EXPECT_NEAR(AngleDiff_deg(out[i], r[i].heading_deg), 0.0, 1e-9);  // same angle
    if (r[i].status == HeadingStatus::kFixed) {
      EXPECT_NEAR(out[i], 350.0, 1e-9);
    }
  }
  // What the plot drew before: continuity over the float noise wanders.
  EXPECT_GT(Span(UnwrapAngles(raw)), 720.0);
}

TEST(UnwrapHeadingSeries, TurningFixesAreContinuous) {
  std::vector<HeadingRecord> r;
  for (int i = 0; i < 400; ++i) {
    const double truth = 2.0 * i;  // two full turns
    r.push_back(Rec(i % 7 == 3 ? HeadingStatus::kFloat : HeadingStatus::kFixed,
                    Wrap360_deg(truth + (i % 7 == 3 ? 20.0 : 0.0))));
  }
  const auto out = UnwrapHeadingSeries(r);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LT(std::abs(out[i] - out[i - 1]), 30.0) << i;
  EXPECT_NEAR(out.back() - out.front(), 798.0, 1e-9);
}

TEST(UnwrapHeadingSeries, FloatsOnlyGatherAroundTheirMean) {
  std::vector<HeadingRecord> r;
  for (double h : {355.0, 5.0, 359.0, 2.0, 350.0, 10.0}) r.push_back(Rec(HeadingStatus::kFloat, h));
  const auto out = UnwrapHeadingSeries(r);
  EXPECT_LE(Span(out), 20.0 + 1e-9);
}

}  // namespace
}  // namespace dualheading::io
