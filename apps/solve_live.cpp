// The live loop: LiveObsFeed (reader threads) -> LiveEpochPairer (decides
// each base epoch) -> HeadingPipeline -> HeadingWriter, one flushed line per
// base epoch; with --imu the pipeline's fixes and the sensor streams go
// through LiveFusion instead, one flushed line per fused row.
#include "apps/solve_live.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/fuse_live.h"
#include "apps/solve_output.h"
#include "dualheading/io/stream/live_obs_feed.h"
#include "dualheading/solver/gnss/live_epoch_pairer.h"

namespace dualheading::apps {
namespace {

using Clock = io::LiveObsFeed::Clock;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void PrintLatency(const char* what, const std::vector<double>& latencies_ms) {
  if (latencies_ms.empty()) return;
  double sum = 0;
  for (double l : latencies_ms) sum += l;
  std::fprintf(
      stderr, "latency per %s [ms]: mean %.2f  median %.2f  p95 %.2f  max %.2f (%zu %ss)\n", what,
      sum / static_cast<double>(latencies_ms.size()), Percentile(latencies_ms, 0.5),
      Percentile(latencies_ms, 0.95), *std::max_element(latencies_ms.begin(), latencies_ms.end()),
      latencies_ms.size(), what);
}

// The feed's options; the fused chain's sensor streams appended to `specs`.
io::LiveObsFeed::Options FeedOptions(const solver::HeadingPipeline::Options& options,
                                     const LiveSolveOptions& live,
                                     std::vector<std::string>* specs) {
  io::LiveObsFeed::Options feed_options;
  feed_options.stream.follow = true;
  feed_options.stream.poll_interval_s = live.poll_interval_s;
  feed_options.stream.connect_timeout_s = live.connect_timeout_s;
  feed_options.stream.reconnect = live.reconnect;
  feed_options.stream.reconnect_initial_s = live.reconnect_initial_s;
  feed_options.stream.reconnect_max_s = live.reconnect_max_s;
  feed_options.rinex_filter = solver::PairDifferencer::ObservationsUsed(options.spp, options.dd);
  if (!live.imu.empty()) {
    using Kind = io::LiveObsFeed::SourceKind;
    feed_options.kinds = {Kind::kObservations, Kind::kObservations, Kind::kImuCsv};
    specs->push_back(live.imu);
    if (!live.wheels.empty()) {
      feed_options.kinds.push_back(Kind::kWheelCsv);
      specs->push_back(live.wheels);
    }
  }
  return feed_options;
}

// Per stream: format, items and the first warnings; the fused chain's summary.
void PrintStreams(const io::LiveObsFeed& feed, const std::vector<long>& items_from,
                  const LiveFusion* fusion) {
  static const char* const kNames[] = {"base", "rover", "imu", "wheels"};
  for (std::size_t k = 0; k < items_from.size(); ++k) {
    const int i = static_cast<int>(k);
    const auto& w = feed.warnings(i);
    std::fprintf(stderr, "%s: %s, %ld %s, warnings %zu\n", kNames[k],
                 k < 2 ? io::ObsFormatName(feed.format(i)) : "CSV", items_from[k],
                 k < 2 ? "epochs" : "samples", w.count());
    for (std::size_t j = 0; j < w.messages().size() && j < 3; ++j)
      std::fprintf(stderr, "  warning: %s\n", w.messages()[j].c_str());
  }
  if (fusion == nullptr) return;
  const auto& fs = fusion->summary();
  for (const auto& r : fs.rejected_fixes)
    std::fprintf(stderr,
                 "warning: heading fix at %.3f s rejected: %.2f deg from the heading the gyro "
                 "gives\n",
                 r.time_s, r.residual_deg);
  std::fprintf(stderr, "%s\n", fs.BriefReport().c_str());
  PrintLatency("row", fusion->latencies_ms());
}

// A stream that failed or delivered nothing (a FIFO nobody wrote to, a silent
// server, an empty file) makes the exit code.
int ExitCode(const std::vector<std::string>& specs, const std::vector<bool>& failed,
             const std::vector<long>& items_from, const char* ended_by) {
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (failed[k]) return items_from[k] == 0 ? kExitUsage : kExitRuntime;
    if (items_from[k] == 0) {
      std::fprintf(stderr, "solve: %s: no %s received (%s)\n", specs[k].c_str(),
                   k < 2 ? "epoch" : "sample", ended_by ? ended_by : "the stream ended");
      return kExitUsage;
    }
  }
  return kExitOk;
}

}  // namespace

