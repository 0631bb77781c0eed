// Per-epoch cost of the stages of `dualheading solve` on the bundled real
// Septentrio pair (epoch 150 of 301): SPP of one receiver, the rover's
// clock-only fit, double-difference formation, the cold constrained heading
// search on the real DD system, and the whole pipeline step. GPS L1 only vs
// all systems and bands.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/solver/dd/double_difference.h"
#include "dualheading/solver/gnss/ephemeris_store.h"
#include "dualheading/solver/gnss/spp.h"
#include "dualheading/solver/heading/heading_pipeline.h"
#include "dualheading/solver/heading/heading_solver.h"

namespace {

using namespace dualheading;

constexpr double kRealBaselineM = 0.9902;
constexpr int kEpochIndex = 150;

struct RealEpoch {
  solver::EphemerisStore ephemeris;
  io::ObsEpoch base, rover;
};

io::ObsEpoch ReadEpoch(const std::string& path, int index) {
  io::RinexObsReader reader(path);
  io::ObsEpoch epoch;
  for (int i = 0; i <= index; ++i) {
    if (!reader.Next(&epoch)) {
      std::cerr << path << ": fewer than " << index + 1 << " epochs\n";
      std::exit(1);
    }
  }
  return epoch;
}

const RealEpoch& Real() {
  static const RealEpoch* real = [] {
    auto* r = new RealEpoch;
    const std::string dir = std::string(DUALHEADING_DATA_DIR) + "/real/septentrio_static_1m/";
    r->ephemeris.Add(io::ReadRinexNav(dir + "base.nav"));
    r->base = ReadEpoch(dir + "base.obs", kEpochIndex);
    r->rover = ReadEpoch(dir + "rover.obs", kEpochIndex);
    return r;
  }();
  return *real;
}

// arg 0: GPS L1 only; 1: G E C J, every band.
solver::HeadingPipeline::Options PipelineOptions(bool all) {
  solver::HeadingPipeline::Options o;
  if (!all) {
    o.dd.systems = {io::GnssSystem::kGps};
    o.dd.bands.emplace(io::GnssSystem::kGps, std::string(1, '1'));
  }
  o.spp.systems = o.dd.systems;
  o.heading.baseline_length_m = kRealBaselineM;
  return o;
}

void BM_SppReal(benchmark::State& state) {
  const auto& r = Real();
  const auto o = PipelineOptions(state.range(0) != 0);
  const solver::SppSolver spp(o.spp);
  solver::SppSolution s;
  for (auto _ : state) benchmark::DoNotOptimize(s = spp.Solve(r.base, r.ephemeris));
  state.counters["sats"] = static_cast<double>(r.base.sats.size());
}
BENCHMARK(BM_SppReal)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The rover's clock-only fit at the base's position, reusing the base SPP's
// orbits: what PairDifferencer runs instead of a second SPP.
void BM_SppClockReal(benchmark::State& state) {
  const auto& r = Real();
  const auto o = PipelineOptions(state.range(0) != 0);
  const solver::SppSolver spp(o.spp);
  const auto base = spp.Solve(r.base, r.ephemeris);
  solver::SppSolution s;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        s = spp.SolveClock(r.rover, r.ephemeris, base.position_ecef_m, &base.sat_states));
  state.counters["used"] = s.num_sats;
  state.counters["valid"] = s.valid;
}
BENCHMARK(BM_SppClockReal)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_DdFormReal(benchmark::State& state) {
  const auto& r = Real();
  const auto o = PipelineOptions(state.range(0) != 0);
  const solver::SppSolver spp(o.spp);
  const auto base_spp = spp.Solve(r.base, r.ephemeris);
  const auto rover_spp = spp.Solve(r.rover, r.ephemeris);
  const solver::DoubleDifferencer dd(o.dd);
  solver::DoubleDifferencer::Summary summary;
  for (auto _ : state)
    benchmark::DoNotOptimize(dd.Form(r.base, r.rover, base_spp, rover_spp, r.ephemeris, &summary));
  state.counters["common_sats"] = summary.common_satellites;
  state.counters["groups"] = summary.groups;
}
BENCHMARK(BM_DdFormReal)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The cold (no prior) constrained search + refine + validation of one real epoch.
void BM_HeadingSolveReal(benchmark::State& state) {
  const auto& r = Real();
  const auto o = PipelineOptions(state.range(0) != 0);
  const solver::SppSolver spp(o.spp);
  const auto system =
      solver::DoubleDifferencer(o.dd).Form(r.base, r.rover, spp.Solve(r.base, r.ephemeris),
                                           spp.Solve(r.rover, r.ephemeris), r.ephemeris);
  const solver::HeadingSolver solver(o.heading);
  solver::HeadingSolver::Summary summary;
  solver::HeadingFix fix;
  for (auto _ : state) benchmark::DoNotOptimize(fix = solver.Solve(system, &summary));
  state.counters["fixed"] = fix.status == solver::FixStatus::kFixed;
  state.counters["sats"] = fix.num_sats;
  state.counters["grid_points"] = summary.num_grid_points;
}
BENCHMARK(BM_HeadingSolveReal)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Everything `solve` does per paired epoch except reading and writing.
void BM_PipelineEpochReal(benchmark::State& state) {
  const auto& r = Real();
  solver::HeadingPipeline pipeline(PipelineOptions(state.range(0) != 0), r.ephemeris);
  solver::HeadingPipeline::Result result;
  for (auto _ : state) benchmark::DoNotOptimize(result = pipeline.Process(r.base, &r.rover));
  state.counters["fixed"] = result.fix.status == solver::FixStatus::kFixed;
}
BENCHMARK(BM_PipelineEpochReal)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
