// Scenario JSON: reads a simulation scenario (io::Scenario) from JSON.
// Layout (every key optional unless noted; unknown keys are errors so that a
// typo never silently falls back to a default):
//   {
//     "platform": {"lat_deg", "lon_deg", "height_m", "baseline_length_m",
//                  "mounting_yaw_deg", "mounting_pitch_deg"},        (required)
//     "motion": {"kind": "static"|"turntable"|"sway", "heading_deg", "pitch_deg",
//                "rate_dps", "heading_amplitude_deg", "pitch_amplitude_deg", "period_s"},
//     "time": {"start": "YYYY-MM-DD hh:mm:ss" (GPST) | "gps_week" + "tow_s",
//              "duration_s", "rate_hz"},                              (required)
//     "receivers": {"base"|"rover": {"clock_offset_s", "clock_drift_sps"}},
//     "noise": {"phase_sigma_m", "code_sigma_m", "doppler_sigma_hz",
//               "multipath_code_sigma_m", "multipath_phase_sigma_m",
//               "multipath_correlation_s"},
//     "atmosphere": {"ionosphere": bool, "troposphere": bool},
//     "elevation_mask_deg": 10,
//     "blockages": [{"azimuth_min_deg", "azimuth_max_deg", "elevation_max_deg"}],
//     "slips": [{"receiver": "base"|"rover", "sat": "G05", "signal": "1C",
//                "time_s", "cycles", "flagged"}],
//     "half_cycles": [{"receiver", "sat", "start_s", "end_s"}],
//     "outages": [{"receiver": "base"|"rover"|"both", "start_s", "end_s"}],
//     "signals": {"G": ["1C", "2W"], "E": ["1C"]},
//     "seed": 1
//   }
// Times of events are seconds after the start.
#pragma once

#include <string>

#include "io/scenario.h"

namespace dualheading::io {

// Reads and validates the file. Throws ParseError naming the file and the
// offending JSON key (line 0; JSON syntax errors give the line).
Scenario ReadScenarioJson(const std::string& path);
// The same from JSON text; `name` is used in error messages.
Scenario ParseScenarioJson(const std::string& text, const std::string& name);

}  // namespace dualheading::io
