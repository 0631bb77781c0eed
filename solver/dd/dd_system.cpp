// DdSystem helpers.
#include "dualheading/solver/dd/dd_system.h"

#include <set>

namespace dualheading::solver {

int DdSystem::NumSatellites() const {
  std::set<io::SatId> sats;
  for (const auto& r : rows) {
    sats.insert(r.sat);
    sats.insert(r.ref);
  }
  return static_cast<int>(sats.size());
}

}  // namespace dualheading::solver
