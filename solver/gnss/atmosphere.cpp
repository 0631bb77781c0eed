// Klobuchar and Saastamoinen delays. The Klobuchar algorithm works in
// semicircles as the ICD writes it; only the inputs and output are converted.
#include "dualheading/solver/gnss/atmosphere.h"

#include <algorithm>
#include <cmath>

#include "dualheading/io/constants.h"

namespace dualheading::solver {

double KlobucharDelayL1_m(const io::KlobucharParams& params, const io::GnssTime& t, double lat_rad,
                          double lon_rad, double azimuth_rad, double elevation_rad) {
  if (!params.valid || elevation_rad <= 0.0) return 0.0;
  const double el_sc = elevation_rad / io::kPi;
  // Earth-centred angle between the receiver and the ionospheric pierce point.
  const double psi_sc = 0.0137 / (el_sc + 0.11) - 0.022;
  double phi_i = lat_rad / io::kPi + psi_sc * std::cos(azimuth_rad);
  phi_i = std::clamp(phi_i, -0.416, 0.416);
  const double lambda_i =
      lon_rad / io::kPi + psi_sc * std::sin(azimuth_rad) / std::cos(phi_i * io::kPi);
  // Geomagnetic latitude of the pierce point.
  const double phi_m = phi_i + 0.064 * std::cos((lambda_i - 1.617) * io::kPi);
  double local_time_s = 43200.0 * lambda_i + t.Tow();
  local_time_s -= std::floor(local_time_s / io::kSecondsPerDay) * io::kSecondsPerDay;
  const double slant = 1.0 + 16.0 * std::pow(0.53 - el_sc, 3.0);
  const auto& a = params.alpha;
  const auto& b = params.beta;
  double amplitude_s = a[0] + phi_m * (a[1] + phi_m * (a[2] + phi_m * a[3]));
  double period_s = b[0] + phi_m * (b[1] + phi_m * (b[2] + phi_m * b[3]));
  amplitude_s = std::max(amplitude_s, 0.0);
  period_s = std::max(period_s, 72000.0);
  const double x = 2.0 * io::kPi * (local_time_s - 50400.0) / period_s;
  const double night_s = 5.0e-9;
  const double delay_s = std::abs(x) < 1.57
                             ? night_s + amplitude_s * (1.0 - x * x / 2.0 + x * x * x * x / 24.0)
                             : night_s;
  return io::kSpeedOfLight_mps * slant * delay_s;
}

double SaastamoinenDelay_m(double lat_rad, double height_m, double elevation_rad,
                           double relative_humidity) {
  if (elevation_rad <= 0.0 || height_m < -100.0 || height_m > 1.0e4) return 0.0;
  const double h = std::max(height_m, 0.0);
  const double pressure_hpa = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);
  const double temperature_k = 15.0 - 6.5e-3 * h + 273.16;
  const double water_vapour_hpa =
      6.108 * relative_humidity *
      std::exp((17.15 * temperature_k - 4684.0) / (temperature_k - 38.45));
  const double zenith_angle = io::kPi / 2.0 - elevation_rad;
  const double cos_z = std::cos(zenith_angle);
  const double hydrostatic_m = 0.0022768 * pressure_hpa /
                               (1.0 - 0.00266 * std::cos(2.0 * lat_rad) - 0.00028 * h / 1.0e3) /
                               cos_z;
  const double wet_m = 0.002277 * (1255.0 / temperature_k + 0.05) * water_vapour_hpa / cos_z;
  return hydrostatic_m + wet_m;
}

}  // namespace dualheading::solver
