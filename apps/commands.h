// Subcommands of the dualheading CLI. Each Register* adds its subcommand to
// the app; the callback sets the process exit code through `exit_code`.
#pragma once

#include <CLI/CLI.hpp>
#include <initializer_list>

namespace dualheading::apps {

// Exit codes: 0 ok, 1 runtime failure, 2 bad usage or unreadable input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;

void RegisterInfo(CLI::App& app, int& exit_code);
void RegisterSolve(CLI::App& app, int& exit_code);
void RegisterZeroBaseline(CLI::App& app, int& exit_code);
void RegisterBudget(CLI::App& app, int& exit_code);
void RegisterAllan(CLI::App& app, int& exit_code);
void RegisterFuse(CLI::App& app, int& exit_code);
void RegisterCalibrateWheels(CLI::App& app, int& exit_code);
void RegisterCalibrateBaseline(CLI::App& app, int& exit_code);
void RegisterCalibrateMount(CLI::App& app, int& exit_code);
void RegisterSimulate(CLI::App& app, int& exit_code);
// The figures; lives in the dualheading-plot program (cmd_plot.cpp).
void RegisterPlot(CLI::App& app, int& exit_code);
// In dualheading: a `plot` that runs dualheading-plot (plot_forward.cpp).
void RegisterPlotForward(CLI::App& app, int& exit_code);

using RegisterFunction = void (*)(CLI::App& app, int& exit_code);
// Parses the command line into the subcommands `commands` register, runs the
// chosen one and returns the process exit code (cli_main.cpp).
int RunCommandLine(int argc, char** argv, std::initializer_list<RegisterFunction> commands);

}  // namespace dualheading::apps
