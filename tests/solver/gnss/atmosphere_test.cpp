// Tests of the Klobuchar ionosphere and Saastamoinen troposphere models.
#include "dualheading/solver/gnss/atmosphere.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dualheading/io/constants.h"

namespace dualheading::solver {
namespace {

using io::kDegToRad;

// GPSA/GPSB of data/real/septentrio_static_1m/base.nav (2024-06-24).
io::KlobucharParams SeptentrioParams() {
  io::KlobucharParams p;
  p.alpha = {1.8626E-08, 2.2352E-08, -1.1921E-07, -5.9605E-08};
  p.beta = {1.2902E+05, 1.6384E+05, -1.9661E+05, -2.6214E+05};
  p.valid = true;
  return p;
}

// GPS time whose local solar time at longitude lon_deg is local_hour.
io::GnssTime AtLocalTime(double local_hour, double lon_deg) {
  const io::GnssTime day = io::GnssTime::FromCalendar({2024, 6, 24, 0, 0, 0.0});
  double utc_h = local_hour - lon_deg / 15.0;
  if (utc_h < 0) utc_h += 24.0;
  return day + utc_h * 3600.0;
}

constexpr double kLat = 35.1347, kLon = 136.9776;

TEST(KlobucharTest, DaytimeDelayIsMetresAndGrowsTowardsTheHorizon) {
  const auto p = SeptentrioParams();
  const io::GnssTime noon = AtLocalTime(14.0, kLon);
  const double zenith =
      KlobucharDelayL1_m(p, noon, kLat * kDegToRad, kLon * kDegToRad, 0.0, 90.0 * kDegToRad);
  EXPECT_GT(zenith, 1.0);
  EXPECT_LT(zenith, 30.0);
  double previous = zenith;
  for (double el_deg : {60.0, 30.0, 15.0, 5.0}) {
    const double d = KlobucharDelayL1_m(p, noon, kLat * kDegToRad, kLon * kDegToRad,
                                        180.0 * kDegToRad, el_deg * kDegToRad);
    EXPECT_GT(d, previous) << el_deg;
    EXPECT_LT(d, 30.0 * 3.1) << el_deg;  // obliquity factor <= ~3
    previous = d;
  }
  // The afternoon delay of the sample data's own epoch (08:20 GPST = 17:30
  // local) is positive and smaller than at 14:00.
  const io::GnssTime sample = io::GnssTime::FromCalendar({2024, 6, 24, 8, 20, 0.0});
  const double late =
      KlobucharDelayL1_m(p, sample, kLat * kDegToRad, kLon * kDegToRad, 0.0, 90.0 * kDegToRad);
  EXPECT_GT(late, 1.5);
  EXPECT_LT(late, zenith);
}

TEST(KlobucharTest, NightIsTheConstantFiveNanoseconds) {
  const auto p = SeptentrioParams();
  const io::GnssTime night = AtLocalTime(2.0, kLon);
  const double zenith =
      KlobucharDelayL1_m(p, night, kLat * kDegToRad, kLon * kDegToRad, 0.0, 90.0 * kDegToRad);
  // F = 1 + 16 (0.53 - 0.5)^3 at zenith.
  const double f = 1.0 + 16.0 * std::pow(0.03, 3.0);
  EXPECT_NEAR(zenith, io::kSpeedOfLight_mps * 5e-9 * f, 1e-9);
}

TEST(KlobucharTest, InvalidParamsOrBelowHorizonGiveZero) {
  io::KlobucharParams p = SeptentrioParams();
  const io::GnssTime t = AtLocalTime(14.0, kLon);
  EXPECT_EQ(KlobucharDelayL1_m(p, t, 0.6, 2.4, 0.0, -0.1), 0.0);
  p.valid = false;
  EXPECT_EQ(KlobucharDelayL1_m(p, t, 0.6, 2.4, 0.0, 1.0), 0.0);
}

TEST(SaastamoinenTest, ZenithSeaLevelAndMapping) {
  const double zenith = SaastamoinenDelay_m(45.0 * kDegToRad, 0.0, 90.0 * kDegToRad);
  EXPECT_GT(zenith, 2.2);
  EXPECT_LT(zenith, 2.6);
  // Mapped by 1/sin(el).
  for (double el_deg : {60.0, 30.0, 15.0}) {
    const double d = SaastamoinenDelay_m(45.0 * kDegToRad, 0.0, el_deg * kDegToRad);
    EXPECT_NEAR(d, zenith / std::sin(el_deg * kDegToRad), 1e-9) << el_deg;
  }
  // Less air above a mountain: about 2.3 m * exp(-2 km / 8 km).
  const double high = SaastamoinenDelay_m(45.0 * kDegToRad, 2000.0, 90.0 * kDegToRad);
  EXPECT_LT(high, 0.85 * zenith);
  EXPECT_GT(high, 0.70 * zenith);
  EXPECT_EQ(SaastamoinenDelay_m(0.6, 0.0, -0.01), 0.0);
  EXPECT_EQ(SaastamoinenDelay_m(0.6, 2e4, 1.0), 0.0);
}

}  // namespace
}  // namespace dualheading::solver
