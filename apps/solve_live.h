// `solve --live`: headings from two receivers' streams (growing files, FIFOs,
// tcp://host:port) written one line per base epoch as soon as both epochs
// are in, with the latency of each line.
#pragma once

#include <string>

#include "io/heading_writer.h"
#include "solver/ephemeris_store.h"
#include "solver/heading_pipeline.h"

namespace dualheading::apps {

struct LiveSolveOptions {
  // Wall time [s] a base epoch waits for the rover's; then it is written
  // with status none and pairing goes on (a stalled stream).
  double partner_timeout_s = 1.0;
  // End when no epoch arrived from either stream for this long [s]; 0 =
  // only at the end of the base stream (FIFO writer or TCP server closed).
  // Growing regular files never end by themselves.
  double idle_exit_s = 0.0;
  // Regular files: how often to look for growth [s].
  double poll_interval_s = 0.01;
  bool quiet = false;
};

// Runs until the base stream ends (or idles out) and returns the exit code.
// The output gets a latency_ms column/field (not in NMEA): wall time from
// when the later of the two epochs arrived (or the partner timeout expired)
// to when its line was written.
int RunLiveSolve(const std::string& base, const std::string& rover,
                 const solver::HeadingPipeline::Options& options, solver::EphemerisStore* ephemeris,
                 const std::string& output, io::HeadingFormat format, const LiveSolveOptions& live);

}  // namespace dualheading::apps
