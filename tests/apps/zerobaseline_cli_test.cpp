// `dualheading zerobaseline` on a real log split to itself (all DDs integer)
// and on a copy with one satellite's phase shifted by half a cycle.
#include <gtest/gtest.h>

#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/rinex/rinex_obs_writer.h"
#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading {
namespace {

const std::string kDir = test::DataPath("real/septentrio_static_1m/");

TEST(ZeroBaselineCli, SameLogTwiceIsAllIntegers) {
  const test::CliRun run = test::RunCli("zerobaseline --a " + kDir + "base.obs --b " + kDir +
                                        "base.obs --nav " + kDir + "base.nav");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("differenced 301"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("all double differences are integers"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("G 1C"), std::string::npos) << run.out;
}

TEST(ZeroBaselineCli, HalfCycleShiftIsReported) {
  io::RinexObsReader reader(kDir + "base.obs");
  const std::string shifted = test::TmpPath("zb_shifted.obs");
  {
    io::RinexObsWriter writer(shifted, reader.header());
    io::ObsEpoch epoch;
    while (reader.Next(&epoch)) {
      for (io::SatObs& sat : epoch.sats) {
        if (sat.sat != io::SatId{io::GnssSystem::kGps, 5}) continue;
        for (io::SignalObs& sig : sat.signals)
          if (sig.signal.band == '1') sig.phase_cycles += 0.5;
      }
      writer.Write(epoch);
    }
  }
  const test::CliRun run = test::RunCli("zerobaseline --a " + kDir + "base.obs --b " + shifted +
                                        " --nav " + kDir + "base.nav");
  // A failed check exits 1 (issue 13; it used to exit 0).
  EXPECT_EQ(run.exit_code, 1) << run.out;
  EXPECT_NE(run.out.find("NOT all double differences are integers"), std::string::npos) << run.out;
}

TEST(ZeroBaselineCli, MissingFileExitsTwo) {
  EXPECT_EQ(test::RunCli("zerobaseline --a /nonexistent --b " + kDir + "base.obs").exit_code, 2);
}

}  // namespace
}  // namespace dualheading
