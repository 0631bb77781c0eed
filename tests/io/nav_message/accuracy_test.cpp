// Tests of io/nav_message/accuracy.h: GPS URA and Galileo SISA tables checked
// against IS-GPS-200 20.3.3.3.1.3 and the Galileo OS SIS ICD 5.1.12.
#include "dualheading/io/nav_message/accuracy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dualheading::io {
namespace {

// IS-GPS-200 20.3.3.3.1.3: nominal URA X = 2^(1 + N/2) for N <= 6 and
// 2^(N - 2) for 6 <= N < 15; RINEX writes 2.8, 5.7, 11.3 (one decimal).
TEST(GpsUra, NominalValuesOfTheIcdAndRinex) {
  for (int n = 0; n <= 6; ++n)
    EXPECT_NEAR(GpsUraMetres(n), std::round(10.0 * std::pow(2.0, 1.0 + n / 2.0)) / 10.0, 1e-12)
        << n;
  for (int n = 6; n < 15; ++n) EXPECT_EQ(GpsUraMetres(n), std::pow(2.0, n - 2)) << n;
  EXPECT_EQ(GpsUraMetres(15), 8192.0);  // no accuracy prediction
  for (int n = 0; n <= 15; ++n) EXPECT_EQ(GpsUraIndex(GpsUraMetres(n)), n) << n;
  EXPECT_EQ(GpsUraMetres(-3), 2.0);  // clamped
  EXPECT_EQ(GpsUraMetres(99), 8192.0);
}

// The RTCM decoder had its own table of the ICD's range upper bounds (2.4,
// 3.4, 4.85, ... m), the UBX decoder and writer the nominal values above.
// Same broadcast, different metres: index 0 from RTCM read 2.4 m, which the
// UBX writer re-encoded as index 1. The nominal values are right: they are
// what RINEX navigation files and the UBX path carry.
TEST(GpsUra, UpperBoundsWouldShiftTheIndexTheNominalValuesDoNot) {
  EXPECT_EQ(GpsUraIndex(2.4), 1);  // the old RTCM value of index 0
  EXPECT_EQ(GpsUraIndex(2.0), 0);
  EXPECT_EQ(GpsUraIndex(2.8), 1);
  EXPECT_EQ(GpsUraIndex(4096.0), 14);
  EXPECT_EQ(GpsUraIndex(5000.0), 15);
  // Bug fixed: a negative accuracy (unknown) encoded as the best index 0.
  EXPECT_EQ(GpsUraIndex(-1.0), 15);
  EXPECT_EQ(GpsUraIndex(std::nan("")), 15);
}

// OS SIS ICD 5.1.12: 0-49 1 cm steps, 50-74 2 cm from 0.5 m, 75-99 4 cm from
// 1 m, 100-125 16 cm from 2 m; 126-254 spare, 255 no accuracy prediction.
TEST(GalileoSisa, IcdTableBothWays) {
  EXPECT_EQ(GalileoSisaMetres(0), 0.0);
  EXPECT_NEAR(GalileoSisaMetres(49), 0.49, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(50), 0.50, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(74), 0.98, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(75), 1.00, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(99), 1.96, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(100), 2.00, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(107), 3.12, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(125), 6.00, 1e-12);
  EXPECT_EQ(GalileoSisaMetres(126), -1.0);
  EXPECT_EQ(GalileoSisaMetres(255), -1.0);
  for (int n = 0; n <= 125; ++n) EXPECT_EQ(GalileoSisaIndex(GalileoSisaMetres(n)), n) << n;
  EXPECT_EQ(GalileoSisaIndex(-1.0), 255);
  EXPECT_EQ(GalileoSisaIndex(6.5), 255);
  // Bug fixed: the UBX writer sent the largest SISA, 6.0 m (index 125), as 255.
  EXPECT_EQ(GalileoSisaIndex(6.0), 125);
}

}  // namespace
}  // namespace dualheading::io
