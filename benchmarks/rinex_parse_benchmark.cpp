// Throughput of RinexObsReader on the bundled 3.5 MB RINEX 3.04 log
// (bytes/s reported by Google Benchmark).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "dualheading/io/rinex/rinex_obs_reader.h"

namespace {

void BM_RinexObsReadBase(benchmark::State& state) {
  const std::string path =
      std::string(DUALHEADING_DATA_DIR) + "/real/septentrio_static_1m/base.obs";
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  std::size_t sats = 0;
  for (auto _ : state) {
    dualheading::io::RinexObsReader reader(path);
    dualheading::io::ObsEpoch epoch;
    while (reader.Next(&epoch)) sats += epoch.sats.size();
    benchmark::DoNotOptimize(sats);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_RinexObsReadBase)->Unit(benchmark::kMillisecond);

}  // namespace
