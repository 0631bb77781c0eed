// SearchSeed: a candidate baseline direction from a global search (grid or
// DIRECT), to be refined on the sphere.
#pragma once

namespace dualheading::solver {

struct SearchSeed {
  double azimuth_rad = 0.0;    // heading of the baseline, clockwise from north
  double elevation_rad = 0.0;  // pitch of the baseline, up positive
  double cost = 0.0;           // WrappedPhaseCost at the seed
};

}  // namespace dualheading::solver
