// `dualheading budget`: the paper's position error budget of gyro-aided
// odometry (nav::ErrorBudget, eqs. 1-3) for given sensor and run parameters.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/commands.h"
#include "apps/option_checks.h"
#include "dualheading/nav/fusion/error_budget.h"

namespace dualheading::apps {
namespace {

struct BudgetArgs {
  nav::ErrorBudgetInput input;  // defaults are the paper's values
  bool json = false;
};

}  // namespace

void RegisterBudget(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BudgetArgs>();
  auto* cmd = app.add_subcommand("budget", "Position error budget of gyro-aided odometry");
  nav::ErrorBudgetInput& in = args->input;
  cmd->add_option("--gyro-arw-mdps-rthz,--arw-mdps-rthz", in.gyro.arw_mdps_rthz,
                  "Gyro angle random walk N [mdps/sqrt(Hz)]")
      ->check(FiniteRange(0, 1e4, "mdps/sqrt(Hz)"))
      ->capture_default_str();
  cmd->add_option("--gyro-bis-dph,--bis-dph", in.gyro.bis_dph,
                  "Gyro bias instability (Allan minimum) [deg/h]")
      ->check(FiniteRange(0, 1e4, "deg/h"))
      ->capture_default_str();
  cmd->add_option("--duration-s", in.duration_s, "Run duration t [s]")
      ->check(FiniteRange(0, 1e7, "s"))
      ->capture_default_str();
  cmd->add_option("--speed-mps", in.speed_mps, "Mean speed [m/s]")
      ->check(FiniteRange(0, 1000, "m/s"))
      ->capture_default_str();
  cmd->add_option("--distance-m", in.distance_m, "Distance |u| from the start [m]")
      ->check(FiniteRange(0, 1e7, "m"))
      ->capture_default_str();
  cmd->add_option("--heading-sigma-deg", in.heading_sigma_deg, "Initial heading sigma [deg]")
      ->check(FiniteRange(0, 180, "deg"))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  // Every input is range-checked by its option (option_checks.h).
  cmd->callback([args, &exit_code] {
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
