// Tests of the Ceres refinement on the sphere and with a free length.
#include "dualheading/solver/heading/sphere_refiner.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/cramer_rao.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"
#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

SearchSeed SeedNear(const Eigen::Vector3d& b, double offset_deg) {
  SearchSeed s;
  s.azimuth_rad = std::atan2(b.x(), b.y()) + offset_deg * io::kDegToRad;
  s.elevation_rad = std::asin(b.z() / b.norm()) - 0.5 * offset_deg * io::kDegToRad;
  return s;
}

TEST(SphereRefinerTest, KeepsLengthAndRecoversTruthWithoutNoise) {
  std::mt19937 rng(1);
  DdSimulator::Options opt;
  opt.add_noise = false;
  const auto sim = DdSimulator::Simulate(DdSimulator::RandomSky(10, 10, rng),
                                         DdSimulator::Baseline(1.0, 77, 8), opt, rng);
  const auto r =
      SphereRefiner::Refine(sim.system, 1.0, SeedNear(sim.b_enu_m, 1.0), SphereRefiner::Options{});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.b_enu_m.norm(), 1.0, 1e-12);
  EXPECT_LT((r.b_enu_m - sim.b_enu_m).norm(), 1e-7);
  EXPECT_EQ(r.integers, sim.true_integers);
  EXPECT_LT(r.ssr, 1e-10);
  EXPECT_NEAR(r.heading_deg, 77.0, 1e-6);
  EXPECT_NEAR(r.pitch_deg, 8.0, 1e-6);
}

// With the right integers the Ceres covariance projected to (heading, pitch)
// equals the Cramer-Rao bound at the estimate (both are (J^T Q^-1 J)^-1):
// this pins the SphereManifold tangent scaling (pitfall 4).
TEST(SphereRefinerTest, CovarianceEqualsCramerRao) {
  std::mt19937 rng(2);
  for (double length : {0.32, 1.0, 2.0}) {
    const auto sim =
        DdSimulator::Simulate(DdSimulator::RandomSky(11, 10, rng),
                              DdSimulator::Baseline(length, 200, -12), DdSimulator::Options{}, rng);
    const auto r =
        SphereRefiner::RefineWithIntegers(sim.system, length, sim.b_enu_m, sim.true_integers, {});
    ASSERT_TRUE(r.converged) << r.message;
    ASSERT_TRUE(r.covariance_valid);
    const auto crb = CramerRao::Compute(sim.system, r.b_enu_m);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        EXPECT_NEAR(r.covariance_deg2(i, j), crb.covariance_deg2(i, j),
                    0.01 * std::sqrt(crb.covariance_deg2(i, i) * crb.covariance_deg2(j, j)));
    // and at the truth, within 1 % too
    const auto crb_true = CramerRao::Compute(sim.system, sim.b_enu_m);
    EXPECT_NEAR(std::sqrt(r.covariance_deg2(0, 0)), crb_true.sigma_heading_deg,
                0.01 * crb_true.sigma_heading_deg);
    // The ambient baseline covariance has no radial part.
    const Eigen::Vector3d u = r.b_enu_m.normalized();
    EXPECT_LT((r.covariance_b_m2 * u).norm(), 1e-9 * r.covariance_b_m2.norm());
  }
}

TEST(SphereRefinerTest, ReroundsWhenTheSeedGivesWrongIntegers) {
  std::mt19937 rng(3);
  DdSimulator::Options opt;
  opt.add_noise = false;
  const auto sim = DdSimulator::Simulate(DdSimulator::RandomSky(10, 10, rng),
                                         DdSimulator::Baseline(1.0, 10, 0), opt, rng);
  Eigen::VectorXd wrong = sim.true_integers;
  wrong(0) += 1;  // one integer off pulls b-hat, which then implies other integers
  SphereRefiner::Options no_reround;
  no_reround.max_reroundings = 0;
  const auto stuck =
      SphereRefiner::RefineWithIntegers(sim.system, 1.0, sim.b_enu_m, wrong, no_reround);
  EXPECT_FALSE(stuck.converged);  // integers not consistent with b-hat
  const auto r = SphereRefiner::RefineWithIntegers(sim.system, 1.0, sim.b_enu_m, wrong, {});
  EXPECT_GE(r.num_reroundings, 1);
  EXPECT_LT(r.ssr, stuck.ssr);
  if (r.converged) {
    const WrappedPhaseCost cost(sim.system);
    EXPECT_EQ(r.integers, cost.NearestIntegers(r.b_enu_m));
    EXPECT_NEAR(r.ssr, cost(r.b_enu_m), 1e-9 * (1 + r.ssr));
  }
}

TEST(SphereRefinerTest, FreeLengthWithPrior) {
  std::mt19937 rng(4);
  const auto sim =
      DdSimulator::Simulate(DdSimulator::RandomSky(12, 10, rng),
                            DdSimulator::Baseline(1.0, 300, 15), DdSimulator::Options{}, rng);
  SphereRefiner::Options opt;
  opt.length_sigma_m = 0.002;
  const auto r =
      SphereRefiner::RefineWithIntegers(sim.system, 1.0, sim.b_enu_m, sim.true_integers, opt);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.b_enu_m.norm(), 1.0, 0.01);
  EXPECT_NE(r.b_enu_m.norm(), 1.0);
  ASSERT_TRUE(r.covariance_valid);
  // Free length: the 3x3 covariance is full rank, and heading sigma is no
  // smaller than with the length known.
  EXPECT_GT(r.covariance_b_m2.determinant(), 0.0);
  const auto crb = CramerRao::Compute(sim.system, r.b_enu_m);
  EXPECT_GE(std::sqrt(r.covariance_deg2(0, 0)), 0.99 * crb.sigma_heading_deg);
  EXPECT_LT(std::sqrt(r.covariance_deg2(0, 0)), 3.0 * crb.sigma_heading_deg);
  // Its sigma grows when the length is less known.
  opt.length_sigma_m = 0.05;
  const auto loose =
      SphereRefiner::RefineWithIntegers(sim.system, 1.0, sim.b_enu_m, sim.true_integers, opt);
  EXPECT_GE(loose.covariance_deg2(0, 0), r.covariance_deg2(0, 0) * 0.999);
}

TEST(SphereRefinerTest, RejectsBadInput) {
  DdSystem empty;
  const auto r = SphereRefiner::Refine(empty, 1.0, SearchSeed{}, SphereRefiner::Options{});
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace dualheading::solver
