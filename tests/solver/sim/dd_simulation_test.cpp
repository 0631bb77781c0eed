// Tests of the synthetic DD system: geometry, integers, noise statistics.
#include "dualheading/solver/sim/dd_simulation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "dualheading/io/constants.h"

namespace dualheading::solver {
namespace {

TEST(DdSimulatorTest, NoiseFreeRowsFollowTheModel) {
  std::mt19937 rng(1);
  const auto sky = DdSimulator::RandomSky(9, 10.0, rng);
  ASSERT_EQ(sky.size(), 9u);
  for (const auto& s : sky) EXPECT_GE(s.elevation_rad, 10.0 * io::kDegToRad - 1e-12);
  DdSimulator::Options opt;
  opt.add_noise = false;
  const Eigen::Vector3d b = DdSimulator::Baseline(1.0, 30.0, 5.0);
  EXPECT_NEAR(b.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::atan2(b.x(), b.y()) * io::kRadToDeg, 30.0, 1e-9);
  const auto sim = DdSimulator::Simulate(sky, b, opt, rng);
  ASSERT_EQ(sim.system.NumRows(), 8);
  EXPECT_EQ(sim.system.NumSatellites(), 9);
  double ref_el = sim.system.rows[0].ref_elevation_rad;
  for (int i = 0; i < 8; ++i) {
    const auto& r = sim.system.rows[i];
    EXPECT_LE(r.elevation_rad, ref_el);  // reference is the highest satellite
    EXPECT_NEAR(r.dd_cycles, r.h_enu_cpm.dot(b) + sim.true_integers(i), 1e-9);
    EXPECT_NEAR(r.dd_code_m, r.wavelength_m * r.h_enu_cpm.dot(b), 1e-9);
    EXPECT_EQ(sim.true_integers(i), std::round(sim.true_integers(i)));
    EXPECT_LE(r.h_enu_cpm.norm(), 2.0 / r.wavelength_m + 1e-9);
  }
}

TEST(DdSimulatorTest, TwoCarriersMakeTwoGroupsWithBlockCovariance) {
  std::mt19937 rng(2);
  const auto sky = DdSimulator::RandomSky(7, 10.0, rng);
  DdSimulator::Options opt;
  opt.carriers = {{io::Signal{'1', 'C'}, DdSimulator::GpsL1Wavelength_m()},
                  {io::Signal{'2', 'W'}, DdSimulator::GpsL2Wavelength_m()}};
  const auto sim = DdSimulator::Simulate(sky, DdSimulator::Baseline(2, 0, 0), opt, rng);
  ASSERT_EQ(sim.system.NumRows(), 12);
  EXPECT_EQ(sim.system.rows[0].group, 0);
  EXPECT_EQ(sim.system.rows[6].group, 1);
  EXPECT_NEAR(sim.system.rows[6].wavelength_m, 0.2442, 1e-4);
  EXPECT_EQ(sim.system.covariance_cycles2(0, 7), 0.0);  // groups independent
  EXPECT_GT(sim.system.covariance_cycles2(0, 1), 0.0);  // shared reference
}

// The sample covariance of the drawn DD noise matches Q (so the correlation
// introduced by the shared reference is modelled right).
TEST(DdSimulatorTest, SampleCovarianceMatchesQ) {
  std::mt19937 rng(3);
  const auto sky = DdSimulator::RandomSky(6, 15.0, rng);
  const Eigen::Vector3d b = DdSimulator::Baseline(1.0, 100.0, 0.0);
  DdSimulator::Options opt;
  const int trials = 20000;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(5, 5);
  Eigen::MatrixXd s_code = Eigen::MatrixXd::Zero(5, 5);
  Eigen::MatrixXd q, q_code;
  for (int t = 0; t < trials; ++t) {
    const auto sim = DdSimulator::Simulate(sky, b, opt, rng);
    Eigen::VectorXd e(5), ec(5);
    for (int i = 0; i < 5; ++i) {
      const auto& r = sim.system.rows[i];
      e(i) = r.dd_cycles - r.h_enu_cpm.dot(b) - sim.true_integers(i);
      ec(i) = r.dd_code_m - r.wavelength_m * r.h_enu_cpm.dot(b);
    }
    s += e * e.transpose();
    s_code += ec * ec.transpose();
    q = sim.system.covariance_cycles2;
    q_code = sim.system.code_covariance_m2;
  }
  s /= trials;
  s_code /= trials;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double tol = 0.05 * std::sqrt(q(i, i) * q(j, j));
      EXPECT_NEAR(s(i, j), q(i, j), tol) << i << "," << j;
      EXPECT_NEAR(s_code(i, j), q_code(i, j), 0.05 * std::sqrt(q_code(i, i) * q_code(j, j)));
    }
  // Elevation weighting: sigma0 / sin(el) per receiver, doubled variance in SD.
  const double lambda = DdSimulator::GpsL1Wavelength_m();
  // A copy: a reference into the temporary result dangles (ASan: heap-use-after-free).
  const auto r0 = DdSimulator::Simulate(sky, b, opt, rng).system.rows[0];
  const double sd_var = [&] {
    const double s_m = 0.003 / std::sin(r0.elevation_rad);
    const double s_ref_m = 0.003 / std::sin(r0.ref_elevation_rad);
    return 2.0 * (s_m * s_m + s_ref_m * s_ref_m) / (lambda * lambda);
  }();
  EXPECT_NEAR(q(0, 0), sd_var, 1e-12);
}

}  // namespace
}  // namespace dualheading::solver
