// `dualheading info`: placeholder until the RINEX reader lands.
#include "apps/commands.h"

namespace dualheading::apps {
void RegisterInfo(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("info", "Describe observation logs");
  cmd->callback([&exit_code] { exit_code = kExitRuntime; });
}
}  // namespace dualheading::apps
