// VarianceFactorEstimator: running SSR / dof with exponential forgetting.
#include "dualheading/solver/dd/variance_factor.h"

#include <algorithm>
#include <cmath>

namespace dualheading::solver {

void VarianceFactorEstimator::Add(double ssr, int dof) {
  if (dof <= 0 || !std::isfinite(ssr) || ssr < 0.0) return;
  const double keep = options_.memory_epochs > 0 ? std::exp(-1.0 / options_.memory_epochs) : 0.0;
  ssr_sum_ = keep * ssr_sum_ + ssr;
  dof_sum_ = keep * dof_sum_ + dof;
}

double VarianceFactorEstimator::factor() const {
  if (!options_.enabled || dof_sum_ < options_.min_dof) return 1.0;
  return std::clamp(ssr_sum_ / dof_sum_, options_.min_factor, options_.max_factor);
}

void VarianceFactorEstimator::AddAndScale(HeadingFix* fix, int estimated_parameters) {
  if (!options_.enabled) return;
  if (fix->status == FixStatus::kFixed) Add(fix->ssr, fix->num_rows - estimated_parameters);
  if (fix->status == FixStatus::kNone) return;
  // The bound depends on the same noise model, so it moves with the factor.
  const double f = factor();
  fix->covariance_deg2 *= f;
  fix->crb_heading_deg *= std::sqrt(f);
  fix->crb_pitch_deg *= std::sqrt(f);
}

}  // namespace dualheading::solver
