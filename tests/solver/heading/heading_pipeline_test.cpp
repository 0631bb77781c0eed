// HeadingPipeline::Options: the defaults are the CLI's (continuous mode), and
// IsValid names the part that is wrong.
#include "dualheading/solver/heading/heading_pipeline.h"

#include <gtest/gtest.h>

#include <string>

namespace dualheading::solver {
namespace {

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
