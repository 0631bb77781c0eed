// `dualheading calibrate-wheels`: rear-wheel circumference from a wheel-tick
// CSV and a position CSV over the same drive (nav::WheelCalibration).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/option_checks.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/csv/position_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/nav/sensors/wheel_calibration.h"

namespace dualheading::apps {
namespace {

struct CalibrateWheelsArgs {
  std::string wheels_path, positions_path;
  std::string position_time = "tow";
  nav::WheelCalibration::Options options;
  bool json = false;
};

int RunCalibrateWheels(const CalibrateWheelsArgs& args) {
  io::WarningLog warnings;
  std::vector<io::WheelSample> wheels;
  std::vector<io::PositionRecord> positions;
  try {
    wheels = io::WheelCsv::Read(args.wheels_path, &warnings);
    positions = io::PositionCsv::Read(args.positions_path, &warnings);
  } catch (const io::ParseError& e) {
    std::cerr << "dualheading calibrate-wheels: " << e.what() << "\n";
    return kExitUsage;
  }
  for (const auto& m : warnings.messages()) std::cerr << "warning: " << m << "\n";
  if (warnings.count() > warnings.messages().size())
    std::cerr << "warning: " << (warnings.count() - warnings.messages().size())
              << " more warnings\n";
  if (wheels.size() < 2 || positions.size() < 2) {
    std::cerr << "dualheading calibrate-wheels: no usable rows in "
              << (wheels.size() < 2 ? args.wheels_path : args.positions_path) << "\n";
    return kExitUsage;
  }
  // Wheel time_s is GPS seconds of week ("tow", as `simulate` writes it);
  // positions with gps_week/tow_s continue past 604800 s in later weeks.
  if (args.position_time == "tow") {
    int week0 = -1;
    for (auto& p : positions) {
      if (p.gps_week < 0) continue;  // the file has time_s: used as is
      if (week0 < 0) week0 = p.gps_week;
      p.time_s = p.tow_s + (p.gps_week - week0) * io::kSecondsPerWeek;
    }
  }
  std::string why;
  if (!args.options.IsValid(&why)) {
    std::cerr << "dualheading calibrate-wheels: " << why << "\n";
    return kExitUsage;
  }
  const auto result = nav::WheelCalibration(args.options).Estimate(wheels, positions);
  const auto& s = result.summary;
  std::cerr << s.BriefReport() << "\n";
  if (!s.usable) {
    std::cerr << "dualheading calibrate-wheels: " << s.message << "\n";
    return kExitRuntime;
  }
  if (args.json) {
    nlohmann::json j;
    j["circumference_m"] = s.circumference_m;
    j["sigma_m"] = s.sigma_m;
    j["distance_m"] = s.distance_m;
    j["segments"] = s.segments_used;
    j["segments_rejected"] = s.segments_rejected;
    j["residual_rms_m"] = s.residual_rms_m;
    j["ticks_per_revolution"] = args.options.ticks_per_revolution;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("circumference_m   %.6f\n", s.circumference_m);
    std::printf("sigma_m           %.6f\n", s.sigma_m);
    std::printf("distance_m        %.2f\n", s.distance_m);
    std::printf("segments          %d\n", s.segments_used);
    std::printf("segments_rejected %d\n", s.segments_rejected);
    std::printf("residual_rms_m    %.4f\n", s.residual_rms_m);
  }
  return kExitOk;
}

}  // namespace

void RegisterCalibrateWheels(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CalibrateWheelsArgs>();
  auto& o = args->options;
  auto* cmd = app.add_subcommand("calibrate-wheels",
                                 "Rear-wheel circumference from wheel ticks and GNSS positions");
  cmd->add_option("--wheels", args->wheels_path, "Wheel tick CSV")->required();
  cmd->add_option("--positions", args->positions_path,
                  "Position CSV (time_s or gps_week,tow_s; east_m,north_m,up_m or "
                  "x_ecef_m,y_ecef_m,z_ecef_m), e.g. the simulator's trajectory.csv")
      ->required();
  cmd->add_option("--ticks-per-rev", o.ticks_per_revolution, "Encoder ticks per revolution")
      ->check(IntegerRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--position-time", args->position_time,
                  "Position time scale matching the wheel time_s: tow (seconds of week) or gps "
                  "(week * 604800 + tow)")
      ->check(CLI::IsMember({"tow", "gps"}))
      ->capture_default_str();
  cmd->add_option("--segment-length-m", o.segment_length_m, "GNSS path length per segment [m]")
      ->check(FiniteRange(0, 1e5, "m", LowerBound::kExclusive))
      ->capture_default_str();
  cmd->add_option("--min-speed-mps", o.min_speed_mps, "Slower epochs break a segment [m/s]")
      ->check(FiniteRange(0, 1000, "m/s", LowerBound::kExclusive))
      ->capture_default_str();
  cmd->add_option("--position-sigma-m", o.position_sigma_m,
                  "Position noise per axis [m], removed from the chord lengths")
      ->check(FiniteRange(0, 100, "m"))
      ->capture_default_str();
  cmd->add_option("--min-chord-m", o.min_chord_m,
                  "Use positions at least this far apart [m] (0 = every epoch); longer chords "
                  "dilute position noise")
      ->check(FiniteRange(0, 1e5, "m"))
      ->capture_default_str();
  cmd->add_option("--outlier-threshold", o.outlier_threshold,
                  "Reject segments beyond this many robust sigmas")
      ->check(FiniteRange(1, 100))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->callback([args, &exit_code] { exit_code = RunCalibrateWheels(*args); });
}

}  // namespace dualheading::apps
