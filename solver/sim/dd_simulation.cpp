// DdSimulator: synthetic DD systems with known truth.
#include "dualheading/solver/sim/dd_simulation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "dualheading/io/constants.h"
#include "dualheading/io/signal.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"

namespace dualheading::solver {

double DdSimulator::GpsL1Wavelength_m() { return io::kSpeedOfLight_mps / io::kFreqGpsL1_hz; }
double DdSimulator::GpsL2Wavelength_m() { return io::kSpeedOfLight_mps / io::kFreqGpsL2_hz; }

std::vector<SimSatellite> DdSimulator::RandomSky(int num_satellites, double elevation_mask_deg,
                                                 std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double s0 = std::sin(elevation_mask_deg * io::kDegToRad);
  std::vector<SimSatellite> sky;
  for (int k = 0; k < num_satellites; ++k) {
    SimSatellite s;
    s.sat = io::SatId{io::GnssSystem::kGps, k + 1};
    s.azimuth_rad = 2.0 * io::kPi * unit(rng);
    s.elevation_rad = std::asin(s0 + (1.0 - s0) * unit(rng));
    sky.push_back(s);
  }
  return sky;
}

Eigen::Vector3d DdSimulator::Baseline(double length_m, double heading_deg, double pitch_deg) {
  return length_m *
         WrappedPhaseCost::Direction(heading_deg * io::kDegToRad, pitch_deg * io::kDegToRad);
}

DdSimulator::Result DdSimulator::Simulate(const std::vector<SimSatellite>& sky,
                                          const Eigen::Vector3d& b_enu_m, const Options& options,
                                          std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_int_distribution<int> integer(-options.max_ambiguity_cycles,
                                             options.max_ambiguity_cycles);
  std::map<io::GnssSystem, std::vector<const SimSatellite*>> by_system;
  for (const auto& s : sky) by_system[s.sat.system].push_back(&s);

  Result result;
  result.b_enu_m = b_enu_m;
  std::vector<double> integers;
  // Per-row SD sigmas, kept to build the covariance after all rows exist.
  struct Block {
    int first_row;
    int num_rows;
    double ref_var_cycles2;
    double ref_code_var_m2;
  };
  std::vector<Block> blocks;
  std::vector<double> row_var_cycles2, row_code_var_m2;
  int group = 0;
  for (auto& [system, sats] : by_system) {
    if (sats.size() < 2) continue;
    std::sort(sats.begin(), sats.end(), [](const SimSatellite* a, const SimSatellite* b) {
      return a->elevation_rad > b->elevation_rad;
    });
    const SimSatellite& ref = *sats.front();
    const Eigen::Vector3d e_ref = WrappedPhaseCost::Direction(ref.azimuth_rad, ref.elevation_rad);
    for (const auto& carrier : options.carriers) {
      // GLONASS G1/G2: each satellite's own channel (FDMA).
      const bool fdma = system == io::GnssSystem::kGlonass &&
                        (carrier.signal.band == '1' || carrier.signal.band == '2');
      auto wavelength = [&](const SimSatellite& s) {
        return fdma ? *io::Wavelength_m(system, carrier.signal.band, s.glonass_k)
                    : carrier.wavelength_m;
      };
      const double lambda_ref = wavelength(ref);
      // SD noise of every satellite on this carrier, drawn once (the
      // reference's SD noise is shared by all rows of the group).
      auto sd_sigma_m = [&](double sigma0_m, double el) {
        return std::sqrt(2.0) * sigma0_m / std::sin(el);
      };
      const double ref_sd_sigma_m = sd_sigma_m(options.phase_sigma_m, ref.elevation_rad);
      const double ref_sd_code_sigma_m = sd_sigma_m(options.code_sigma_m, ref.elevation_rad);
      const double ref_noise_m = options.add_noise ? ref_sd_sigma_m * gauss(rng) : 0.0;
      const double ref_code_noise_m =
          options.add_noise && options.code_sigma_m > 0 ? ref_sd_code_sigma_m * gauss(rng) : 0.0;
      Block block{result.system.NumRows(), 0, std::pow(ref_sd_sigma_m / lambda_ref, 2),
                  ref_sd_code_sigma_m * ref_sd_code_sigma_m};
      for (std::size_t k = 1; k < sats.size(); ++k) {
        const SimSatellite& s = *sats[k];
        const Eigen::Vector3d e = WrappedPhaseCost::Direction(s.azimuth_rad, s.elevation_rad);
        const double lambda = wavelength(s);
        DdRow row;
        row.sat = s.sat;
        row.ref = ref.sat;
        row.signal = carrier.signal;
        row.wavelength_m = lambda;
        row.ref_wavelength_m = lambda_ref;
        row.h_enu_cpm = -(e - e_ref) / lambda;
        row.elevation_rad = s.elevation_rad;
        row.ref_elevation_rad = ref.elevation_rad;
        row.group = group;
        const double sigma_m = sd_sigma_m(options.phase_sigma_m, s.elevation_rad);
        const double code_sigma_m = sd_sigma_m(options.code_sigma_m, s.elevation_rad);
        const double noise_m = options.add_noise ? sigma_m * gauss(rng) : 0.0;
        const int n = integer(rng);
        row.dd_cycles = row.h_enu_cpm.dot(b_enu_m) + n + (noise_m - ref_noise_m) / lambda;
        if (options.code_sigma_m > 0) {
          const double code_noise_m = options.add_noise ? code_sigma_m * gauss(rng) : 0.0;
          row.dd_code_m = lambda * row.h_enu_cpm.dot(b_enu_m) + code_noise_m - ref_code_noise_m;
        }
        result.system.rows.push_back(row);
        integers.push_back(n);
        row_var_cycles2.push_back(std::pow(sigma_m / lambda, 2));
        row_code_var_m2.push_back(code_sigma_m * code_sigma_m);
        ++block.num_rows;
      }
      blocks.push_back(block);
      ++group;
    }
  }
  const int n = result.system.NumRows();
  result.true_integers = Eigen::Map<const Eigen::VectorXd>(integers.data(), n);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd qc = Eigen::MatrixXd::Zero(n, n);
  for (const Block& b : blocks) {
    for (int i = b.first_row; i < b.first_row + b.num_rows; ++i)
      for (int j = b.first_row; j < b.first_row + b.num_rows; ++j)
        q(i, j) = b.ref_var_cycles2 * result.system.RefScale(i) * result.system.RefScale(j);
    qc.block(b.first_row, b.first_row, b.num_rows, b.num_rows).setConstant(b.ref_code_var_m2);
  }
  for (int i = 0; i < n; ++i) {
    q(i, i) += row_var_cycles2[i];
    qc(i, i) += row_code_var_m2[i];
  }
  result.system.covariance_cycles2 = q;
  if (options.code_sigma_m > 0) result.system.code_covariance_m2 = qc;
  return result;
}

}  // namespace dualheading::solver
