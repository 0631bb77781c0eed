// UnwrapHeadingSeries: the heading of a solution file as one continuous
// curve for figures and comparisons, without the whole turns that noisy
// float headings (sigma of tens of degrees) add when every epoch is
// unwrapped against the one before (a static log once drew a ~730 deg run).
#pragma once

#include <vector>

#include "dualheading/io/csv/heading_csv.h"

namespace dualheading::io {

// One value per record [deg]; NaN for `none` records. Fixed epochs are
// unwrapped by continuity among themselves; each float epoch is put within
// 180 deg of the fixed heading in force (the last one before it, the first
// one for floats before any fix); without any fixed epoch, every heading
// lies within 180 deg of their circular mean. Whole turns then bring the
// median into [0, 360).
std::vector<double> UnwrapHeadingSeries(const std::vector<HeadingRecord>& records);

// Continuity unwrapping of plain angles (each within 180 deg of the last
// finite one), median brought into [0, 360); NaN entries stay NaN and do not
// break it. For series of one quality (a fused heading).
std::vector<double> UnwrapAngles(const std::vector<double>& angles_deg);

}  // namespace dualheading::io
