// WGS84 conversions via GeographicLib::Geocentric (kept out of the header).
#include "dualheading/solver/gnss/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <algorithm>
#include <cmath>

#include "dualheading/io/constants.h"

namespace dualheading::solver {
namespace {

const GeographicLib::Geocentric& Wgs84() {
  static const GeographicLib::Geocentric earth(io::kWgs84SemiMajor_m, io::kWgs84Flattening);
  return earth;
}

}  // namespace

Geodetic GeodeticFromEcef(const Eigen::Vector3d& pos_ecef_m) {
  Geodetic g;
  Wgs84().Reverse(pos_ecef_m.x(), pos_ecef_m.y(), pos_ecef_m.z(), g.lat_deg, g.lon_deg, g.h_m);
  return g;
}

Eigen::Vector3d EcefFromGeodetic(const Geodetic& geodetic) {
  Eigen::Vector3d p;
  Wgs84().Forward(geodetic.lat_deg, geodetic.lon_deg, geodetic.h_m, p.x(), p.y(), p.z());
  return p;
}

Eigen::Matrix3d RotationEnuFromEcef(double lat_rad, double lon_rad) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  Eigen::Matrix3d r;
  r << -so, co, 0.0,           //
      -sl * co, -sl * so, cl,  //
      cl * co, cl * so, sl;
  return r;
}

AzEl AzimuthElevation(const Eigen::Vector3d& receiver_ecef_m, const Eigen::Vector3d& sat_ecef_m) {
  AzEl out;
  const Eigen::Vector3d los = sat_ecef_m - receiver_ecef_m;
  const double range = los.norm();
  if (receiver_ecef_m.norm() < 1.0e3 || range <= 0.0) {
    out.elevation_rad = io::kPi / 2.0;
    return out;
  }
  const Geodetic g = GeodeticFromEcef(receiver_ecef_m);
  return AzimuthElevationFromEnu(
      RotationEnuFromEcef(g.lat_deg * io::kDegToRad, g.lon_deg * io::kDegToRad) * (los / range));
}

AzEl AzimuthElevationFromEnu(const Eigen::Vector3d& los_enu) {
  AzEl out;
  double az = std::atan2(los_enu.x(), los_enu.y());
  if (az < 0.0) az += 2.0 * io::kPi;
  out.azimuth_rad = az;
  out.elevation_rad = std::asin(std::clamp(los_enu.z(), -1.0, 1.0));
  return out;
}

Eigen::Vector3d RotateForSignalTravel(const Eigen::Vector3d& sat_ecef_m, double travel_time_s,
                                      double omega_radps) {
  const double a = omega_radps * travel_time_s;
  const double c = std::cos(a), s = std::sin(a);
  // Frame rotation by +a about z: x' = c x + s y, y' = -s x + c y.
  return {c * sat_ecef_m.x() + s * sat_ecef_m.y(), -s * sat_ecef_m.x() + c * sat_ecef_m.y(),
          sat_ecef_m.z()};
}

}  // namespace dualheading::solver
