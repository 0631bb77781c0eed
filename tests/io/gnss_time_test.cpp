// Tests of GnssTime: week/tow, calendar, time scales and sub-ns precision.
#include "dualheading/io/gnss_time.h"

#include <gtest/gtest.h>

namespace dualheading::io {
namespace {

TEST(GnssTime, CalendarRoundTripAndWeekTow) {
  // 2024-06-24 08:20:00 GPST is GPS week 2320, Monday, tow 1*86400 + 30000.
  const GnssTime t = GnssTime::FromCalendar({2024, 6, 24, 8, 20, 0.0});
  EXPECT_EQ(t.Week(), 2320);
  EXPECT_DOUBLE_EQ(t.Tow(), 86400.0 + 8 * 3600 + 20 * 60);
  const CalendarTime c = t.ToCalendar();
  EXPECT_EQ(c.year, 2024);
  EXPECT_EQ(c.month, 6);
  EXPECT_EQ(c.day, 24);
  EXPECT_EQ(c.hour, 8);
  EXPECT_EQ(c.minute, 20);
  EXPECT_EQ(t.ToString(), "2024-06-24 08:20:00.000");
  EXPECT_EQ(GnssTime::FromWeekTow(2320, t.Tow()), t);
}

TEST(GnssTime, GpsEpochIsWeekZero) {
  const GnssTime t = GnssTime::FromCalendar({1980, 1, 6, 0, 0, 0.0});
  EXPECT_EQ(t.WholeSeconds(), 0);
  EXPECT_EQ(t.Week(), 0);
}

TEST(GnssTime, ScalesGalileoBeidouUtc) {
  const GnssTime t = GnssTime::FromWeekTow(2320, 116400.0);
  EXPECT_EQ(t.Week(TimeScale::kGalileo), 2320 - 1024);
  EXPECT_DOUBLE_EQ(t.Tow(TimeScale::kGalileo), 116400.0);
  EXPECT_EQ(t.Week(TimeScale::kBeidou), 2320 - 1356);
  EXPECT_DOUBLE_EQ(t.Tow(TimeScale::kBeidou), 116400.0 - 14.0);
  EXPECT_EQ(GnssTime::FromWeekTow(964, 116386.0, TimeScale::kBeidou), t);
  EXPECT_EQ(GpsUtcLeapSeconds(t), 18);
  const CalendarTime utc = t.ToCalendar(TimeScale::kUtc);
  EXPECT_EQ(utc.hour, 8);
  EXPECT_EQ(utc.minute, 19);
  EXPECT_NEAR(utc.second, 42.0, 1e-9);
  EXPECT_EQ(GnssTime::FromCalendar(utc, TimeScale::kUtc), t);
  EXPECT_EQ(GnssTime::FromCalendar(t.ToCalendar(TimeScale::kGlonass), TimeScale::kGlonass), t);
  // 2012-10-31 (brdc3050.12n) had 16 leap seconds.
  EXPECT_EQ(GpsUtcLeapSeconds(GnssTime::FromCalendar({2012, 10, 31, 0, 0, 0.0})), 16);
}

TEST(GnssTime, SubNanosecondArithmetic) {
  const GnssTime t = GnssTime::FromWeekTow(2320, 116400.0);
  const GnssTime u = t + 1e-10;
  EXPECT_NEAR(u - t, 1e-10, 1e-15);
  const GnssTime v = t + 604800.0 * 3 + 0.123456789012;
  EXPECT_NEAR(v - t, 604800.0 * 3 + 0.123456789012, 1e-12);
  EXPECT_EQ(v.Week(), 2323);
  EXPECT_LT(t, u);
  EXPECT_EQ((t - 0.25).Tow(), 116399.75);
}

}  // namespace
}  // namespace dualheading::io
