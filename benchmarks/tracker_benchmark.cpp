// One tracked epoch (AmbiguityTracker with the integers held) vs one
// instantaneous HeadingSolver::Solve on the same DdSystem.
#include <benchmark/benchmark.h>

#include <random>

#include "dualheading/solver/heading/ambiguity_tracker.h"
#include "dualheading/solver/heading/heading_solver.h"
#include "dualheading/solver/sim/dd_simulation.h"

namespace {

using namespace dualheading::solver;

DdSimulator::Result Epoch(double length_m, int num_sats) {
  std::mt19937 rng(2024 + num_sats);
  return DdSimulator::Simulate(DdSimulator::RandomSky(num_sats, 10.0, rng),
                               DdSimulator::Baseline(length_m, 123.0, 4.0), DdSimulator::Options{},
                               rng);
}

// args: satellites
void BM_Instantaneous(benchmark::State& state) {
  const auto sim = Epoch(1.0, static_cast<int>(state.range(0)));
  HeadingSolver::Options opt;
  opt.baseline_length_m = 1.0;
  const HeadingSolver solver(opt);
  for (auto _ : state) benchmark::DoNotOptimize(solver.Solve(sim.system));
}
BENCHMARK(BM_Instantaneous)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

// The same system every epoch, one second apart: after the first (searched)
// epoch every Process call is a tracked one.
void BM_Tracked(benchmark::State& state) {
  auto sim = Epoch(1.0, static_cast<int>(state.range(0)));
  AmbiguityTracker::Options opt;
  opt.heading.baseline_length_m = 1.0;
  AmbiguityTracker tracker(opt);
  tracker.Process(sim.system);
  long searched = 0;
  AmbiguityTracker::Summary summary;
  for (auto _ : state) {
    sim.system.time += 1.0;
    benchmark::DoNotOptimize(tracker.Process(sim.system, &summary));
    searched += summary.searched;
  }
  state.counters["searched"] = static_cast<double>(searched);
}
BENCHMARK(BM_Tracked)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace
