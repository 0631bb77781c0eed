// The shared numeric option validator.
#include "apps/option_checks.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "dualheading/io/time_window.h"

namespace dualheading::apps {

std::string ReadableNumber(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", value);
  return buf;
}

namespace {

std::string Limits(double min, double max, LowerBound lower, const std::string& unit) {
  std::string s = (lower == LowerBound::kExclusive ? "(" : "[") + ReadableNumber(min) + ", " +
                  ReadableNumber(max) + "]";
  if (!unit.empty()) s += " " + unit;
  return s;
}

// The value as typed, cut short: a pasted megabyte must not come back whole.
std::string Quoted(const std::string& text) {
  constexpr std::size_t kMaxShown = 24;
  return "'" + (text.size() > kMaxShown ? text.substr(0, kMaxShown) + "..." : text) + "'";
}

}  // namespace

std::string CheckNumber(const std::string& text, double min, double max, bool integer,
                        LowerBound lower, const std::string& unit) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0') return Quoted(text) + " is not a number";
  // strtod takes "nan" and "inf" and sets ERANGE for 1e999: none is a setting.
  if (!std::isfinite(v) || errno == ERANGE)
    return Quoted(text) + " is not a finite number; expected " + Limits(min, max, lower, unit);
  if (integer && v != std::floor(v)) return Quoted(text) + " is not a whole number";
  const bool below = lower == LowerBound::kExclusive ? !(v > min) : v < min;
  if (below || v > max) return ReadableNumber(v) + " is outside " + Limits(min, max, lower, unit);
  return {};
}

CLI::Validator FiniteRange(double min, double max, const std::string& unit, LowerBound lower) {
  return CLI::Validator(
      [=](std::string& text) { return CheckNumber(text, min, max, false, lower, unit); },
      "in " + Limits(min, max, lower, unit));
}

CLI::Validator IntegerRange(long min, long max, const std::string& unit) {
  const auto lo = static_cast<double>(min), hi = static_cast<double>(max);
  return CLI::Validator(
      [=](std::string& text) {
        return CheckNumber(text, lo, hi, true, LowerBound::kInclusive, unit);
      },
      "in " + Limits(lo, hi, LowerBound::kInclusive, unit));
}

CLI::Validator GpstTime() {
  return CLI::Validator(
      [](std::string& text) {
        if (io::ParseGpstTime(text)) return std::string();
        return Quoted(text) + " is not a time; expected " + io::kGpstTimeForms;
      },
      "TIME");
}

}  // namespace dualheading::apps
