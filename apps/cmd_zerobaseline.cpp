// `dualheading zerobaseline`: one antenna split to two receivers; every
// double difference must be an integer. Prints residual statistics per
// system and signal and the half-cycle residuals found.
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/log_inputs.h"
#include "apps/option_checks.h"
#include "dualheading/solver/dd/pair_differencer.h"
#include "dualheading/solver/dd/zero_baseline.h"
#include "dualheading/solver/gnss/epoch_pairer.h"

namespace dualheading::apps {
namespace {

struct ZeroBaselineArgs {
  std::string a, b;
  std::vector<std::string> nav;
  double elevation_mask_deg = 10.0;
};

int RunZeroBaseline(const ZeroBaselineArgs& args) {
  io::WarningLog warnings;
  std::unique_ptr<PairInputs> in;
  try {
    in = std::make_unique<PairInputs>(args.a, args.b, args.nav, &warnings);
  } catch (const io::ParseError& e) {
    std::cerr << "zerobaseline: " << e.what() << "\n";
    return kExitUsage;
  }
  solver::PairDifferencer::Options options;
  options.spp.elevation_mask_deg = args.elevation_mask_deg;
  options.dd.elevation_mask_deg = args.elevation_mask_deg;
  // Slip-flagged phases are still integers; only half-cycle flags matter here.
  options.dd.exclude_slip_flagged = false;
  solver::PairDifferencer differencer(options, in->ephemeris);
  solver::ZeroBaselineCheck check;
  solver::EpochPairer pairer(*in->base, *in->rover);
  io::ObsEpoch ea;
  std::optional<io::ObsEpoch> eb;
  long failed = 0, flagged = 0;
  double max_offset_s = 0.0;
  try {
    while (pairer.Next(&ea, &eb)) {
      in->DrainStreamedNav();
      if (!eb) continue;
      const auto result = differencer.Difference(ea, *eb);
      if (!result.ok) {
        ++failed;
        continue;
      }
      flagged += result.dd_summary.half_cycle_flagged;
      max_offset_s = std::max(max_offset_s, std::abs(result.dd_summary.sampling_offset_s));
      check.Add(result.dd);
    }
  } catch (const io::ParseError& e) {
    std::cerr << "zerobaseline: " << e.what() << "\n";
    return kExitRuntime;
  }
  std::printf("epochs paired %ld, differenced %ld, SPP failed %ld\n", pairer.counts().paired,
              check.epochs(), failed);
  std::printf("largest sampling offset between the receivers %.3f ms\n", 1e3 * max_offset_s);
  std::printf("half-cycle flagged phases excluded %ld; warnings %zu\n", flagged, warnings.count());
  std::printf("%s", check.Report().c_str());
  std::printf("%s\n", check.AllInteger()
                          ? "all double differences are integers"
                          : "NOT all double differences are integers (see half-cycle/outliers)");
  // A failed check is a failed run: scripts must not have to parse the text.
  if (check.epochs() == 0) {
    std::cerr << "zerobaseline: check failed: no epoch could be differenced (paired "
              << pairer.counts().paired << ", SPP failed " << failed << ")\n";
    return kExitRuntime;
  }
  if (!check.AllInteger()) {
    std::cerr << "zerobaseline: check failed: not all double differences are integers (see the "
                 "half-cycle and outlier counts above)\n";
    return kExitRuntime;
  }
  return kExitOk;
}

}  // namespace

void RegisterZeroBaseline(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ZeroBaselineArgs>();
  auto* cmd = app.add_subcommand(
      "zerobaseline", "Check two receivers on one antenna: double differences must be integers");
  cmd->add_option("--a", args->a, "First receiver's observation log")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--b", args->b, "Second receiver's observation log")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--nav", args->nav, "Navigation file(s), RINEX 2/3")->check(CLI::ExistingFile);
  cmd->add_option("--elevation-mask-deg", args->elevation_mask_deg, "Elevation mask [deg]")
      ->check(FiniteRange(0, 60, "deg"))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = RunZeroBaseline(*args); });
}

}  // namespace dualheading::apps
