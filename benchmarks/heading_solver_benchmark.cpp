// Speed of one epoch's constrained heading solution (grid + refine +
// validate) and of the grid search alone, serial vs OpenMP.
#include <benchmark/benchmark.h>

#include <random>

#include "dualheading/solver/heading/grid_search.h"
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

// args: baseline [cm], satellites
void BM_Solve(benchmark::State& state) {
  const double length = state.range(0) / 100.0;
  const auto sim = Epoch(length, static_cast<int>(state.range(1)));
  HeadingSolver::Options opt;
  opt.baseline_length_m = length;
  const HeadingSolver solver(opt);
  HeadingSolver::Summary summary;
  for (auto _ : state) benchmark::DoNotOptimize(solver.Solve(sim.system, &summary));
  state.counters["grid_points"] = summary.num_grid_points;
  state.counters["fixed"] = summary.status == FixStatus::kFixed;
}
// 500 and 1000 cm: the long baselines that the code region keeps fast.
BENCHMARK(BM_Solve)
    ->ArgsProduct({{32, 100, 200, 500, 1000}, {10, 20}})
    ->Unit(benchmark::kMicrosecond);

// args: baseline [cm], satellites, parallel
void BM_Grid(benchmark::State& state) {
  const double length = state.range(0) / 100.0;
  const auto sim = Epoch(length, static_cast<int>(state.range(1)));
  GridSearch::Options opt;
  opt.parallel = state.range(2) != 0;
  GridSearch::Result r;
  for (auto _ : state) benchmark::DoNotOptimize(r = GridSearch::Run(sim.system, length, opt));
  state.counters["points"] = r.num_points;
}
BENCHMARK(BM_Grid)
    ->ArgsProduct({{32, 200, 500, 1000}, {20}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The whole band without the code region: the search as it was before it,
// what the region saves at 5 and 10 m.
void BM_GridNoCodeRegion(benchmark::State& state) {
  const double length = state.range(0) / 100.0;
  const auto sim = Epoch(length, 20);
  GridSearch::Options opt;
  opt.parallel = false;
  opt.code_region_sigmas = 0.0;
  GridSearch::Result r;
  for (auto _ : state) benchmark::DoNotOptimize(r = GridSearch::Run(sim.system, length, opt));
  state.counters["points"] = r.num_points;
}
BENCHMARK(BM_GridNoCodeRegion)->Arg(500)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The dense lattice (spacing 0.25 period) that the polish replaces; with
// threads, since it is large enough to use them.
void BM_GridDense(benchmark::State& state) {
  const auto sim = Epoch(2.0, 20);
  GridSearch::Options opt;
  opt.spacing_factor = 0.25;
  opt.parallel = state.range(0) != 0;
  GridSearch::Result r;
  for (auto _ : state) benchmark::DoNotOptimize(r = GridSearch::Run(sim.system, 2.0, opt));
  state.counters["points"] = r.num_points;
}
BENCHMARK(BM_GridDense)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
