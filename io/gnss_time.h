// GnssTime: an instant on the GPS time scale, precise to well below a
// nanosecond, with week/time-of-week and calendar views in GPS, Galileo,
// BeiDou, GLONASS (UTC(SU) + 3 h) and UTC time.
#pragma once

#include <cstdint>
#include <string>

namespace dualheading::io {

enum class TimeScale { kGps, kGalileo, kBeidou, kGlonass, kUtc };

// Broken-down calendar time; `second` carries the fraction.
struct CalendarTime {
  int year = 1980;
  int month = 1;
  int day = 6;
  int hour = 0;
  int minute = 0;
  double second = 0.0;
};

class GnssTime {
 public:
  GnssTime() = default;

  // week and tow_s counted in `scale` (Galileo and BeiDou weeks start at their
  // own epochs). tow_s may lie outside [0, 604800) and is normalised.
  static GnssTime FromWeekTow(int week, double tow_s, TimeScale scale = TimeScale::kGps);
  // Calendar date and time read in `scale`. UTC and GLONASS use the leap
  // second table (valid from 1980 to the last announced leap second, 2017).
  static GnssTime FromCalendar(const CalendarTime& calendar, TimeScale scale = TimeScale::kGps);
  // Seconds since the GPS epoch 1980-01-06 00:00:00 GPST.
  static GnssTime FromGpsSeconds(std::int64_t whole_s, double fraction_s = 0.0);

  int Week(TimeScale scale = TimeScale::kGps) const;
  double Tow(TimeScale scale = TimeScale::kGps) const;  // [0, 604800) s
  CalendarTime ToCalendar(TimeScale scale = TimeScale::kGps) const;
  // "2024-06-24 08:20:00.000" in the given scale.
  std::string ToString(TimeScale scale = TimeScale::kGps, int decimals = 3) const;

  std::int64_t WholeSeconds() const { return whole_s_; }
  double FractionSeconds() const { return fraction_s_; }  // [0, 1)

  GnssTime operator+(double dt_s) const;
  GnssTime operator-(double dt_s) const { return *this + (-dt_s); }
  GnssTime& operator+=(double dt_s) { return *this = *this + dt_s; }
  GnssTime& operator-=(double dt_s) { return *this = *this + (-dt_s); }
  double operator-(const GnssTime& other) const;  // seconds
  auto operator<=>(const GnssTime& other) const = default;
  bool operator==(const GnssTime& other) const = default;

 private:
  GnssTime(std::int64_t whole_s, double fraction_s);
  // Scale offset: seconds to add to a reading in `scale` to get GPST.
  static double ScaleToGpst_s(TimeScale scale, std::int64_t approx_gps_s);

  std::int64_t whole_s_ = 0;
  double fraction_s_ = 0.0;
};

// GPS-UTC leap seconds in force at the given GPS instant (0 before 1981-07).
int GpsUtcLeapSeconds(const GnssTime& t);

}  // namespace dualheading::io
