// --config and --write-config (apps/command_config.cpp) end to end on the
// real Septentrio pair: the written file reproduces the run byte for byte,
// the command line overrides the file, flat keys, INI files and other
// subcommands' sections are read, and every bad file is an exit-2 error
// naming the file and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "popen_cli.h"
#include "test_lines.h"
#include "test_paths.h"

namespace dualheading {
namespace {

const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPair = "solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " +
                          kDir + "base.nav --baseline-length 0.9902";

TEST(ConfigCli, WrittenConfigAloneReproducesTheRun) {
  const std::string out = test::TmpPath("config_first.csv");
  const std::string config = test::TmpPath("config_solve.toml");
  const auto first = test::RunCli(kPair + " --mode instantaneous --systems GE --quiet --output " +
                                  out + " --write-config " + config);
  ASSERT_EQ(first.exit_code, 0);
  const std::string first_csv = test::Slurp(out);
  ASSERT_GT(first_csv.size(), 1000u);
  const std::string text = test::Slurp(config);
  EXPECT_NE(text.find("[solve]"), std::string::npos) << text;
  EXPECT_NE(text.find("mode = \"instantaneous\""), std::string::npos) << text;
  EXPECT_NE(text.find("# elevation-mask-deg = 10"), std::string::npos) << text;  // a default
  // The second run overwrites `out` (written as out.partial, renamed): only
  // identical bytes pass.
  std::remove(out.c_str());
  const auto second = test::RunCli("solve --config " + config);
  ASSERT_EQ(second.exit_code, 0);
  EXPECT_EQ(test::Slurp(out), first_csv);
  // The same options in a different mode give a different file: the
  // comparison can fail.
  const auto continuous = test::RunCli(kPair + " --systems GE --quiet --output " + out);
  ASSERT_EQ(continuous.exit_code, 0);
  EXPECT_NE(test::Slurp(out), first_csv);
}

TEST(ConfigCli, CommandLineOverridesTheFile) {
  const std::string config =
      test::WriteTmpFile("override.toml", "[solve]\nbase = \"" + kDir + "base.obs\"\nrover = \"" +
                                              kDir + "rover.obs\"\nnav = \"" + kDir +
                                              "base.nav\"\nbaseline-length = 0.9902\n"
                                              "format = \"jsonl\"\nquiet = true\n");
  const auto jsonl = test::RunCli("solve --config " + config);
  ASSERT_EQ(jsonl.exit_code, 0);
  EXPECT_EQ(jsonl.out.rfind("{\"gps_week\":2320", 0), 0u) << jsonl.out.substr(0, 80);
  const auto csv = test::RunCli("solve --config " + config + " --format csv");
  ASSERT_EQ(csv.exit_code, 0);
  EXPECT_EQ(csv.out.rfind("gps_week,tow_s,", 0), 0u) << csv.out.substr(0, 80);
}

TEST(ConfigCli, FlatKeysIniAndOtherSectionsAreRead) {
  // No section: the keys belong to the subcommand that runs; a [fuse]
  // section in the same file is left to fuse.
  const std::string flat = test::WriteTmpFile(
      "flat.toml", "# shared by two commands\nbase = \"" + kDir + "base.obs\"\nrover = \"" + kDir +
                       "rover.obs\"\nnav = \"" + kDir +
                       "base.nav\"\nbaseline-length = 0.9902\nquiet\n[fuse]\nstep-s = 0.1\n");
  const auto run = test::RunCli("solve --config " + flat + " --end 2320:116409");
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(test::ReadLines(flat).size(), 8u);
  EXPECT_EQ(std::count(run.out.begin(), run.out.end(), '\n'), 11) << run.out;  // header + 10
  const std::string ini =
      test::WriteTmpFile("solve.ini", "; INI comment\n[solve]\nbase=" + kDir +
                                          "base.obs\nrover=" + kDir + "rover.obs\nnav=" + kDir +
                                          "base.nav\nbaseline-length=0.9902\nquiet=true\n"
                                          "end=2320:116404\n");
  const auto ini_run = test::RunCli("solve --config " + ini);
  ASSERT_EQ(ini_run.exit_code, 0);
  EXPECT_EQ(std::count(ini_run.out.begin(), ini_run.out.end(), '\n'), 6) << ini_run.out;
}

TEST(ConfigCli, BadFilesNameTheFileAndTheKey) {
  struct Case {
    const char* name;
    std::string text;
    std::string expected;  // in the message, after the file name
  };
  const std::vector<Case> cases = {
      {"unknown.toml", "[solve]\nbogus-option = 3\n", "key 'bogus-option' is no option"},
      {"range.toml", "phase-sigma-m = 1e308\n", "key 'phase-sigma-m': --phase-sigma-m: "},
      {"number.toml", "elevation-mask-deg = ten\n", "key 'elevation-mask-deg'"},
      {"member.toml", "mode = \"sometimes\"\n", "key 'mode'"},
      {"twice.toml", "systems = \"G\"\nsystems = \"E\"\n", "key 'systems'"},
      {"section.toml", "[solver]\nsystems = \"G\"\n", "section [solver]"},
      {"config.toml", "write-config = \"x.toml\"\n", "key 'write-config' cannot be set"},
      {"flag.toml", "quiet = maybe\n", "key 'quiet'"},
  };
  for (const auto& c : cases) {
    const std::string path = test::WriteTmpFile(c.name, c.text);
    const auto run = test::RunCliCapturingStderr(kPair + " --output - --config " + path);
    EXPECT_EQ(run.exit_code, 2) << c.name << ": " << run.err;
    EXPECT_NE(run.err.find(path + ": " + c.expected), std::string::npos)
        << c.name << ": " << run.err;
    EXPECT_TRUE(run.out.empty()) << c.name;
  }
  // Bounded: an endless "file" is refused after 1 MiB.
  const auto zero = test::RunCliCapturingStderr(kPair + " --output - --config /dev/zero");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("/dev/zero: larger than 1 MiB"), std::string::npos) << zero.err;
  const auto missing = test::RunCliCapturingStderr(kPair + " --config /nonexistent/x.toml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--config"), std::string::npos) << missing.err;
}

TEST(ConfigCli, WriteConfigNeverReplacesAnInput) {
  const std::string copy = test::TmpPath("base_copy.obs");
  { std::ofstream(copy) << test::Slurp(kDir + "base.obs"); }
  const std::string before = test::Slurp(copy);
  const auto run = test::RunCliCapturingStderr(
      "solve --base " + copy + " --rover " + kDir + "rover.obs --nav " + kDir +
      "base.nav --baseline-length 0.9902 --output - --write-config " + copy);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("same file as the input"), std::string::npos) << run.err;
  EXPECT_EQ(test::Slurp(copy), before);
}

TEST(ConfigCli, EveryRunnableSubcommandTakesConfig) {
  for (const char* command :
       {"info", "solve", "zerobaseline", "budget", "allan", "fuse", "calibrate-wheels",
        "calibrate-baseline", "simulate", "plot heading", "plot allan"}) {
    const auto help = test::RunCli(std::string(command) + " --help");
    EXPECT_NE(help.out.find("--config"), std::string::npos) << command;
    EXPECT_NE(help.out.find("--write-config"), std::string::npos) << command;
  }
}

}  // namespace
}  // namespace dualheading
