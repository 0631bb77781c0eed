// `dualheading budget` end to end: the paper's worked example through the CLI,
// and bad arguments rejected with exit code 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "apps/popen_cli.h"

namespace dualheading {
namespace {

using test::RunCli;

TEST(BudgetCli, PaperValuesAsJson) {
  const test::CliRun r = RunCli(
      "budget --arw-mdps-rthz 1.54 --bis-dph 0.46 --duration-s 275 --speed-mps 5.8 "
      "--distance-m 505.41 --heading-sigma-deg 0.4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("sigma_pos_gyro_m").get<double>(), 0.88, 0.005);
  EXPECT_NEAR(j.at("sigma_pos_heading_m").get<double>(), 3.53, 0.005);
  EXPECT_NEAR(j.at("sigma_pos_m").get<double>(), 3.64, 0.005);
  EXPECT_NEAR(j.at("bias_instability_dph").get<double>(), 0.69, 0.005);
}

TEST(BudgetCli, DefaultsAreThePaperAndTextOutputNamesTheTerms) {
  const test::CliRun r = RunCli("budget");
  ASSERT_EQ(r.exit_code, 0);
  const auto pos = r.out.find("sigma_pos_m ");
  ASSERT_NE(pos, std::string::npos) << r.out;
  EXPECT_NEAR(std::stod(r.out.substr(pos + 12)), 3.64, 0.005) << r.out;
}

TEST(BudgetCli, ChangedInputChangesOutput) {
  const test::CliRun r = RunCli("budget --heading-sigma-deg 0 --json");
  ASSERT_EQ(r.exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j.at("sigma_pos_heading_m").get<double>(), 0.0);
  EXPECT_NEAR(j.at("sigma_pos_m").get<double>(), 0.88, 0.005);
}

TEST(BudgetCli, BadArgumentsExitTwo) {
  EXPECT_EQ(RunCli("budget --duration-s -5").exit_code, 2);
  EXPECT_EQ(RunCli("budget --speed-mps abc").exit_code, 2);
  EXPECT_EQ(RunCli("budget --no-such-flag 1").exit_code, 2);
}

}  // namespace
}  // namespace dualheading
