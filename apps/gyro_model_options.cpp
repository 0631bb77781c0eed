// AddGyroModelOptions: the GyroModel fields as CLI11 options with ranges.
#include "apps/gyro_model_options.h"

#include <map>
#include <string>

#include "apps/option_checks.h"

namespace dualheading::apps {

CLI::Option* AddGyroModelOptions(CLI::App* cmd, nav::GyroModel* model, const char* help_prefix,
                                 CLI::Option* needs) {
  const std::string p = help_prefix;
  const auto need = [needs](CLI::Option* o) { return needs != nullptr ? o->needs(needs) : o; };
  need(cmd->add_option("--gyro-arw-mdps-rthz,--arw-mdps-rthz", model->arw_mdps_rthz,
                       p + "z-gyro angle random walk [mdeg/s/sqrt(Hz)]")
           ->check(FiniteRange(0, 1e4, "mdeg/s/sqrt(Hz)", LowerBound::kExclusive))
           ->capture_default_str());
  need(cmd->add_option("--gyro-bis-dph,--bis-dph", model->bis_dph,
                       p + "z-gyro bias instability (Allan minimum) [deg/h]")
           ->check(FiniteRange(0, 1e4, "deg/h", LowerBound::kExclusive))
           ->capture_default_str());
  need(cmd->add_option("--gyro-bias-correlation-s", model->bias_correlation_time_s,
                       p + "time the bias takes to wander by its flicker coefficient [s]")
           ->check(FiniteRange(1e-3, 1e9, "s"))
           ->capture_default_str());
  need(cmd->add_option("--gyro-turn-on-bias-sigma-dps", model->turn_on_bias_sigma_dps,
                       p + "1-sigma of the bias before a standstill or fix measures it [deg/s]")
           ->check(FiniteRange(1e-9, 100, "deg/s"))
           ->capture_default_str());
  need(cmd->add_flag("--gyro-z-up,!--gyro-z-down", model->z_up,
                     p + "body z axis up (default; x forward, y left) or down")
           ->default_str("true"));
  static const std::map<std::string, nav::GyroModel::Stamp> kStamps = {
      {"end", nav::GyroModel::Stamp::kEnd},
      {"start", nav::GyroModel::Stamp::kStart},
      {"middle", nav::GyroModel::Stamp::kMiddle}};
  // Checked as a word and kept as one (not transformed into the enum's
  // number), so that --write-config and --provenance show "start".
  const std::string stamp_help = p +
                                 "which instant of its averaging interval an IMU time_s is: end "
                                 "(default, the IMU CSV convention), start or middle";
  return need(cmd->add_option(std::string("--gyro-stamp"), stamp_help)
                  ->type_name("TEXT")
                  ->check(CLI::IsMember({"end", "start", "middle"}))
                  ->each([model](const std::string& word) { model->stamp = kStamps.at(word); })
                  ->default_str("end"));
}

}  // namespace dualheading::apps
