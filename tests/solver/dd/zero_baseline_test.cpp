// ZeroBaselineCheck statistics on hand-made double differences.
#include "dualheading/solver/dd/zero_baseline.h"

#include <gtest/gtest.h>

namespace dualheading::solver {
namespace {

DdSystem System(const std::vector<double>& dd_cycles) {
  DdSystem s;
  for (std::size_t i = 0; i < dd_cycles.size(); ++i) {
    DdRow row;
    row.sat = {io::GnssSystem::kGps, static_cast<int>(i) + 2};
    row.ref = {io::GnssSystem::kGps, 1};
    row.signal = {'1', 'C'};
    row.wavelength_m = 0.19;
    row.dd_cycles = dd_cycles[i];
    s.rows.push_back(row);
  }
  return s;
}

TEST(ZeroBaselineCheck, IntegersPass) {
  ZeroBaselineCheck check;
  check.Add(System({3.01, -7.0, 12.99}));
  check.Add(System({3.0, -6.98, 13.0}));
  EXPECT_EQ(check.epochs(), 2);
  ASSERT_EQ(check.stats().count("G 1C"), 1u);
  const auto& s = check.stats().at("G 1C");
  EXPECT_EQ(s.count, 6);
  EXPECT_NEAR(s.max_abs_cycles, 0.02, 1e-9);
  EXPECT_NEAR(s.Mean_cycles(), (0.01 - 0.01 + 0.02) / 6, 1e-9);
  EXPECT_TRUE(check.AllInteger());
  EXPECT_NE(check.Report().find("G 1C"), std::string::npos);
}

TEST(ZeroBaselineCheck, HalfCyclesAndOutliersAreCounted) {
  ZeroBaselineCheck check;
  check.Add(System({3.5, -7.45, 12.8, 1.0}));
  const auto& s = check.stats().at("G 1C");
  EXPECT_EQ(s.half_cycle, 2);
  EXPECT_EQ(s.outliers, 1);
  EXPECT_FALSE(check.AllInteger());
}

TEST(ZeroBaselineCheck, EmptyIsNotAPass) { EXPECT_FALSE(ZeroBaselineCheck().AllInteger()); }

}  // namespace
}  // namespace dualheading::solver
