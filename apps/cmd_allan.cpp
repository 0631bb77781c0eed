// `dualheading allan`: Allan deviation of each gyro axis of an IMU CSV, with
// angle random walk [mdps/sqrt(Hz)] and bias instability [deg/h] read off.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/nav/sensors/allan_deviation.h"
#include "dualheading/nav/sensors/sample_spacing.h"

namespace dualheading::apps {
namespace {

struct AllanArgs {
  std::string imu_path;
  bool json = false;
  bool curve = false;
};

int RunAllan(const AllanArgs& args) {
  io::WarningLog warnings;
  std::vector<io::ImuSample> imu;
  try {
    imu = io::ImuCsv::Read(args.imu_path, &warnings);
  } catch (const io::ParseError& e) {
    std::cerr << "dualheading allan: " << e.what() << "\n";
    return kExitUsage;
  }
  for (const auto& m : warnings.messages()) std::cerr << "warning: " << m << "\n";
  if (imu.size() < 100) {
    std::cerr << "dualheading allan: need at least 100 IMU samples, got " << imu.size() << "\n";
    return kExitRuntime;
  }
  // The sample period is the median spacing; gaps would bias the curve, so
  // say how many there are.
  const double tau0_s = nav::MedianSpacing_s(imu);
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < imu.size(); ++i)
    if (imu[i].time_s - imu[i - 1].time_s > 1.5 * tau0_s) ++gaps;
  if (gaps > 0)
    std::cerr << "warning: " << gaps << " gaps longer than 1.5 sample periods; the curve "
              << "treats samples as evenly spaced\n";

  nlohmann::json j;
  j["imu"] = args.imu_path;
  j["samples"] = imu.size();
  j["tau0_s"] = tau0_s;
  j["warnings"] = warnings.count();
  const bool table = !args.json && !args.curve;
  // --curve without --json: one CSV (tau_s, then a column per axis) that
  // `plot allan` reads; the noise terms go to stderr.
  std::FILE* text = table ? stdout : stderr;
  std::vector<std::vector<double>> curves_dph;
  std::vector<double> curve_tau_s;
  if (!args.json)
    std::fprintf(text, "%zu samples, tau0 %.6f s, %zu warnings\n%-5s %14s %10s %10s %10s  %s\n",
                 imu.size(), tau0_s, warnings.count(), "axis", "arw_mdps_rthz", "bis_dph", "B_dph",
                 "tau_min_s", "notes");
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> rates_dps(imu.size());
    for (std::size_t i = 0; i < imu.size(); ++i)
      rates_dps[i] = imu[i].gyro_radps[a] * io::kRadToDeg;
    const auto curve = nav::AllanDeviation::Compute(rates_dps, tau0_s);
    const auto fit = nav::AllanDeviation::Fit(curve);
    const double arw_mdps_rthz = fit.arw * 1e3;
    const double bis_dph = fit.bis * 3600.0;
    const double b_dph = fit.bias_instability * 3600.0;
    if (args.json) {
      nlohmann::json ax;
      ax["arw_mdps_rthz"] = arw_mdps_rthz;
      ax["arw_found"] = fit.arw_found;
      ax["bis_dph"] = bis_dph;
      ax["bias_instability_dph"] = b_dph;
      ax["minimum_found"] = fit.minimum_found;
      ax["tau_at_minimum_s"] = fit.tau_at_minimum_s;
      ax["message"] = fit.message;
      if (args.curve) {
        ax["tau_s"] = curve.tau_s;
        std::vector<double> adev_dph(curve.adev.size());
        for (std::size_t i = 0; i < adev_dph.size(); ++i) adev_dph[i] = curve.adev[i] * 3600.0;
        ax["adev_dph"] = adev_dph;
      }
      j[axes[a]] = ax;
    } else {
      std::fprintf(text, "%-5s %14.4f %10.4f %10.4f %10.1f  %s\n", axes[a], arw_mdps_rthz, bis_dph,
                   b_dph, fit.tau_at_minimum_s, fit.message.c_str());
      if (args.curve) {
        // Every axis has the same sample count and tau0, hence the same taus.
        curve_tau_s = curve.tau_s;
        curves_dph.emplace_back();
        for (double adev : curve.adev) curves_dph.back().push_back(adev * 3600.0);
      }
    }
  }
  if (args.json) std::cout << j.dump(2) << "\n";
  if (!args.json && args.curve) {
    std::printf("tau_s,x_adev_dph,y_adev_dph,z_adev_dph\n");
    for (std::size_t i = 0; i < curve_tau_s.size(); ++i) {
      std::printf("%.6g", curve_tau_s[i]);
      for (const auto& c : curves_dph) std::printf(",%.6g", i < c.size() ? c[i] : NAN);
      std::printf("\n");
    }
  }
  return kExitOk;
}

}  // namespace

void RegisterAllan(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<AllanArgs>();
  auto* cmd = app.add_subcommand("allan", "Allan deviation and gyro noise terms of an IMU CSV");
  cmd->add_option("--imu", args->imu_path, "IMU CSV (time_s,gyro_*_dps|radps,accel_*_mps2)")
      ->required();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->add_flag("--curve", args->curve,
                "Print the curves: with --json in each axis (tau_s, adev_dph), else as CSV "
                "(tau_s,x_adev_dph,y_adev_dph,z_adev_dph; the noise terms then go to stderr); "
                "`plot allan` reads both");
  cmd->callback([args, &exit_code] { exit_code = RunAllan(*args); });
}

}  // namespace dualheading::apps
