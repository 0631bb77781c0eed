// RegisterPlotForward: `dualheading plot ...` runs `dualheading-plot plot ...`
// from the directory of the running program. The figures need cairo, and its
// 18 shared libraries cost every start of the CLI ~6 ms of dynamic loading
// (a fifth of a 300-epoch `solve`) when linked in; one exec costs only `plot`.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "apps/commands.h"

namespace dualheading::apps {
namespace {

int ExecPlot(const std::vector<std::string>& args) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    std::cerr << "dualheading plot: cannot locate this program (/proc/self/exe): "
              << error.message() << "\n";
    return kExitRuntime;
  }
  const std::string program = (self.parent_path() / "dualheading-plot").string();
  std::vector<std::string> words{program, "plot"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(words.size() + 1);
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  std::cout.flush();
  execv(program.c_str(), argv.data());
  std::cerr << "dualheading plot: cannot run " << program << ": " << std::strerror(errno) << "\n";
  return kExitRuntime;
}

}  // namespace

void RegisterPlotForward(CLI::App& app, int& exit_code) {
  auto* plot = app.add_subcommand("plot", "Figures (PNG or SVG) of solutions and diagnostics");
  // Every word after `plot`, --help included, is dualheading-plot's to parse.
  plot->prefix_command();
  plot->set_help_flag();
  plot->callback([plot, &exit_code] { exit_code = ExecPlot(plot->remaining()); });
}

}  // namespace dualheading::apps
