// Tests of the WGS84 helpers: round trips, known points, ENU rotation, az/el
// and the Earth-rotation correction.
#include "dualheading/solver/gnss/geodesy.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "dualheading/io/constants.h"

namespace dualheading::solver {
namespace {

using io::kDegToRad;

TEST(GeodesyTest, KnownPoints) {
  const double a = io::kWgs84SemiMajor_m;
  const double b = a * (1.0 - io::kWgs84Flattening);
  EXPECT_NEAR((EcefFromGeodetic({0.0, 0.0, 0.0}) - Eigen::Vector3d(a, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((EcefFromGeodetic({0.0, 90.0, 100.0}) - Eigen::Vector3d(0, a + 100, 0)).norm(), 0.0,
              1e-6);
  EXPECT_NEAR((EcefFromGeodetic({90.0, 0.0, 0.0}) - Eigen::Vector3d(0, 0, b)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((EcefFromGeodetic({-90.0, 0.0, -50.0}) - Eigen::Vector3d(0, 0, -b + 50)).norm(), 0.0,
              1e-6);
  // 45 deg latitude on the ellipsoid: N = a / sqrt(1 - e2 sin^2), x = N cos, z = N (1 - e2) sin.
  const double e2 = io::kWgs84Flattening * (2.0 - io::kWgs84Flattening);
  const double s = std::sin(45.0 * kDegToRad);
  const double n = a / std::sqrt(1.0 - e2 * s * s);
  const Eigen::Vector3d p = EcefFromGeodetic({45.0, 0.0, 0.0});
  EXPECT_NEAR(p.x(), n * s, 1e-6);
  EXPECT_NEAR(p.z(), n * (1.0 - e2) * s, 1e-6);
}

TEST(GeodesyTest, RoundTrips) {
  const Geodetic points[] = {{35.134707705, 136.977577939, 104.853},
                             {-33.9, 18.4, 10.0},
                             {0.0, -179.9, -30.0},
                             {89.9999, 45.0, 2000.0},
                             {-89.5, -120.0, 0.0},
                             {51.5, 0.0, 20200e3}};
  for (const auto& g : points) {
    const Geodetic back = GeodeticFromEcef(EcefFromGeodetic(g));
    EXPECT_NEAR(back.lat_deg, g.lat_deg, 1e-10);
    EXPECT_NEAR(back.lon_deg, g.lon_deg, 1e-10);
    EXPECT_NEAR(back.h_m, g.h_m, 1e-6);
  }
  // The bundled base antenna: its RINEX approximate position lies within a
  // few metres of the published geodetic reference.
  const Eigen::Vector3d approx(-3817680.7270, 3562839.5216, 3650159.2407);
  const Eigen::Vector3d ref = EcefFromGeodetic({35.134707705, 136.977577939, 104.853});
  EXPECT_LT((approx - ref).norm(), 20.0);
}

TEST(GeodesyTest, EnuRotationMatchesFiniteDifferences) {
  const Geodetic g{35.13, 136.97, 100.0};
  const Eigen::Matrix3d r = RotationEnuFromEcef(g.lat_deg * kDegToRad, g.lon_deg * kDegToRad);
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d p0 = EcefFromGeodetic(g);
  const Eigen::Vector3d up = r * (EcefFromGeodetic({g.lat_deg, g.lon_deg, g.h_m + 1.0}) - p0);
  EXPECT_NEAR((up - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);
  const Eigen::Vector3d north = r * (EcefFromGeodetic({g.lat_deg + 1e-6, g.lon_deg, g.h_m}) - p0);
  EXPECT_NEAR(north.normalized().y(), 1.0, 1e-6);
  const Eigen::Vector3d east = r * (EcefFromGeodetic({g.lat_deg, g.lon_deg + 1e-6, g.h_m}) - p0);
  EXPECT_NEAR(east.normalized().x(), 1.0, 1e-6);
}

TEST(GeodesyTest, AzimuthElevation) {
  const Geodetic g{35.13, 136.97, 100.0};
  const Eigen::Vector3d rx = EcefFromGeodetic(g);
  const Eigen::Matrix3d r_ecef_enu =
      RotationEnuFromEcef(g.lat_deg * kDegToRad, g.lon_deg * kDegToRad).transpose();
  const double range = 2.2e7;
  // Straight up along the ellipsoid normal.
  const AzEl zenith = AzimuthElevation(rx, rx + r_ecef_enu * Eigen::Vector3d(0, 0, range));
  EXPECT_NEAR(zenith.elevation_rad, io::kPi / 2.0, 1e-9);
  const AzEl zenith2 =
      AzimuthElevation(rx, EcefFromGeodetic({g.lat_deg, g.lon_deg, g.h_m + range}));
  EXPECT_NEAR(zenith2.elevation_rad * io::kRadToDeg, 90.0, 1e-6);
  // Due east at 30 deg elevation; due north-west at 10 deg.
  const double el = 30.0 * kDegToRad;
  const AzEl east = AzimuthElevation(
      rx, rx + r_ecef_enu * Eigen::Vector3d(std::cos(el), 0, std::sin(el)) * range);
  EXPECT_NEAR(east.azimuth_rad * io::kRadToDeg, 90.0, 1e-9);
  EXPECT_NEAR(east.elevation_rad * io::kRadToDeg, 30.0, 1e-9);
  const double az = 315.0 * kDegToRad, el2 = 10.0 * kDegToRad;
  const Eigen::Vector3d dir(std::sin(az) * std::cos(el2), std::cos(az) * std::cos(el2),
                            std::sin(el2));
  const AzEl nw = AzimuthElevation(rx, rx + r_ecef_enu * dir * range);
  EXPECT_NEAR(nw.azimuth_rad * io::kRadToDeg, 315.0, 1e-9);
  EXPECT_NEAR(nw.elevation_rad * io::kRadToDeg, 10.0, 1e-9);
  // Below the horizon.
  const AzEl below = AzimuthElevation(rx, rx - r_ecef_enu * Eigen::Vector3d(0, 0.5, 1) * range);
  EXPECT_LT(below.elevation_rad, 0.0);
  // From the Earth's centre there is no horizon.
  EXPECT_NEAR(AzimuthElevation(Eigen::Vector3d::Zero(), rx).elevation_rad, io::kPi / 2.0, 0.0);
}

TEST(GeodesyTest, EarthRotationDuringTravelIsTheSagnacTerm) {
  const Eigen::Vector3d sat(1.5e7, -1.2e7, 1.8e7);
  const Eigen::Vector3d rx = EcefFromGeodetic({35.13, 136.97, 100.0});
  const double omega = io::kOmegaEarthGps_radps;
  const double tau = (sat - rx).norm() / io::kSpeedOfLight_mps;
  const Eigen::Vector3d rotated = RotateForSignalTravel(sat, tau, omega);
  EXPECT_NEAR(rotated.norm(), sat.norm(), 1e-6);
  EXPECT_DOUBLE_EQ(rotated.z(), sat.z());
  // The textbook first-order Sagnac range correction omega/c (xs yr - ys xr).
  const double sagnac_m = omega / io::kSpeedOfLight_mps * (sat.x() * rx.y() - sat.y() * rx.x());
  EXPECT_GT(std::abs(sagnac_m), 1.0);
  EXPECT_NEAR((rotated - rx).norm() - (sat - rx).norm(), sagnac_m, 2e-3);
  // The frame turns eastwards: a satellite on +x appears at negative y.
  EXPECT_LT(RotateForSignalTravel(Eigen::Vector3d(2.6e7, 0, 0), 0.07, omega).y(), -100.0);
}

}  // namespace
}  // namespace dualheading::solver
