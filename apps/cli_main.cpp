// RunCommandLine: the argument parsing and error reporting that every
// dualheading program shares.
#include <exception>
#include <iostream>
#include <string>

#include "apps/commands.h"

namespace dualheading::apps {

int RunCommandLine(int argc, char** argv, std::initializer_list<RegisterFunction> commands) {
  CLI::App app{"dualheading: absolute heading from two GNSS antennas on one rigid mount"};
  // dualheading-plot answers as `dualheading plot`, the name the user typed.
  app.name("dualheading");
  app.set_version_flag("--version", std::string("dualheading ") + DUALHEADING_VERSION);
  app.require_subcommand(1);
  int exit_code = kExitOk;
  for (const RegisterFunction add : commands) add(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "dualheading: " << e.what() << "\n";
    return kExitRuntime;
  }
  return exit_code;
}

}  // namespace dualheading::apps
