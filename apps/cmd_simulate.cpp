// `dualheading simulate`: a navigation file plus a JSON scenario -> base.obs,
// rover.obs (RINEX 3.04) and truth.csv in an output folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "io/diagnostics.h"
#include "io/rinex_nav_reader.h"
#include "io/rinex_obs_writer.h"
#include "io/scenario_json.h"
#include "solver/gnss_simulator.h"

namespace dualheading::apps {
namespace {

struct SimulateArgs {
  std::string nav, scenario, out_dir;
};

bool WriteTruth(const std::string& path, const std::vector<solver::SimTruthEpoch>& truth) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f,
               "gps_week,tow_s,heading_deg,pitch_deg,baseline_e_m,baseline_n_m,baseline_u_m,"
               "num_sats,crb_heading_deg,crb_pitch_deg\n");
  auto num = [](double v, int decimals) {
    if (!std::isfinite(v)) return std::string("nan");
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return std::string(b);
  };
  for (const auto& t : truth)
    std::fprintf(f, "%d,%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%s,%s\n", t.time.Week(), t.time.Tow(),
                 t.heading_deg, t.pitch_deg, t.b_enu_m.x(), t.b_enu_m.y(), t.b_enu_m.z(),
                 t.num_sats, num(t.crb_heading_deg, 6).c_str(), num(t.crb_pitch_deg, 6).c_str());
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

int Run(const SimulateArgs& a) {
  io::Scenario scenario;
  io::NavData nav;
  try {
    scenario = io::ReadScenarioJson(a.scenario);
    io::WarningLog warnings;
    nav = io::ReadRinexNav(a.nav, &warnings);
    if (warnings.count() > 0)
      std::cerr << "dualheading simulate: " << warnings.count() << " warnings reading " << a.nav
                << "\n";
  } catch (const io::ParseError& e) {
    std::cerr << "dualheading simulate: " << e.what() << "\n";
    return kExitUsage;
  }
  const solver::GnssSimulator sim(nav);
  const solver::GnssSimulator::Result r = sim.Run(scenario);
  if (!r.ok) {
    std::cerr << "dualheading simulate: " << r.message << "\n";
    return kExitRuntime;
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) {
    std::cerr << "dualheading simulate: cannot create " << a.out_dir << ": " << ec.message()
              << "\n";
    return kExitRuntime;
  }
  try {
    for (int k = 0; k < 2; ++k) {
      io::RinexObsWriter w(a.out_dir + (k == 0 ? "/base.obs" : "/rover.obs"),
                           k == 0 ? r.base_header : r.rover_header);
      for (const auto& e : k == 0 ? r.base : r.rover) w.Write(e);
      w.Close();
    }
  } catch (const io::ParseError& e) {
    std::cerr << "dualheading simulate: " << e.what() << "\n";
    return kExitRuntime;
  }
  if (!WriteTruth(a.out_dir + "/truth.csv", r.truth)) {
    std::cerr << "dualheading simulate: cannot write " << a.out_dir << "/truth.csv\n";
    return kExitRuntime;
  }
  std::string systems;
  for (const auto& [sys, sigs] : r.signals) {
    systems += io::SystemLetter(sys);
    systems += ":";
    for (const auto& s : sigs) systems += s.ToString() + " ";
  }
  std::printf("epochs base %zu rover %zu truth %zu\n", r.base.size(), r.rover.size(),
              r.truth.size());
  std::printf("signals %s\n", systems.c_str());
  if (!r.message.empty()) std::printf("note %s\n", r.message.c_str());
  return kExitOk;
}

}  // namespace

void RegisterSimulate(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate", "Simulate base and rover RINEX observations and truth from a JSON scenario");
  cmd->add_option("--nav", args->nav, "RINEX navigation file (ephemerides)")->required();
  cmd->add_option("--scenario", args->scenario, "Scenario JSON file")->required();
  cmd->add_option("--out-dir", args->out_dir, "Output folder for base.obs, rover.obs, truth.csv")
      ->required();
  cmd->callback([args, &exit_code] { exit_code = Run(*args); });
}

}  // namespace dualheading::apps
