// dualheading command line: one program, one subcommand per job.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "apps/commands.h"

int main(int argc, char** argv) {
  using namespace dualheading::apps;
  CLI::App app{"dualheading: absolute heading from two GNSS antennas on one rigid mount"};
  app.set_version_flag("--version", std::string("dualheading ") + DUALHEADING_VERSION);
  app.require_subcommand(1);
  int exit_code = kExitOk;
  RegisterInfo(app, exit_code);
  RegisterSolve(app, exit_code);
  RegisterZeroBaseline(app, exit_code);
  RegisterBudget(app, exit_code);
  RegisterAllan(app, exit_code);
  RegisterFuse(app, exit_code);
  RegisterCalibrateWheels(app, exit_code);
  RegisterSimulate(app, exit_code);
  RegisterPlot(app, exit_code);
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
