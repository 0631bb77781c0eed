// `solve --live`: headings from two receivers' streams (growing files, FIFOs,
// tcp://host:port) written one line per base epoch as soon as both epochs
// are in, with the latency of each line.
//
// End conditions (the run never waits forever):
//  - the base stream ends: a file read without growth (never when followed),
//    a FIFO whose writer closed, a TCP server that closed (without
//    reconnect);
//  - no epoch from either stream for idle_exit_s (growing files, a FIFO
//    without a writer, a silent or reconnecting server);
//  - max_duration_s of wall time, when set.
// A stream that cannot be opened or connected, or that ends (or idles out)
// before its first epoch, is an error: a message naming it and exit 2.
// The output is written in place, not as OUT.partial, because a consumer
// follows it while it grows.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "dualheading/io/output/heading_writer.h"
#include "dualheading/nav/fusion/online_heading_filter.h"
#include "dualheading/solver/gnss/ephemeris_store.h"
#include "dualheading/solver/heading/heading_pipeline.h"

namespace dualheading::apps {

struct LiveSolveOptions {
  // Wall time [s] a base epoch waits for the rover's; then it is written
  // with status none and pairing goes on (a stalled stream).
  double partner_timeout_s = 1.0;
  // End when no epoch arrived from either stream for this long [s] (> 0):
  // the end of growing files, FIFOs without a writer and silent servers.
  double idle_exit_s = 10.0;
  // End after this long in all [s]; 0 = no limit.
  double max_duration_s = 0.0;
  // TCP: retry a refused first connection for this long [s].
  double connect_timeout_s = 5.0;
  // TCP: reconnect with back-off (io::ByteStream::Options::reconnect).
  bool reconnect = false;
  double reconnect_initial_s = 0.5, reconnect_max_s = 30.0;
  // Inputs the output must not be (io::OutputFile::CheckNotAnInput).
  std::vector<std::string> inputs;
  // Regular files: how often to look for growth [s].
  double poll_interval_s = 0.01;
  bool quiet = false;
  // Columns after latency_ms (--time-column).
  std::vector<io::ExtraColumn> extra_columns;
  // --format nmea: talker and the like.
  io::NmeaWriter::Options nmea;
  // The fused chain (`--imu`): an IMU CSV stream and optionally a wheel tick
  // stream; the output is then the fused heading (apps/fuse_live.h), and the
  // run goes on after the GNSS streams end, until the IMU stream ends.
  std::string imu, wheels;
  nav::OnlineHeadingFilter::Options fusion;
};

// `fuse --live`: the causal filter over an IMU stream, a wheel tick stream
// and a heading stream in `solve`'s CSV (another `solve --live`, say, through
// a FIFO or its tcp:// output), one flushed row per fused state as
// `solve --live --imu` writes them. The heading time is GPS seconds of week
// (weeks after the first heading's continuing past 604800 s) or, with
// heading_time_gps, week * 604800 + tow, as the IMU/wheel time_s. Runs until
// the IMU stream ends (or idles out); live.imu and live.wheels name the
// streams, live.fusion the filter.
int RunLiveFuse(const std::string& heading, bool heading_time_gps, const std::string& output,
                io::HeadingFormat format, const LiveSolveOptions& live);

// The --live-* options (how long to wait, when to end, how to reconnect) of
// `solve --live` and `fuse --live`.
void AddLiveOptions(CLI::App* cmd, LiveSolveOptions* o);

// Runs until the base stream ends (or idles out) and returns the exit code.
// The output gets a latency_ms column/field (not in NMEA): wall time from
// when the later of the two epochs arrived (or the partner timeout expired)
// to when its line was written.
int RunLiveSolve(const std::string& base, const std::string& rover,
                 const solver::HeadingPipeline::Options& options, solver::EphemerisStore* ephemeris,
                 const std::string& output, io::HeadingFormat format, const LiveSolveOptions& live);

}  // namespace dualheading::apps
