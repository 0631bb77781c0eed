// Tests of solver::HeadingPipeline, the library's entry point, directly on the
// bundled real pair (two Septentrio mosaic-X5, 0.9902 m, 301 epochs at 1 Hz;
// reference heading 193.028 deg, pitch 0.555 deg from the antennas' RTK
// positions): fixed count and RMSE against the README table, continuous vs
// instantaneous, a missing rover epoch, an epoch with too few satellites; the
// Options' defaults and checks.
#include "dualheading/solver/heading/heading_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/solver/gnss/epoch_pairer.h"
#include "test_paths.h"

namespace dualheading::solver {
namespace {

constexpr double kTruthHeadingDeg = 193.028;
constexpr double kTruthPitchDeg = 0.555;

struct Pair {
  io::ObsEpoch base;
  std::optional<io::ObsEpoch> rover;
};

// Ephemerides and the paired epochs, read once for every test.
class HeadingPipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ephemeris_ = new EphemerisStore;
    ephemeris_->Add(io::ReadRinexNav(test::DataPath("real/septentrio_static_1m/base.nav")));
    io::RinexObsReader base(test::DataPath("real/septentrio_static_1m/base.obs"));
    io::RinexObsReader rover(test::DataPath("real/septentrio_static_1m/rover.obs"));
    EpochPairer pairer(base, rover);
    pairs_ = new std::vector<Pair>;
    Pair p;
    while (pairer.Next(&p.base, &p.rover)) pairs_->push_back(p);
  }
  static void TearDownTestSuite() {
    delete ephemeris_;
    delete pairs_;
  }

  // The CLI's default systems (GECJ, all bands) and the measured length.
  static HeadingPipeline::Options Defaults(HeadingMode mode) {
    HeadingPipeline::Options o;
    o.mode = mode;
    o.dd.systems = {io::GnssSystem::kGps, io::GnssSystem::kGalileo, io::GnssSystem::kBeidou,
                    io::GnssSystem::kQzss};
    o.spp.systems = o.dd.systems;
    o.heading.baseline_length_m = 0.9902;
    return o;
  }

  struct Run {
    std::vector<HeadingPipeline::Result> results;
    int fixed = 0, searched = 0;
    double heading_sq = 0.0, pitch_sq = 0.0, worst_deg = 0.0;
    double HeadingRmse() const { return std::sqrt(heading_sq / fixed); }
    double PitchRmse() const { return std::sqrt(pitch_sq / fixed); }
  };

  static Run RunAll(const HeadingPipeline::Options& options) {
    HeadingPipeline pipeline(options, *ephemeris_);
    Run run;
    for (const Pair& p : *pairs_) {
      run.results.push_back(pipeline.Process(p.base, p.rover ? &*p.rover : nullptr));
      const auto& r = run.results.back();
      if (r.tracker_summary.searched) ++run.searched;
      if (r.fix.status != FixStatus::kFixed) continue;
      ++run.fixed;
      const double e = io::AngleDiff_deg(r.fix.heading_deg, kTruthHeadingDeg);
      run.heading_sq += e * e;
      run.worst_deg = std::max(run.worst_deg, std::abs(e));
      const double ep = r.fix.pitch_deg - kTruthPitchDeg;
      run.pitch_sq += ep * ep;
    }
    return run;
  }

  static EphemerisStore* ephemeris_;
  static std::vector<Pair>* pairs_;
};

EphemerisStore* HeadingPipelineTest::ephemeris_ = nullptr;
std::vector<Pair>* HeadingPipelineTest::pairs_ = nullptr;

TEST_F(HeadingPipelineTest, AllEpochsPaired) {
  ASSERT_EQ(pairs_->size(), 301u);
  for (const Pair& p : *pairs_) EXPECT_TRUE(p.rover.has_value()) << p.base.time.ToString();
}

// README table, continuous GECJ all: 301/301 fixed, heading RMSE 0.039 deg,
// pitch RMSE 0.066 deg.
TEST_F(HeadingPipelineTest, ContinuousFixesEveryEpochWithinTheReadmeRmse) {
  const Run run = RunAll(Defaults(HeadingMode::kContinuous));
  EXPECT_EQ(run.fixed, 301);
  EXPECT_LT(run.HeadingRmse(), 0.0395);
  EXPECT_LT(run.PitchRmse(), 0.0665);
  EXPECT_LT(run.worst_deg, 0.5);  // no wrong integers
  for (const auto& r : run.results) {
    EXPECT_EQ(r.fix.reason, FixReason::kNone);
    EXPECT_TRUE(r.message.empty()) << r.message;
    EXPECT_NEAR(r.fix.length_m, 0.9902, 0.01);
  }
}

// README table, instantaneous G single: 301/301, heading RMSE 0.066 deg.
TEST_F(HeadingPipelineTest, InstantaneousGpsL1MatchesTheReadmeRow) {
  HeadingPipeline::Options o = Defaults(HeadingMode::kInstantaneous);
  o.dd.systems = {io::GnssSystem::kGps};
  o.spp.systems = o.dd.systems;
  o.dd.bands[io::GnssSystem::kGps] = "1";
  const Run run = RunAll(o);
  EXPECT_EQ(run.fixed, 301);
  EXPECT_LT(run.HeadingRmse(), 0.0665);
  EXPECT_LT(run.PitchRmse(), 0.1295);
  EXPECT_LT(run.worst_deg, 1.0);
}

