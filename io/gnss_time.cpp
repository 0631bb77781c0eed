// GnssTime arithmetic and conversions between week/tow, calendar and scales.
#include "dualheading/io/gnss_time.h"

#include <array>
#include <cmath>
#include <cstdio>

#include "dualheading/io/constants.h"

namespace dualheading::io {
namespace {

constexpr std::int64_t kSecondsPerWeekInt = 604800;
constexpr std::int64_t kGpsEpochDaysFrom1970 = 3657;  // 1980-01-06

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
std::int64_t DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void CivilFromDays(std::int64_t z, int* y, int* m, int* d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yoe + era * 400 + (*m <= 2));
}

// UTC dates (as seconds from the GPS epoch on the UTC calendar) from which
// GPS - UTC took the value in the second column.
struct LeapEntry {
  int year, month, day, gps_minus_utc_s;
};
constexpr std::array<LeapEntry, 18> kLeapTable = {{
    {1981, 7, 1, 1},
    {1982, 7, 1, 2},
    {1983, 7, 1, 3},
    {1985, 7, 1, 4},
    {1988, 1, 1, 5},
    {1990, 1, 1, 6},
    {1991, 1, 1, 7},
    {1992, 7, 1, 8},
    {1993, 7, 1, 9},
    {1994, 7, 1, 10},
    {1996, 1, 1, 11},
    {1997, 7, 1, 12},
    {1999, 1, 1, 13},
    {2006, 1, 1, 14},
    {2009, 1, 1, 15},
    {2012, 7, 1, 16},
    {2015, 7, 1, 17},
    {2017, 1, 1, 18},
}};

std::int64_t CalendarDaySeconds(int y, int m, int d) {
  return (DaysFromCivil(y, m, d) - kGpsEpochDaysFrom1970) * 86400;
}

// Leap seconds for an instant given on the UTC calendar (seconds since the
// GPS epoch counted on that calendar).
int LeapSecondsForUtc(std::int64_t utc_calendar_s) {
  int leap = 0;
  for (const auto& e : kLeapTable) {
    if (utc_calendar_s >= CalendarDaySeconds(e.year, e.month, e.day)) leap = e.gps_minus_utc_s;
  }
  return leap;
}

}  // namespace

GnssTime::GnssTime(std::int64_t whole_s, double fraction_s) {
  const double fl = std::floor(fraction_s);
  whole_s_ = whole_s + static_cast<std::int64_t>(fl);
  fraction_s_ = fraction_s - fl;
  if (fraction_s_ >= 1.0) {  // guard against rounding to exactly 1
    fraction_s_ -= 1.0;
    ++whole_s_;
  }
}

GnssTime GnssTime::FromGpsSeconds(std::int64_t whole_s, double fraction_s) {
  return GnssTime(whole_s, fraction_s);
}

double GnssTime::ScaleToGpst_s(TimeScale scale, std::int64_t approx_gps_s) {
  switch (scale) {
    case TimeScale::kGps:
    case TimeScale::kGalileo:
      return 0.0;
    case TimeScale::kBeidou:
      return -kBdtMinusGpst_s;
    case TimeScale::kUtc:
      return LeapSecondsForUtc(approx_gps_s);
    case TimeScale::kGlonass:
      return LeapSecondsForUtc(approx_gps_s - 3 * 3600) - 3.0 * 3600.0;
  }
  return 0.0;
}

GnssTime GnssTime::FromWeekTow(int week, double tow_s, TimeScale scale) {
  int gps_week = week;
  if (scale == TimeScale::kGalileo) gps_week += kGalileoWeekOffset;
  if (scale == TimeScale::kBeidou) gps_week += kBeidouWeekOffset;
  const double whole = std::floor(tow_s);
  const std::int64_t s =
      static_cast<std::int64_t>(gps_week) * kSecondsPerWeekInt + static_cast<std::int64_t>(whole);
  GnssTime t(s, tow_s - whole);
  if (scale == TimeScale::kBeidou) t += -kBdtMinusGpst_s;
  return t;
}

