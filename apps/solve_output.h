// What `solve` writes per epoch and at the end, shared by the offline and the
// live loop: a fix as an output record and the summary counts on stderr.
#pragma once

#include <cstdio>

#include "io/heading_csv.h"
#include "solver/heading_fix.h"

namespace dualheading::apps {

io::HeadingRecord ToRecord(const solver::HeadingFix& fix);

// Counts and the circular mean heading of the epochs written.
struct SolveTally {
  long epochs = 0, fixed = 0, floats = 0, sats_sum = 0;
  double sin_sum = 0, cos_sum = 0;

  void Add(const solver::HeadingFix& fix);
  // "epochs .. fixed .. float .. none .." and the mean heading of fixed epochs.
  void Print(std::FILE* out) const;
};

}  // namespace dualheading::apps
