// Heading of every epoch of two receivers' logs with the dualheading library:
// the README's library example. Usage: heading_from_logs BASE ROVER NAV LENGTH_M
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "dualheading/io/diagnostics.h"             // io::ParseError, io::WarningLog
#include "dualheading/io/obs_source_factory.h"      // io::OpenObsSource: RINEX, UBX or RTCM 3
#include "dualheading/io/rinex/rinex_nav_reader.h"  // io::ReadRinexNav
#include "dualheading/solver/gnss/ephemeris_store.h"
#include "dualheading/solver/gnss/epoch_pairer.h"         // base/rover epochs of one time tag
#include "dualheading/solver/heading/heading_pipeline.h"  // SPP + double differences + search
#include "dualheading/version.h"

namespace dh = dualheading;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s BASE ROVER NAV LENGTH_M\n", argv[0]);
    return 2;
  }
  try {
    dh::io::WarningLog warnings;  // recoverable problems, counted
    dh::solver::EphemerisStore ephemeris;
    ephemeris.Add(dh::io::ReadRinexNav(argv[3], &warnings));
    auto base = dh::io::OpenObsSource(argv[1], &warnings);
    auto rover = dh::io::OpenObsSource(argv[2], &warnings);

    dh::solver::HeadingPipeline::Options options;  // the CLI's defaults (continuous mode)
    options.heading.baseline_length_m = std::atof(argv[4]);
    if (std::string why; !options.IsValid(&why)) {
      std::fprintf(stderr, "options: %s\n", why.c_str());
      return 2;
    }
    dh::solver::HeadingPipeline pipeline(options, ephemeris);
    dh::solver::EpochPairer pairer(*base, *rover);
    dh::io::ObsEpoch base_epoch;
    std::optional<dh::io::ObsEpoch> rover_epoch;  // empty: no rover epoch at that time
    int epochs = 0, fixed = 0;
    while (pairer.Next(&base_epoch, &rover_epoch)) {
      const auto result = pipeline.Process(base_epoch, rover_epoch ? &*rover_epoch : nullptr);
      const dh::solver::HeadingFix& fix = result.fix;
      ++epochs;
      if (fix.status == dh::solver::FixStatus::kFixed) {
        ++fixed;
        std::printf("%d %.3f heading %.3f deg pitch %.3f deg (sigma %.3f deg)\n", fix.time.Week(),
                    fix.time.Tow(), fix.heading_deg, fix.pitch_deg, fix.sigma_heading_deg());
      } else {
        std::printf("%d %.3f %s: %s\n", fix.time.Week(), fix.time.Tow(),
                    dh::solver::ToString(fix.status).c_str(),
                    dh::solver::ToString(fix.reason).c_str());
      }
    }
    std::printf("dualheading %s: %d epochs, %d fixed, %zu warnings\n", DUALHEADING_VERSION_STRING,
                epochs, fixed, warnings.count());
    return fixed > 0 ? 0 : 1;
  } catch (const dh::io::ParseError& e) {  // "file:line: what is wrong"
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
