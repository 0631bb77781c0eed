// Broadcast atmosphere models for single-frequency code positioning:
// the GPS Klobuchar ionosphere (IS-GPS-200 20.3.3.5.2.5) and the
// Saastamoinen troposphere with a standard atmosphere.
#pragma once

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/nav_data.h"

namespace dualheading::solver {

// Ionospheric group delay [m] on GPS L1 (1575.42 MHz) along the line of sight
// from a receiver at geodetic latitude/longitude [rad] to a satellite at the
// given azimuth/elevation [rad], at GPS time t. For another carrier f multiply
// by (f_L1 / f)^2. Returns 0 when `params` is not valid or the satellite is
// below the horizon.
double KlobucharDelayL1_m(const io::KlobucharParams& params, const io::GnssTime& t, double lat_rad,
                          double lon_rad, double azimuth_rad, double elevation_rad);

// Tropospheric delay [m] (hydrostatic + wet) by the Saastamoinen model with a
// standard atmosphere (1013.25 hPa, 15 degC at sea level, lapse 6.5 K/km,
// 70 % relative humidity) at the receiver's latitude [rad] and height [m],
// mapped by 1/sin(elevation). Returns 0 for elevations <= 0 or heights outside
// [-100 m, 10 km], where the standard atmosphere does not apply.
double SaastamoinenDelay_m(double lat_rad, double height_m, double elevation_rad,
                           double relative_humidity = 0.7);

}  // namespace dualheading::solver
