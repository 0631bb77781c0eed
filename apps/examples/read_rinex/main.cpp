// The epochs of one RINEX observation file with dualheading::io alone (no
// Ceres needed). Usage: read_rinex FILE.obs [MAX_EPOCHS]
#include <cstdio>
#include <cstdlib>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s FILE.obs [MAX_EPOCHS]\n", argv[0]);
    return 2;
  }
  const long max_epochs = argc == 3 ? std::atol(argv[2]) : 5;
  try {
    dualheading::io::WarningLog warnings;
    dualheading::io::RinexObsReader reader(argv[1], &warnings);
    std::printf("RINEX %.2f, receiver '%s'\n", reader.header().version,
                reader.header().receiver_type.c_str());
    dualheading::io::ObsEpoch epoch;
    long n = 0;
    while (reader.Next(&epoch)) {
      if (n++ >= max_epochs) continue;  // count the rest
      std::size_t signals = 0;
      for (const auto& sat : epoch.sats) signals += sat.signals.size();
      std::printf("%s  %zu satellites, %zu signals, first %s\n",
                  epoch.time.ToString(dualheading::io::TimeScale::kGps, 1).c_str(),
                  epoch.sats.size(), signals,
                  epoch.sats.empty() ? "-" : epoch.sats.front().sat.ToString().c_str());
    }
    std::printf("%ld epochs, %zu warnings\n", n, warnings.count());
    return 0;
  } catch (const dualheading::io::ParseError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
