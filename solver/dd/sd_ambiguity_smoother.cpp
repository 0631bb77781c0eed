// SdAmbiguitySmoother: running mean of code-minus-phase SD ambiguities.
#include "dualheading/solver/dd/sd_ambiguity_smoother.h"

#include <cmath>
#include <string>

namespace dualheading::solver {

bool SdAmbiguitySmoother::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (!(max_gap_s > 0.0 && std::isfinite(max_gap_s))) return fail("max_gap_s must be finite, > 0");
  if (!(max_jump_cycles > 0.0 && std::isfinite(max_jump_cycles)))
    return fail("max_jump_cycles must be finite, > 0");
  if (max_epochs < 1) return fail("max_epochs must be >= 1");
  return true;
}

double SdAmbiguitySmoother::Update(const io::SatId& sat, const io::Signal& signal,
                                   const io::GnssTime& time, double sd_ambiguity_cycles,
                                   bool slip) {
  // Drop what has not been seen for a while, once per max_gap_s, so the map
  // holds only satellites in view.
  if (std::abs(time - last_prune_) > options_.max_gap_s) {
    for (auto it = entries_.begin(); it != entries_.end();)
      it = std::abs(time - it->second.last) > options_.max_gap_s ? entries_.erase(it) : ++it;
    last_prune_ = time;
  }
  Entry& e = entries_[{sat, signal}];
  const bool restart =
      e.epochs == 0 || slip || !(time - e.last >= 0.0) || time - e.last > options_.max_gap_s;
  const bool jump =
      !restart && !(std::abs(sd_ambiguity_cycles - e.mean_cycles) <= options_.max_jump_cycles);
  if (jump) ++jumps_;
  if (restart || jump) e.epochs = 0;
  if (e.epochs < options_.max_epochs) ++e.epochs;
  e.mean_cycles += (sd_ambiguity_cycles - e.mean_cycles) / e.epochs;
  e.last = time;
  return e.mean_cycles;
}

int SdAmbiguitySmoother::Epochs(const io::SatId& sat, const io::Signal& signal) const {
  const auto it = entries_.find({sat, signal});
  return it == entries_.end() ? 0 : it->second.epochs;
}

}  // namespace dualheading::solver