GnssTime GnssTime::FromCalendar(const CalendarTime& c, TimeScale scale) {
  const double whole = std::floor(c.second);
  const std::int64_t s = CalendarDaySeconds(c.year, c.month, c.day) +
                         static_cast<std::int64_t>(c.hour) * 3600 + c.minute * 60 +
                         static_cast<std::int64_t>(whole);
  return GnssTime(s, c.second - whole) + ScaleToGpst_s(scale, s);
}

int GnssTime::Week(TimeScale scale) const {
  GnssTime t = *this;
  if (scale == TimeScale::kBeidou) t += kBdtMinusGpst_s;
  std::int64_t w = t.whole_s_ / kSecondsPerWeekInt;
  if (t.whole_s_ < 0 && t.whole_s_ % kSecondsPerWeekInt != 0) --w;
  if (scale == TimeScale::kGalileo) w -= kGalileoWeekOffset;
  if (scale == TimeScale::kBeidou) w -= kBeidouWeekOffset;
  return static_cast<int>(w);
}

double GnssTime::Tow(TimeScale scale) const {
  GnssTime t = *this;
  if (scale == TimeScale::kBeidou) t += kBdtMinusGpst_s;
  std::int64_t r = t.whole_s_ % kSecondsPerWeekInt;
  if (r < 0) r += kSecondsPerWeekInt;
  return static_cast<double>(r) + t.fraction_s_;
}

CalendarTime GnssTime::ToCalendar(TimeScale scale) const {
  GnssTime t = *this;
  if (scale == TimeScale::kBeidou) t += kBdtMinusGpst_s;
  if (scale == TimeScale::kUtc) t += -GpsUtcLeapSeconds(*this);
  if (scale == TimeScale::kGlonass) t += 3.0 * 3600.0 - GpsUtcLeapSeconds(*this);
  std::int64_t days = t.whole_s_ / 86400;
  std::int64_t sod = t.whole_s_ % 86400;
  if (sod < 0) {
    sod += 86400;
    --days;
  }
  CalendarTime c;
  CivilFromDays(days + kGpsEpochDaysFrom1970, &c.year, &c.month, &c.day);
  c.hour = static_cast<int>(sod / 3600);
  c.minute = static_cast<int>((sod % 3600) / 60);
  c.second = static_cast<double>(sod % 60) + t.fraction_s_;
  return c;
}

std::string GnssTime::ToString(TimeScale scale, int decimals) const {
  // Round first so that 59.9996 s prints as the next minute, not as 60.000.
  const double unit = std::pow(10.0, -decimals);
  const GnssTime rounded = *this + 0.5 * unit;
  CalendarTime c = rounded.ToCalendar(scale);
  c.second = std::floor(c.second / unit) * unit;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02d %02d:%02d:%0*.*f", c.year, c.month, c.day, c.hour,
                c.minute, decimals > 0 ? decimals + 3 : 2, decimals, c.second);
  return buf;
}

GnssTime GnssTime::operator+(double dt_s) const {
  const double whole = std::floor(dt_s);
  return GnssTime(whole_s_ + static_cast<std::int64_t>(whole), fraction_s_ + (dt_s - whole));
}

double GnssTime::operator-(const GnssTime& other) const {
  return static_cast<double>(whole_s_ - other.whole_s_) + (fraction_s_ - other.fraction_s_);
}

int GpsUtcLeapSeconds(const GnssTime& t) {
  // The table is on the UTC calendar; the leap count itself is the shift.
  int leap = 0;
  for (const auto& e : kLeapTable) {
    if (t.WholeSeconds() >= CalendarDaySeconds(e.year, e.month, e.day) + e.gps_minus_utc_s)
      leap = e.gps_minus_utc_s;
  }
  return leap;
}

}  // namespace dualheading::io
