// ObsSummary accumulation and report formatting.
#include "dualheading/io/obs_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dualheading::io {

void ObsSummary::Add(const ObsEpoch& e) {
  if (last_) {
    const double dt = e.time - *last_;
    ++interval_ms_histogram_[std::llround(dt * 1000.0)];
    const std::size_t keep = std::max<std::size_t>(options_.max_gaps_listed, 1);
    if (largest_.size() < keep || dt > largest_.back().duration_s) {
      const Gap g{*last_, dt};
      largest_.insert(
          std::upper_bound(largest_.begin(), largest_.end(), g,
                           [](const Gap& a, const Gap& b) { return a.duration_s > b.duration_s; }),
          g);
      if (largest_.size() > keep) largest_.pop_back();
    }
  }
  if (!first_) first_ = e.time;
  last_ = e.time;
  ++epochs_;
  for (const auto& s : e.sats) {
    auto& st = systems_[s.sat.system];
    st.satellites.insert(s.sat);
    for (const auto& o : s.signals) {
      st.signals.insert(o.signal);
      if (!o.HasPhase()) continue;
      ++st.phase_obs;
      if (o.phase_lli & kLliSlip) ++st.slip_flags;
      if (o.phase_lli & kLliHalfCycle) ++st.half_cycle_flags;
    }
  }
}

double ObsSummary::MedianInterval_s() const {
  std::size_t n = 0;
  for (const auto& [ms, c] : interval_ms_histogram_) n += c;
  if (n == 0) return 0.0;
  const std::size_t target = (n - 1) / 2;  // lower median: an interval that occurred
  std::size_t seen = 0;
  for (const auto& [ms, c] : interval_ms_histogram_) {
    seen += c;
    if (seen > target) return static_cast<double>(ms) / 1000.0;
  }
  return 0.0;
}

double ObsSummary::NominalInterval_s() const {
  return source_.header_interval_s > 0 ? source_.header_interval_s : MedianInterval_s();
}

double ObsSummary::Rate_hz() const {
  const double dt = NominalInterval_s();
  return dt > 0 ? 1.0 / dt : 0.0;
}

std::size_t ObsSummary::GapCount() const {
  const double nominal = NominalInterval_s();
  if (nominal <= 0) return 0;
  std::size_t n = 0;
  for (const auto& [ms, c] : interval_ms_histogram_)
    if (static_cast<double>(ms) / 1000.0 > options_.gap_factor * nominal) n += c;
  return n;
}

std::vector<ObsSummary::Gap> ObsSummary::LargestGaps() const {
  std::vector<Gap> out;
  const double nominal = NominalInterval_s();
  if (nominal <= 0) return out;
  for (const auto& g : largest_)
    if (g.duration_s > options_.gap_factor * nominal) out.push_back(g);
  return out;
}

std::string ObsSummary::Report() const {
  std::string r;
  char b[256];
  auto line = [&](const char* key, const std::string& value) {
    std::snprintf(b, sizeof(b), "  %-18s %s\n", key, value.c_str());
    r += b;
  };
  r += source_.name + "\n";
  line("format", source_.format);
  if (!source_.receiver.empty()) line("receiver", source_.receiver);
  if (!source_.marker.empty()) line("marker", source_.marker);
  line("epochs", std::to_string(epochs_));
  if (first_) {
    line("first epoch", first_->ToString() + " GPST");
    line("last epoch", last_->ToString() + " GPST");
    std::snprintf(b, sizeof(b), "%.3f s", Span_s());
    line("span", b);
  }
  std::snprintf(b, sizeof(b), "%.3f s (%g Hz)", MedianInterval_s(),
                MedianInterval_s() > 0 ? 1.0 / MedianInterval_s() : 0.0);
  line("median interval", b);
  const auto gaps = LargestGaps();
  std::snprintf(b, sizeof(b), "%zu (interval > %.1f x %.3f s)", GapCount(), options_.gap_factor,
                NominalInterval_s());
  line("gaps", b);
  for (const auto& g : gaps) {
    std::snprintf(b, sizeof(b), "%.3f s after %s", g.duration_s, g.start.ToString().c_str());
    line("", b);
  }
  for (const auto& [sys, st] : systems_) {
    std::string sigs;
    for (const auto& s : st.signals) {
      if (!sigs.empty()) sigs.push_back(' ');
      sigs.push_back(s.band);
      sigs.push_back(s.attribute);
    }
    std::snprintf(b, sizeof(b), "%zu satellites, signals %s", st.satellites.size(), sigs.c_str());
    std::string name = SystemName(sys);
    name.append(" (").push_back(SystemLetter(sys));
    name.push_back(')');
    line(name.c_str(), b);
    std::snprintf(b, sizeof(b), "%zu phase obs, LLI slip %zu, half-cycle %zu", st.phase_obs,
                  st.slip_flags, st.half_cycle_flags);
    line("", b);
  }
  line("events", std::to_string(events_));
  line("warnings", std::to_string(warnings_));
  return r;
}

}  // namespace dualheading::io
