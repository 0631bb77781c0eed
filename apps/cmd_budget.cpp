// `dualheading budget`: the paper's position error budget of gyro-aided
// odometry (nav::ErrorBudget, eqs. 1-3) for given sensor and run parameters.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/commands.h"
#include "nav/error_budget.h"

namespace dualheading::apps {
namespace {

struct BudgetArgs {
  nav::ErrorBudgetInput input;  // defaults are the paper's values
  bool json = false;
};

bool Valid(const nav::ErrorBudgetInput& in, std::string* why) {
  const auto bad = [why](const char* name) {
    *why = std::string(name) + " must be finite and >= 0";
    return false;
  };
  if (!std::isfinite(in.gyro.arw_mdps_rthz) || in.gyro.arw_mdps_rthz < 0)
    return bad("--arw-mdps-rthz");
  if (!std::isfinite(in.gyro.bis_dph) || in.gyro.bis_dph < 0) return bad("--bis-dph");
  if (!std::isfinite(in.duration_s) || in.duration_s < 0) return bad("--duration-s");
  if (!std::isfinite(in.speed_mps) || in.speed_mps < 0) return bad("--speed-mps");
  if (!std::isfinite(in.distance_m) || in.distance_m < 0) return bad("--distance-m");
  if (!std::isfinite(in.heading_sigma_deg) || in.heading_sigma_deg < 0)
    return bad("--heading-sigma-deg");
  return true;
}

}  // namespace

void RegisterBudget(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BudgetArgs>();
  auto* cmd = app.add_subcommand("budget", "Position error budget of gyro-aided odometry");
  nav::ErrorBudgetInput& in = args->input;
  cmd->add_option("--arw-mdps-rthz", in.gyro.arw_mdps_rthz,
                  "Gyro angle random walk N [mdps/sqrt(Hz)]")
      ->capture_default_str();
  cmd->add_option("--bis-dph", in.gyro.bis_dph, "Gyro bias instability (Allan minimum) [deg/h]")
      ->capture_default_str();
  cmd->add_option("--duration-s", in.duration_s, "Run duration t [s]")->capture_default_str();
  cmd->add_option("--speed-mps", in.speed_mps, "Mean speed [m/s]")->capture_default_str();
  cmd->add_option("--distance-m", in.distance_m, "Distance |u| from the start [m]")
      ->capture_default_str();
  cmd->add_option("--heading-sigma-deg", in.heading_sigma_deg, "Initial heading sigma [deg]")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->callback([args, &exit_code] {
    std::string why;
    if (!Valid(args->input, &why)) {
      std::cerr << "dualheading budget: " << why << "\n";
      exit_code = kExitUsage;
      return;
    }
    const nav::ErrorBudget b = nav::ErrorBudget::Compute(args->input);
    if (args->json) {
      nlohmann::json j;
      j["sigma_pos_gyro_m"] = b.sigma_pos_gyro_m;
      j["sigma_pos_heading_m"] = b.sigma_pos_heading_m;
      j["sigma_pos_m"] = b.sigma_pos_m;
      j["bias_instability_dph"] = b.bias_instability_dph;
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("sigma_pos_gyro_m     %.4f\n", b.sigma_pos_gyro_m);
      std::printf("sigma_pos_heading_m  %.4f\n", b.sigma_pos_heading_m);
      std::printf("sigma_pos_m          %.4f\n", b.sigma_pos_m);
      std::printf("bias_instability_dph %.4f\n", b.bias_instability_dph);
    }
    exit_code = kExitOk;
  });
}

}  // namespace dualheading::apps
