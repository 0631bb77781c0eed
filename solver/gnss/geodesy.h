// Geodesy helpers on the WGS84 ellipsoid: ECEF <-> geodetic, the local ENU
// rotation, satellite azimuth/elevation and the Earth-rotation (Sagnac)
// correction for signal travel time.
#pragma once

#include <Eigen/Core>

namespace dualheading::solver {

// Geodetic coordinates on WGS84: latitude and longitude in degrees, height
// above the ellipsoid in metres.
struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;
};

// WGS84 ECEF [m] -> geodetic. Exact (GeographicLib), valid everywhere incl.
// the poles and the Earth's centre (which maps to lat 90, h = -b).
Geodetic GeodeticFromEcef(const Eigen::Vector3d& pos_ecef_m);
// Geodetic -> WGS84 ECEF [m].
Eigen::Vector3d EcefFromGeodetic(const Geodetic& geodetic);

// Rotation taking ECEF vectors into the local East-North-Up frame at the
// given geodetic latitude/longitude [rad]: v_enu = R_enu_ecef * v_ecef.
Eigen::Matrix3d RotationEnuFromEcef(double lat_rad, double lon_rad);

struct AzEl {
  double azimuth_rad = 0.0;    // from north, clockwise (east positive), [0, 2 pi)
  double elevation_rad = 0.0;  // above the local horizon (ellipsoid normal), [-pi/2, pi/2]
};

// Azimuth and elevation of a satellite seen from a receiver, both ECEF [m].
// A receiver at (or within 1 km of) the Earth's centre has no local horizon:
// the elevation is then reported as pi/2 so that no elevation mask or
// elevation weight rejects satellites before a first position exists.
AzEl AzimuthElevation(const Eigen::Vector3d& receiver_ecef_m, const Eigen::Vector3d& sat_ecef_m);
// The same from a unit line of sight already in local ENU (callers with many
// satellites rotate once per epoch instead of once per satellite).
AzEl AzimuthElevationFromEnu(const Eigen::Vector3d& los_enu);

// Satellite position at transmission, expressed in the ECEF frame of the
// reception instant: the Earth turned by omega * travel_time_s meanwhile, so
// the frame rotates about z by that angle (the Sagnac correction). Apply the
// same rotation to velocity vectors.
Eigen::Vector3d RotateForSignalTravel(const Eigen::Vector3d& sat_ecef_m, double travel_time_s,
                                      double omega_radps);

}  // namespace dualheading::solver
