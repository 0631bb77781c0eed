// --provenance (apps/provenance.cpp): `solve --output X --provenance` leaves
// X unchanged and writes X.json with the version, the command line, the
// options, every input with its size, and the run's times; without an
// output file it is a usage error.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dualheading/io/sha256.h"
#include "popen_cli.h"
#include "test_lines.h"
#include "test_paths.h"

namespace dualheading {
namespace {

const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPair = "solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " +
                          kDir + "base.nav --baseline-length 0.9902 --end 2320:116420 --quiet";

TEST(ProvenanceCli, SidecarRecordsVersionOptionsAndInputs) {
  const std::string plain = test::TmpPath("prov_plain.csv");
  const std::string out = test::TmpPath("prov.csv");
  ASSERT_EQ(test::RunCli(kPair + " --output " + plain).exit_code, 0);
  ASSERT_EQ(test::RunCli(kPair + " --systems GE --output " + out + " --provenance").exit_code, 0);
  EXPECT_FALSE(test::Exists(plain + ".json"));  // opt-in
  const auto j = nlohmann::json::parse(test::Slurp(out + ".json"));
  EXPECT_EQ(j["program"], "dualheading");
  EXPECT_FALSE(j["version"].get<std::string>().empty());
  EXPECT_EQ(j["command"], "solve");
  EXPECT_EQ(j["command_line"][1], "solve");
  EXPECT_EQ(j["options"]["systems"], "GE");
  EXPECT_EQ(j["options"]["baseline-length"], "0.9902");
  EXPECT_EQ(j["defaults"]["elevation-mask-deg"], "10");
  EXPECT_EQ(j["output"], out);
  EXPECT_EQ(j["exit_code"], 0);
  ASSERT_EQ(j["inputs"].size(), 3u);
  for (const auto& input : j["inputs"]) {
    struct stat st {};
    ASSERT_EQ(::stat(input["path"].get<std::string>().c_str(), &st), 0) << input;
    EXPECT_EQ(input["size_bytes"].get<long long>(), st.st_size);
    EXPECT_EQ(input["modified_utc"].get<std::string>().size(), 24u) << input;
    EXPECT_EQ(input["sha256"], io::Sha256OfFile(input["path"].get<std::string>())) << input;
  }
  EXPECT_EQ(j["output_sha256"], io::Sha256OfFile(out));
  EXPECT_EQ(j["output_sha256"].get<std::string>().size(), 64u);
  EXPECT_LE(j["started_utc"].get<std::string>(), j["finished_utc"].get<std::string>());
  EXPECT_GE(j["duration_s"].get<double>(), 0.0);
  // The output itself is what a run without --provenance writes, but for the systems.
  EXPECT_EQ(test::Slurp(out).substr(0, 200).find("gps_week,tow_s"), 0u);
}

TEST(ProvenanceCli, AFailedRunDoesNotDescribeAnEarlierOutput) {
  const std::string out = test::TmpPath("prov_old.csv");
  ASSERT_EQ(test::RunCli(kPair + " --output " + out).exit_code, 0);
  const std::string before = test::Slurp(out);
  std::filesystem::last_write_time(
      out, std::filesystem::file_time_type::clock::now() - std::chrono::hours(1));
  // No epoch in this window: exit 1, the earlier output stays as it was, no sidecar.
  const auto failed = test::RunCli(kPair + " --start 2320:116410.5 --interval-s 1000 --output " +
                                   out + " --provenance");
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_EQ(test::Slurp(out), before);
  EXPECT_FALSE(test::Exists(out + ".json"));
}

TEST(ProvenanceCli, NeedsAnOutputFile) {
  const auto run = test::RunCliCapturingStderr(kPair + " --output - --provenance");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--provenance"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());
}

}  // namespace
}  // namespace dualheading
