// Scenario JSON: reads a simulation scenario (io::Scenario) from JSON.
// Layout (every key optional unless noted; unknown keys are errors so that a
// typo never silently falls back to a default):
//   {
//     "platform": {"lat_deg", "lon_deg", "height_m", "baseline_length_m",
//                  "mounting_yaw_deg", "mounting_pitch_deg"},        (required)
//     "motion": {"kind": "static"|"turntable"|"sway"|"vehicle", "heading_deg", "pitch_deg",
//                "rate_dps", "heading_amplitude_deg", "pitch_amplitude_deg", "period_s",
//                "vehicle": {"loop_length_m", "max_distance_m", "corner_radius_m",
//                            "clockwise", "drive_time_s", "start_wait_s", "accel_max_mps2",
//                            "decel_max_mps2", "lateral_accel_max_mps2", "grade_amplitude",
//                            "stops": [{"at_m", "duration_s"}]}},   (vehicle only)
//     "imu": {"rate_hz", "gyro_arw_mdps_rthz", "gyro_bis_dph" (number or [x, y, z]),
//             "gyro_bias_correlation_s", "gyro_turn_on_bias_dps", "accel_noise_mps2_rthz",
//             "accel_bias_mps2", "earth_rate", "write"},              (vehicle only)
//     "wheels": {"rate_hz", "track_width_m", "circumference_m", "ticks_per_revolution",
//                "scale_error_left", "scale_error_right", "write"},  (vehicle only)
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
//
// The simulator keeps every epoch and sample of a run in memory, so the
// counts are bounded, not only the values: time.duration_s x time.rate_hz at
// most kMaxScenarioEpochs GNSS epochs, and duration x imu/wheels rate_hz at
// most kMaxScenarioSensorSamples samples each (a duration of 1e9 s once ran
// without limit).
#pragma once

#include <string>

#include "dualheading/io/scenario.h"

namespace dualheading::io {

// 100000 epochs: 27.8 h at 1 Hz, 2.8 h at 10 Hz.
inline constexpr double kMaxScenarioEpochs = 1e5;
// 1e7 samples: 13.9 h of a 200 Hz IMU.
inline constexpr double kMaxScenarioSensorSamples = 1e7;

// Reads and validates the file. Throws ParseError naming the file and the
// offending JSON key (line 0; JSON syntax errors give the line).
Scenario ReadScenarioJson(const std::string& path);
// The same from JSON text; `name` is used in error messages.
Scenario ParseScenarioJson(const std::string& text, const std::string& name);

}  // namespace dualheading::io
