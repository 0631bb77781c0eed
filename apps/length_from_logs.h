// The baseline length from a receiver pair's logs: the pass over the paired
// epochs that `solve --baseline-length auto` makes before it solves and that
// `calibrate-baseline` prints (one code path, so both give the same number);
// the pass itself (ForEachPairedEpoch) for `calibrate-mount`.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "apps/log_inputs.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/io/time_window.h"
#include "dualheading/solver/heading/baseline_length_estimator.h"
#include "dualheading/solver/heading/heading_pipeline.h"

namespace dualheading::apps {

struct LengthFromLogsArgs {
  std::string base, rover;
  std::vector<std::string> nav;
  // Systems, bands, mask and noise model of the differences (its heading
  // options are not used: the length is what is sought).
  solver::HeadingPipeline::Options pipeline;
  io::TimeWindow::Options window;
  int max_epochs = 300;  // paired epochs inside the window that are differenced
};

// Calls `fn(base, rover)` for the first `max_epochs` paired epochs inside
// `window` of opened logs (ephemerides the logs carry fed to the store first).
void ForEachPairedEpoch(PairInputs* in, const io::TimeWindow& window, int max_epochs,
                        const std::function<void(const io::ObsEpoch&, const io::ObsEpoch&)>& fn);

// Differences the first max_epochs paired epochs of the logs and feeds them to
// a BaselineLengthEstimator. Throws io::ParseError naming a file that cannot
// be read; a run without any estimate returns Result::ok false with why.
solver::BaselineLengthEstimator::Result EstimateLengthFromLogs(const LengthFromLogsArgs& args,
                                                               io::WarningLog* warnings);

}  // namespace dualheading::apps
