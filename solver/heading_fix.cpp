// HeadingFix helpers.
#include "solver/heading_fix.h"

namespace dualheading::solver {

std::string ToString(FixStatus status) {
  switch (status) {
    case FixStatus::kFixed:
      return "fixed";
    case FixStatus::kFloat:
      return "float";
    case FixStatus::kNone:
      return "none";
  }
  return "none";
}

}  // namespace dualheading::solver
