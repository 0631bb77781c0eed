// `dualheading plot` hands every argument, --help included, to the sibling
// program dualheading-plot; without the sibling it fails with a message naming
// the path it looked for; and dualheading itself loads no cairo (the reason
// the figures live in their own program).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "apps/popen_cli.h"
#include "test_paths.h"

namespace dualheading::test {
namespace {

TEST(PlotForwardCli, ArgumentsAndHelpReachDualheadingPlot) {
  const CliRun help = RunCliCapturingStderr("plot --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("Usage: dualheading plot"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("solution-space"), std::string::npos) << help.out;
  // A usage error of dualheading-plot's parser comes back with its exit code.
  const CliRun bad = RunCliCapturingStderr("plot heading --input " +
                                           DataPath("real/septentrio_static_1m/base.nav") +
                                           " --output x.png --no-such-option");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--no-such-option"), std::string::npos) << bad.err;
  // Real figures through the forwarder: plot_cli_test.cpp.
}

TEST(PlotForwardCli, MissingSiblingIsAClearRuntimeError) {
  const std::filesystem::path dir = TmpPath("plot_forward_alone");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path copy = dir / "dualheading";
  std::filesystem::copy_file(CliPath(), copy);
  const CliRun run = RunProgramCapturingStderr(copy.string(), "plot heading --input x.csv");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find((dir / "dualheading-plot").string()), std::string::npos) << run.err;
  // The other subcommands do not need it.
  EXPECT_EQ(RunProgramCapturingStderr(copy.string(), "--version").exit_code, 0);
}

TEST(PlotForwardCli, OnlyDualheadingPlotLoadsCairo) {
  const std::filesystem::path plot =
      std::filesystem::path(CliPath()).parent_path() / "dualheading-plot";
  const CliRun cli = RunProgramCapturingStderr("ldd", CliPath());
  const CliRun figures = RunProgramCapturingStderr("ldd", plot.string());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  ASSERT_EQ(figures.exit_code, 0) << figures.err;
  EXPECT_EQ(cli.out.find("libcairo"), std::string::npos) << cli.out;
  EXPECT_NE(figures.out.find("libcairo"), std::string::npos) << figures.out;
}

}  // namespace
}  // namespace dualheading::test
