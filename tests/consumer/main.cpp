// Links dualheading::solver from an install tree and uses its public types.
#include <cstdio>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"

int main() {
  using dualheading::io::GnssTime;
  const GnssTime t = GnssTime::FromWeekTow(2320, 116400.0);
  const auto sat = dualheading::io::SatId::Parse("G05");
  if (!sat || t.Week() != 2320) return 1;
  std::printf("consumer ok: %s week %d\n", sat->ToString().c_str(), t.Week());
  return 0;
}