int RunLiveSolve(const std::string& base, const std::string& rover,
                 const solver::HeadingPipeline::Options& options, solver::EphemerisStore* ephemeris,
                 const std::string& output, io::HeadingFormat format,
                 const LiveSolveOptions& live) {
  std::unique_ptr<io::HeadingWriter> writer;
  io::OutputFile::Options output_options = io::HeadingWriter::DirectOutput();
  output_options.inputs = live.inputs;
  const bool fused = !live.imu.empty();
  try {
    std::vector<io::ExtraColumn> columns =
        fused ? LiveFusion::Columns() : std::vector<io::ExtraColumn>{{"latency_ms", 2}};
    columns.insert(columns.end(), live.extra_columns.begin(), live.extra_columns.end());
    writer = std::make_unique<io::HeadingWriter>(output, format, columns, output_options);
  } catch (const io::OutputError& e) {
    std::fprintf(stderr, "solve: %s\n", e.what());
    return kExitRuntime;
  }
  writer->set_nmea_options(live.nmea);
  if (writer->server() && !live.quiet)
    std::fprintf(stderr, "solve: serving the output on %s\n", writer->server()->address().c_str());
  const bool nmea = format == io::HeadingFormat::kNmea;
  const auto t0 = Clock::now();
  auto seconds = [t0](Clock::time_point t) {
    return std::chrono::duration<double>(t - t0).count();
  };
  std::vector<std::string> specs = {base, rover};
  io::LiveObsFeed::Options feed_options = FeedOptions(options, live, &specs);
  io::LiveObsFeed feed(specs, feed_options);
  LiveFusion fusion(live.fusion, live.partner_timeout_s, writer.get());
  bool imu_ended = !fused;
  solver::LiveEpochPairer::Options pair_options;
  pair_options.partner_timeout_s = live.partner_timeout_s;
  solver::LiveEpochPairer pairer(pair_options);
  solver::HeadingPipeline pipeline(options, *ephemeris);

  SolveTally tally;
  std::vector<double> latencies_ms;
  std::vector<long> epochs_from(specs.size(), 0);
  std::vector<bool> failed(specs.size(), false);
  auto flush = [&] {
    solver::LiveEpochPairer::Decision d;
    while (pairer.Pop(seconds(Clock::now()), &d)) {
      const auto result = pipeline.Process(d.base, d.rover ? &*d.rover : nullptr);
      const auto position = nmea ? NmeaPositionOf(result.base_spp) : std::nullopt;
      tally.Add(result.fix, result.message);
      if (fused) {
        fusion.AddFix(result.fix, position);
        continue;
      }
      const double latency_ms = 1e3 * (seconds(Clock::now()) - d.ready_s);
      writer->Write(ToRecord(result.fix), {latency_ms}, position);
      latencies_ms.push_back(latency_ms);
    }
    if (!fused) return;
    if (pairer.Finished()) fusion.EndHeadings();
    fusion.Flush(seconds(Clock::now()));
  };

  auto last_item = Clock::now();
  const auto after = [](Clock::time_point t, double s) {
    return t + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  const char* ended_by = nullptr;  // why the loop ended early, for the summary
  // The fused chain goes on through the end of the GNSS streams: the IMU
  // carries the heading.
  const auto running = [&] { return !pairer.Finished() || !imu_ended; };
  while (running()) {
    flush();
    if (!running()) break;
    auto deadline = Clock::now() + std::chrono::milliseconds(200);
    if (const auto due = pairer.NextDeadline()) deadline = std::min(deadline, after(t0, *due));
    deadline = std::min(deadline, after(last_item, live.idle_exit_s));
    if (live.max_duration_s > 0) deadline = std::min(deadline, after(t0, live.max_duration_s));
    io::LiveObsFeed::Item item;
    if (feed.Pop(deadline, &item)) {
      last_item = Clock::now();
      const int k = item.source;
      switch (item.kind) {
        case io::LiveObsFeed::Item::Kind::kImu:
          ++epochs_from[k];
          fusion.AddImu(item.imu, seconds(item.arrival));
          break;
        case io::LiveObsFeed::Item::Kind::kWheel:
          ++epochs_from[k];
          fusion.AddWheel(item.wheel);
          break;
        case io::LiveObsFeed::Item::Kind::kEpoch:
          if (!item.nav.kepler.empty() || !item.nav.glonass.empty()) ephemeris->Add(item.nav);
          ++epochs_from[k];
          if (k == 0)
            pairer.AddBase(std::move(item.epoch), seconds(item.arrival));
          else
            pairer.AddRover(std::move(item.epoch), seconds(item.arrival));
          break;
        case io::LiveObsFeed::Item::Kind::kError:
          std::fprintf(stderr, "solve: %s\n", item.error.c_str());
          failed[k] = true;
          break;
        case io::LiveObsFeed::Item::Kind::kEnd:
          if (k == 0) pairer.EndBase();
          if (k == 1) pairer.EndRover();
          if (k == 2) {
            fusion.EndImu();
            imu_ended = true;
          }
          if (k == 3) fusion.EndWheels();
          break;
      }
      continue;
    }
    const auto now = Clock::now();
    if (live.max_duration_s > 0 && now >= after(t0, live.max_duration_s))
      ended_by = "ended after --live-max-duration-s";
    else if (now >= after(last_item, live.idle_exit_s))
      ended_by = "ended after the idle timeout";
    if (ended_by) {
      pairer.EndBase();
      pairer.EndRover();
      fusion.EndImu();
      fusion.EndWheels();
      imu_ended = true;
    }
  }
  flush();
  feed.Stop();

  if (!live.quiet) {
    tally.Print(stderr);
    SolveContext context;
    context.nav_given = ephemeris->size() > 0;
    context.baseline_length_m = options.heading.baseline_length_m;
    context.baseline_sigma_m = options.heading.baseline_sigma_m;
    for (const auto& line : ExplainRun(tally, context))
      std::fprintf(stderr, "solve: %s\n", line.c_str());
    const auto& c = pairer.counts();
    std::fprintf(stderr,
                 "live: paired %ld, base only %ld, timed out %ld (partner timeout %.2f s), rover "
                 "only %ld, rover late %ld%s\n",
                 c.paired, c.base_only, c.timed_out, live.partner_timeout_s, c.rover_only,
                 c.rover_late, ended_by ? (std::string("; ") + ended_by).c_str() : "");
    PrintLatency("epoch", latencies_ms);
    PrintStreams(feed, epochs_from, fused ? &fusion : nullptr);
  }
  writer->Close();
  if (writer->server() && !live.quiet)
    std::fprintf(stderr, "tcp output: %s\n", writer->server()->summary().BriefReport().c_str());
  return ExitCode(specs, failed, epochs_from, ended_by);
}

}  // namespace dualheading::apps
