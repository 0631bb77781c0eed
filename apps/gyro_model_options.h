// The command-line options of nav::GyroModel, one set for `fuse` and
// `solve --imu` so that both read an IMU file the same way.
#pragma once

#include <CLI/CLI.hpp>

#include "dualheading/nav/sensors/gyro_model.h"

namespace dualheading::apps {

// Adds --gyro-arw-mdps-rthz, --gyro-bis-dph, --gyro-bias-correlation-s,
// --gyro-turn-on-bias-sigma-dps, --gyro-z-up/--gyro-z-down and --gyro-stamp
// to `cmd`, writing into `model` (whose values are the defaults shown).
// `help_prefix` starts each help text (e.g. "--imu: "); `needs`, if given,
// is an option every gyro option requires. Returns the --gyro-stamp option.
CLI::Option* AddGyroModelOptions(CLI::App* cmd, nav::GyroModel* model, const char* help_prefix,
                                 CLI::Option* needs = nullptr);

}  // namespace dualheading::apps