// Continuous keeps the integers of its first search and only refines; every
// instantaneous epoch is a search of its own. Both fix every epoch, and on a
// static pair they agree to well within their sigma.
TEST_F(HeadingPipelineTest, ContinuousSearchesRarelyAndAgreesWithInstantaneous) {
  const Run cont = RunAll(Defaults(HeadingMode::kContinuous));
  const Run inst = RunAll(Defaults(HeadingMode::kInstantaneous));
  ASSERT_EQ(cont.results.size(), inst.results.size());
  EXPECT_GE(cont.searched, 1);
  EXPECT_LE(cont.searched, 5);
  EXPECT_EQ(inst.searched, 0);  // no tracker in instantaneous mode
  EXPECT_EQ(inst.fixed, 301);
  int differ = 0;
  for (std::size_t i = 0; i < cont.results.size(); ++i) {
    const auto& c = cont.results[i].fix;
    const auto& s = inst.results[i].fix;
    ASSERT_EQ(c.status, FixStatus::kFixed);
    ASSERT_EQ(s.status, FixStatus::kFixed);
    const double d = std::abs(io::AngleDiff_deg(c.heading_deg, s.heading_deg));
    EXPECT_LT(d, std::sqrt(c.covariance_deg2(0, 0))) << i;
    differ += d > 0.0;
  }
  // The tracker's held fit is its own estimate, not a replay of the search.
  EXPECT_GT(differ, 0);
}

// A base epoch without its rover partner: none, no_rover_epoch, and the
// tracker carries on at the next paired epoch.
TEST_F(HeadingPipelineTest, MissingRoverEpochGivesNoneWithReason) {
  HeadingPipeline pipeline(Defaults(HeadingMode::kContinuous), *ephemeris_);
  const auto& p = *pairs_;
  ASSERT_EQ(pipeline.Process(p[0].base, &*p[0].rover).fix.status, FixStatus::kFixed);
  const auto missing = pipeline.Process(p[1].base, nullptr);
  EXPECT_EQ(missing.fix.status, FixStatus::kNone);
  EXPECT_EQ(missing.fix.reason, FixReason::kNoRoverEpoch);
  EXPECT_EQ(ToString(missing.fix.reason), "no_rover_epoch");
  EXPECT_FALSE(missing.message.empty());
  EXPECT_EQ(missing.fix.time, p[1].base.time);
  const auto next = pipeline.Process(p[2].base, &*p[2].rover);
  EXPECT_EQ(next.fix.status, FixStatus::kFixed);
  EXPECT_LT(std::abs(io::AngleDiff_deg(next.fix.heading_deg, kTruthHeadingDeg)), 0.5);
}

// An epoch whose rover sees only two GPS satellites: too few for its clock
// fit and for the double differences, so none with a reason, never a heading
// (three satellites of three systems still gave a float).
TEST_F(HeadingPipelineTest, TooFewSatellitesGivesNoneWithReason) {
  for (HeadingMode mode : {HeadingMode::kInstantaneous, HeadingMode::kContinuous}) {
    HeadingPipeline pipeline(Defaults(mode), *ephemeris_);
    const auto& p = (*pairs_)[10];
    io::ObsEpoch rover = *p.rover;
    rover.sats.erase(
        std::remove_if(rover.sats.begin(), rover.sats.end(),
                       [](const io::SatObs& o) { return o.sat.system != io::GnssSystem::kGps; }),
        rover.sats.end());
    ASSERT_GE(rover.sats.size(), 2u);
    rover.sats.resize(2);
    const auto r = pipeline.Process(p.base, &rover);
    EXPECT_EQ(r.fix.status, FixStatus::kNone);
    EXPECT_NE(r.fix.reason, FixReason::kNone);
    EXPECT_FALSE(r.message.empty());
    // The rover's clock fit (one satellite above the mask) or the DD rows
    // run short first; either way the message says so.
    EXPECT_TRUE(r.fix.reason == FixReason::kSppFailed ||
                r.fix.reason == FixReason::kTooFewSatellites)
        << ToString(r.fix.reason) << ": " << r.message;
    EXPECT_NE(r.message.find("too few"), std::string::npos) << r.message;
  }
}

// The defaults are the CLI's (continuous mode); IsValid names the part that is wrong.
TEST(HeadingPipelineOptions, DefaultModeIsTheClisContinuous) {
  const HeadingPipeline::Options o;
  EXPECT_EQ(o.mode, HeadingMode::kContinuous);
  EXPECT_EQ(ToString(o.mode), "continuous");
  EXPECT_EQ(ToString(HeadingMode::kInstantaneous), "instantaneous");
}

TEST(HeadingPipelineOptions, IsValidNamesThePart) {
  HeadingPipeline::Options o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));  // the baseline length is required
  EXPECT_EQ(why, "heading: baseline_length_m must be > 0");
  o.heading.baseline_length_m = 1.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.tracker.min_held_rows = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "tracker: min_held_rows must be >= 3");
  o.tracker.min_held_rows = 4;
  o.spp.systems.clear();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "spp: systems is empty");
  o.spp = SppSolver::Options();
  o.dd.phase_sigma_m = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "dd: phase_sigma_m and code_sigma_m must be > 0");
  EXPECT_FALSE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace dualheading::solver
