// Tests of the DD code baseline: unbiased within its covariance, chi^2 fit,
// and clear failures without code rows.
#include "dualheading/solver/heading/code_baseline.h"

#include <gtest/gtest.h>

#include <random>

#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

// Over many epochs the Mahalanobis distance of the code baseline to the truth
// is chi^2(3) (mean 3) and the fit's SSR chi^2(m - 3).
TEST(CodeBaselineTest, ErrorAndFitFollowTheirCovariance) {
  std::mt19937 rng(5);
  double sum_d2 = 0.0, sum_ssr_per_dof = 0.0;
  const int epochs = 300;
  for (int e = 0; e < epochs; ++e) {
    const auto sky = DdSimulator::RandomSky(12, 10.0, rng);
    const Eigen::Vector3d b = DdSimulator::Baseline(5.0, 40.0 * e, 2.0);
    const auto sim = DdSimulator::Simulate(sky, b, DdSimulator::Options{}, rng);
    const CodeBaseline::Result r = CodeBaseline::Compute(sim.system);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.num_rows, sim.system.NumRows());
    const Eigen::Vector3d d = r.b_enu_m - b;
    sum_d2 += d.dot(r.information_per_m2 * d);
    sum_ssr_per_dof += r.ssr / (r.num_rows - 3);
    EXPECT_TRUE((r.covariance_m2 * r.information_per_m2).isIdentity(1e-9));
  }
  EXPECT_NEAR(sum_d2 / epochs, 3.0, 0.4);
  EXPECT_NEAR(sum_ssr_per_dof / epochs, 1.0, 0.1);
}

TEST(CodeBaselineTest, NeedsThreeCodeRows) {
  std::mt19937 rng(6);
  const auto sky = DdSimulator::RandomSky(8, 10.0, rng);
  DdSimulator::Options no_code;
  no_code.code_sigma_m = 0.0;
  const auto sim = DdSimulator::Simulate(sky, DdSimulator::Baseline(5.0, 10, 0), no_code, rng);
  const CodeBaseline::Result r = CodeBaseline::Compute(sim.system);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("code rows"), std::string::npos) << r.message;
  EXPECT_FALSE(CodeBaseline::Compute(DdSystem{}).ok);
  Eigen::MatrixXd inv;
  EXPECT_FALSE(CodeBaseline::InvertSpd(Eigen::MatrixXd::Zero(3, 3), &inv));
  EXPECT_TRUE(CodeBaseline::InvertSpd(Eigen::MatrixXd::Identity(3, 3) * 4.0, &inv));
  EXPECT_NEAR(inv(1, 1), 0.25, 1e-15);
}

}  // namespace
}  // namespace dualheading::solver
