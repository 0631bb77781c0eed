// PairInputs and the systems option.
#include "apps/log_inputs.h"

#include "io/obs_source_factory.h"
#include "io/rinex_nav_reader.h"

namespace dualheading::apps {

bool ParseSystems(const std::string& text, std::vector<io::GnssSystem>* out) {
  out->clear();
  for (char c : text) {
    if (c == ',') continue;
    const auto s = io::SystemFromLetter(c);
    if (!s || c == ' ') return false;
    out->push_back(*s);
  }
  return !out->empty();
}

PairInputs::PairInputs(const std::string& base_path, const std::string& rover_path,
                       const std::vector<std::string>& nav_paths, io::WarningLog* warnings) {
  for (const auto& path : nav_paths) ephemeris.Add(io::ReadRinexNav(path, warnings));
  base = io::OpenObsSource(base_path, warnings);
  rover = io::OpenObsSource(rover_path, warnings);
}

void PairInputs::DrainStreamedNav() {
  io::NavData streamed;
  base->DrainNavData(&streamed);
  rover->DrainNavData(&streamed);
  if (!streamed.kepler.empty() || !streamed.glonass.empty()) ephemeris.Add(streamed);
}

}  // namespace dualheading::apps
