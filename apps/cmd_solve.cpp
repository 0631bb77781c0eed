// `dualheading solve`: heading of every base epoch from two receivers' logs.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/log_inputs.h"
#include "io/constants.h"
#include "io/heading_writer.h"
#include "solver/epoch_pairer.h"
#include "solver/heading_pipeline.h"

namespace dualheading::apps {
namespace {

struct SolveArgs {
  std::string base, rover, output = "-", format = "csv", systems = "GECJ", frequencies = "all";
  std::string search = "grid", mode = "continuous";
  std::vector<std::string> nav;
  double baseline_length_m = 0.0, baseline_sigma_m = 0.0;
  double elevation_mask_deg = 10.0, ratio_threshold = -1.0, pitch_range_deg = 30.0;
  double mounting_yaw_deg = 0.0, mounting_pitch_deg = 0.0, phase_sigma_m = 0.003;
  bool quiet = false;
};

io::HeadingRecord ToRecord(const solver::HeadingFix& fix) {
  io::HeadingRecord r;
  r.gps_week = fix.time.Week();
  r.tow_s = fix.time.Tow();
  r.status = fix.status == solver::FixStatus::kFixed   ? io::HeadingStatus::kFixed
             : fix.status == solver::FixStatus::kFloat ? io::HeadingStatus::kFloat
                                                       : io::HeadingStatus::kNone;
  r.num_sats = fix.num_sats;
  if (r.status == io::HeadingStatus::kNone) {
    r.heading_deg = r.pitch_deg = r.sigma_heading_deg = r.sigma_pitch_deg = io::kMissing;
    r.baseline_e_m = r.baseline_n_m = r.baseline_u_m = r.length_m = r.ratio = io::kMissing;
    return r;
  }
  r.heading_deg = fix.heading_deg;
  r.pitch_deg = fix.pitch_deg;
  r.sigma_heading_deg = fix.sigma_heading_deg();
  r.sigma_pitch_deg = fix.sigma_pitch_deg();
  r.baseline_e_m = fix.baseline_enu_m.x();
  r.baseline_n_m = fix.baseline_enu_m.y();
  r.baseline_u_m = fix.baseline_enu_m.z();
  r.length_m = fix.length_m;
  r.ratio = fix.ratio;
  return r;
}

int RunSolve(const SolveArgs& a) {
  solver::HeadingPipeline::Options options;
  if (!ParseSystems(a.systems, &options.dd.systems)) {
    std::cerr << "solve: --systems must be letters of G E C J R (e.g. GEC), got '" << a.systems
              << "'\n";
    return kExitUsage;
  }
  options.spp.systems = options.dd.systems;
  options.spp.elevation_mask_deg = a.elevation_mask_deg;
  options.dd.elevation_mask_deg = a.elevation_mask_deg;
  options.dd.phase_sigma_m = a.phase_sigma_m;
  if (a.frequencies == "single") {
    // The first civil band of each system: L1, E1, B1I, G1.
    for (auto s : options.dd.systems)
      options.dd.bands[s] = s == io::GnssSystem::kBeidou ? "2" : "1";
  }
  options.mode = a.mode == "instantaneous" ? solver::HeadingMode::kInstantaneous
                                           : solver::HeadingMode::kContinuous;
  auto& h = options.heading;
  h.baseline_length_m = a.baseline_length_m;
  h.baseline_sigma_m = a.baseline_sigma_m;
  h.pitch_min_deg = -a.pitch_range_deg;
  h.pitch_max_deg = a.pitch_range_deg;
  if (a.ratio_threshold > 0) h.ratio_threshold = a.ratio_threshold;
  h.mounting_yaw_deg = a.mounting_yaw_deg;
  h.mounting_pitch_deg = a.mounting_pitch_deg;
  h.search = a.search == "direct"   ? solver::SearchMethod::kDirect
             : a.search == "lambda" ? solver::SearchMethod::kLambda
                                    : solver::SearchMethod::kGrid;
  std::string error;
  if (!h.IsValid(&error)) {
    std::cerr << "solve: " << error << "\n";
    return kExitUsage;
  }

  io::WarningLog warnings;
  std::unique_ptr<PairInputs> in;
  try {
    in = std::make_unique<PairInputs>(a.base, a.rover, a.nav, &warnings);
  } catch (const io::ParseError& e) {
    std::cerr << "solve: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!a.nav.empty() && in->ephemeris.size() == 0) {
    std::cerr << "solve: no usable ephemeris in the --nav files\n";
    return kExitUsage;
  }
  std::unique_ptr<io::HeadingWriter> writer;
  try {
    writer = std::make_unique<io::HeadingWriter>(
        a.output, a.format == "jsonl" ? io::HeadingFormat::kJsonLines : io::HeadingFormat::kCsv);
  } catch (const io::ParseError& e) {
    std::cerr << "solve: " << e.what() << "\n";
    return kExitRuntime;
  }

  const auto start = std::chrono::steady_clock::now();
  solver::HeadingPipeline pipeline(options, in->ephemeris);
  solver::EpochPairer pairer(*in->base, *in->rover);
  io::ObsEpoch base_epoch;
  std::optional<io::ObsEpoch> rover_epoch;
  long epochs = 0, fixed = 0, floats = 0, sats_sum = 0;
  double sin_sum = 0, cos_sum = 0;
  const bool progress = !a.quiet && isatty(STDERR_FILENO);
  try {
    while (pairer.Next(&base_epoch, &rover_epoch)) {
      in->DrainStreamedNav();
      const auto result = pipeline.Process(base_epoch, rover_epoch ? &*rover_epoch : nullptr);
      writer->Write(ToRecord(result.fix));
      ++epochs;
      if (result.fix.status == solver::FixStatus::kFixed) {
        ++fixed;
        sats_sum += result.fix.num_sats;
        sin_sum += std::sin(result.fix.heading_deg * io::kDegToRad);
        cos_sum += std::cos(result.fix.heading_deg * io::kDegToRad);
      } else if (result.fix.status == solver::FixStatus::kFloat) {
        ++floats;
      }
      if (progress && epochs % 100 == 0)
        std::fprintf(stderr, "\r%ld epochs, %ld fixed", epochs, fixed);
    }
  } catch (const io::ParseError& e) {
    std::cerr << "\nsolve: " << e.what() << "\n";
    return kExitRuntime;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) std::fprintf(stderr, "\n");
  if (!a.quiet) {
    std::fprintf(stderr, "epochs %ld  fixed %ld (%.1f%%)  float %ld  none %ld\n", epochs, fixed,
                 epochs ? 100.0 * fixed / epochs : 0.0, floats, epochs - fixed - floats);
    if (fixed > 0) {
      double mean = std::atan2(sin_sum, cos_sum) * io::kRadToDeg;
      if (mean < 0) mean += 360.0;
      std::fprintf(stderr, "mean heading of fixed epochs %.3f deg, mean satellites %.1f\n", mean,
                   static_cast<double>(sats_sum) / fixed);
    }
    const auto& c = pairer.counts();
    std::fprintf(stderr, "paired %ld, base only %ld, rover only %ld; warnings %zu\n", c.paired,
                 c.base_only, c.rover_only, warnings.count());
    for (std::size_t i = 0; i < warnings.messages().size() && i < 5; ++i)
      std::fprintf(stderr, "  warning: %s\n", warnings.messages()[i].c_str());
    std::fprintf(stderr, "time %.3f s (%.3f ms per epoch)\n", seconds,
                 epochs ? 1e3 * seconds / epochs : 0.0);
  }
  return kExitOk;
}

}  // namespace

void RegisterSolve(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SolveArgs>();
  auto* cmd = app.add_subcommand("solve", "Heading and pitch of every base epoch");
  cmd->add_option("--base", args->base,
                  "Base (antenna 1) observation log: RINEX 2/3, UBX or RTCM 3")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--rover", args->rover,
                  "Rover (antenna 2) observation log: RINEX 2/3, UBX or RTCM 3")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--nav", args->nav,
                  "Navigation file(s), RINEX 2/3 (repeatable; optional when the logs carry "
                  "ephemerides)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--baseline-length", args->baseline_length_m, "Antenna separation [m]")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--output", args->output, "Output file, - for stdout")->capture_default_str();
  cmd->add_option("--format", args->format, "csv or jsonl")
      ->check(CLI::IsMember({"csv", "jsonl"}))
      ->capture_default_str();
  cmd->add_option("--systems", args->systems, "Systems to difference: letters of G E C J")
      ->capture_default_str();
  cmd->add_option("--frequencies", args->frequencies,
                  "all (every band both logs carry) or single (L1/E1/B1I only)")
      ->check(CLI::IsMember({"all", "single"}))
      ->capture_default_str();
  cmd->add_option("--elevation-mask-deg", args->elevation_mask_deg, "Elevation mask [deg]")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--ratio-threshold", args->ratio_threshold,
                  "Ambiguity ratio test threshold (default: the solver's)");
  cmd->add_option("--pitch-range-deg", args->pitch_range_deg, "Pitch prior: |pitch| <= this")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--search", args->search, "Global search: grid, direct or lambda")
      ->check(CLI::IsMember({"grid", "direct", "lambda"}))
      ->capture_default_str();
  cmd->add_option("--baseline-sigma-m", args->baseline_sigma_m,
                  "0: length fixed on the sphere; > 0: length free with this prior sigma")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--mounting-yaw-deg", args->mounting_yaw_deg,
                  "Antenna axis yaw relative to the vehicle axis [deg]")
      ->capture_default_str();
  cmd->add_option("--mounting-pitch-deg", args->mounting_pitch_deg,
                  "Antenna axis pitch relative to the vehicle axis [deg]")
      ->capture_default_str();
  cmd->add_option("--phase-sigma-m", args->phase_sigma_m, "Zenith carrier-phase noise [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--mode", args->mode,
                  "continuous: integers kept across epochs (slips re-resolved); "
                  "instantaneous: every epoch on its own")
      ->check(CLI::IsMember({"continuous", "instantaneous"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stderr");
  cmd->callback([args, &exit_code] { exit_code = RunSolve(*args); });
}

}  // namespace dualheading::apps
