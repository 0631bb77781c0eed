// Tests of the Cramer-Rao bound: conversions, scaling laws, Monte Carlo.
#include "dualheading/solver/dd/cramer_rao.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dualheading/io/constants.h"
#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

TEST(CramerRaoTest, HeadingPitchConventions) {
  EXPECT_NEAR(CramerRao::HeadingDeg({1, 0, 0}), 90.0, 1e-12);  // east
  EXPECT_NEAR(CramerRao::HeadingDeg({0, 1, 0}), 0.0, 1e-12);   // north
  EXPECT_NEAR(CramerRao::HeadingDeg({-1, -1e-9, 0}), 270.0, 1e-6);
  EXPECT_NEAR(CramerRao::PitchDeg({0, 1, 1}), 45.0, 1e-12);
  // The Jacobian matches finite differences.
  const Eigen::Vector3d b = DdSimulator::Baseline(1.3, 123, -7);
  const auto j = CramerRao::HeadingPitchJacobian(b);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k) = 1e-7;
    EXPECT_NEAR(
        (CramerRao::HeadingDeg(b + d) - CramerRao::HeadingDeg(b - d)) * io::kDegToRad / 2e-7,
        j(0, k), 1e-6);
    EXPECT_NEAR((CramerRao::PitchDeg(b + d) - CramerRao::PitchDeg(b - d)) * io::kDegToRad / 2e-7,
                j(1, k), 1e-6);
  }
}

TEST(CramerRaoTest, ScalesWithNoiseAndInverseLength) {
  std::mt19937 rng(5);
  const auto sky = DdSimulator::RandomSky(10, 10, rng);
  DdSimulator::Options opt;
  const auto a = DdSimulator::Simulate(sky, DdSimulator::Baseline(1, 40, 0), opt, rng);
  const auto crb1 = CramerRao::Compute(a.system, a.b_enu_m);
  const auto crb2 = CramerRao::Compute(a.system, 2.0 * a.b_enu_m);
  ASSERT_TRUE(crb1.valid);
  EXPECT_NEAR(crb2.sigma_heading_deg, crb1.sigma_heading_deg / 2, 1e-12);
  opt.phase_sigma_m = 0.006;
  const auto b = DdSimulator::Simulate(sky, DdSimulator::Baseline(1, 40, 0), opt, rng);
  EXPECT_NEAR(CramerRao::Compute(b.system, b.b_enu_m).sigma_heading_deg, 2 * crb1.sigma_heading_deg,
              1e-9);
  // Order of magnitude: 3 mm phase on 1 m gives a few tenths of a degree.
  EXPECT_GT(crb1.sigma_heading_deg, 0.05);
  EXPECT_LT(crb1.sigma_heading_deg, 1.0);
  DdSystem one;
  one.rows.resize(1);
  EXPECT_FALSE(CramerRao::Compute(one, a.b_enu_m).valid);
}

}  // namespace
}  // namespace dualheading::solver
