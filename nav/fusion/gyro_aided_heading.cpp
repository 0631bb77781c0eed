// GyroAidedHeading: alignment, gyro prior and chain bookkeeping around the pipeline.
#include "dualheading/nav/fusion/gyro_aided_heading.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "dualheading/io/angles.h"

namespace dualheading::nav {

bool GyroAidedHeadingOptions::IsValid(std::string* why) const {
  if (!gyro.IsValid(why)) return false;
  const auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (alignment_fixes < 2) return fail("alignment needs at least 2 fixes");
  if (!(alignment_window_s > 0.0)) return fail("alignment window must be > 0");
  if (!(alignment_min_turn_deg >= 0.0) || !(alignment_min_span_s >= 0.0))
    return fail("alignment turn and span must be >= 0");
  if (realign_fixes < 2) return fail("realignment needs at least 2 fixes");
  if (max_consecutive_rejections < 1) return fail("max consecutive rejections must be >= 1");
  if (!(max_prior_sigma_deg > 0.0)) return fail("max prior sigma must be > 0");
  return true;
}

std::string GyroAidedHeading::Summary::BriefReport() const {
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "gyro validation: %d epochs, solver fixed %d, fixed %d, rejected by gyro %d, "
                "awaiting alignment %d, alignments %d (re %d), chain losses %d",
                epochs, solver_fixed, fixed, rejected_by_gyro, awaiting_alignment, alignments,
                realignments, chain_losses);
  std::string s = buf;
  if (standstill.ok) {
    std::snprintf(buf, sizeof(buf), "; standstill %.1f s, bias %.5f +- %.5f deg/s",
                  standstill.end_s - standstill.begin_s, standstill.bias_dps, standstill.sigma_dps);
    s += buf;
  }
  return s;
}

GyroAidedHeading::GyroAidedHeading(const Options& options, solver::HeadingPipeline* pipeline,
                                   std::vector<io::ImuSample> imu)
    : options_(options), pipeline_(pipeline), predictor_(options.gyro, std::move(imu)) {
  if (options_.standstill_bias) {
    summary_.standstill = predictor_.DetectInitialStandstill();
    if (summary_.standstill.ok)
      predictor_.SetBias(summary_.standstill.bias_dps, summary_.standstill.sigma_dps);
  }
}

double GyroAidedHeading::FixSigma(const solver::HeadingFix& fix) const {
  const double s = fix.sigma_heading_deg();
  return std::max(pipeline_->options().tracker.min_temporal_sigma_deg, std::isfinite(s) ? s : 0.0);
}

bool GyroAidedHeading::Agree(double a_deg, double sigma_a_deg, double b_deg,
                             double sigma_b_deg) const {
  const double k = pipeline_->options().tracker.temporal_sigma_factor;
  return std::abs(io::AngleDiff_deg(a_deg, b_deg)) <= k * std::hypot(sigma_a_deg, sigma_b_deg);
}

GyroAidedHeading::Votes GyroAidedHeading::Vote(std::deque<Candidate>* pool,
                                               const Candidate& c) const {
  while (!pool->empty() && c.time_s - pool->front().time_s > options_.alignment_window_s)
    pool->pop_front();
  Votes v;
  double turn_min = 0.0, turn_max = 0.0, t_min = c.time_s;
  const double bias = predictor_.bias_dps();
  const double var_bias = predictor_.covariance()(1, 1);
  for (auto it = pool->begin(); it != pool->end();) {
    double change = 0.0;
    if (!predictor_.HeadingChange(it->time_s, c.time_s, bias, &change)) {
      it = pool->erase(it);
      continue;
    }
    const double dt = c.time_s - it->time_s;
    const double sigma =
        std::sqrt(it->sigma_deg * it->sigma_deg + predictor_.GyroVariance(dt) + var_bias * dt * dt);
    if (Agree(it->heading_deg + change, sigma, c.heading_deg, c.sigma_deg)) {
      ++v.agree;
      // change = heading(c) - heading(it) by the gyro, unwrapped.
      turn_min = std::min(turn_min, -change);
      turn_max = std::max(turn_max, -change);
      t_min = std::min(t_min, it->time_s);
    } else {
      ++v.disagree;
    }
    ++it;
  }
  v.turn_deg = turn_max - turn_min;
  v.span_s = c.time_s - t_min;
  return v;
}

bool GyroAidedHeading::Confirmed(const Votes& v, int needed) const {
  return v.agree >= needed && v.agree > v.disagree &&
         (v.turn_deg >= options_.alignment_min_turn_deg ||
          v.span_s >= options_.alignment_min_span_s);
}

void GyroAidedHeading::StartChain(const Candidate& c) {
  predictor_.Initialize(c.time_s, c.heading_deg, c.sigma_deg);
  aligned_ = true;
  candidates_.clear();
  rejected_.clear();
  ++summary_.alignments;
}

GyroAidedHeading::Result GyroAidedHeading::Process(const io::ObsEpoch& base,
                                                   const io::ObsEpoch* rover) {
  Result r;
  ++summary_.epochs;
  const double t = base.time.Tow();
  if (aligned_) {
    r.prediction = predictor_.Predict(t);
    if (r.prediction.ok && r.prediction.sigma_deg <= options_.max_prior_sigma_deg) {
      pipeline_->SetHeadingPrior(r.prediction.heading_deg, r.prediction.sigma_deg);
      r.prior_set = true;
    } else {
      aligned_ = false;
      predictor_.Reset();
      ++summary_.chain_losses;
      r.message = r.prediction.ok ? "gyro prior too uncertain; aligning again"
                                  : "gyro: " + r.prediction.message + "; aligning again";
    }
  }
  r.pipeline = pipeline_->Process(base, rover);
  solver::HeadingFix& fix = r.pipeline.fix;
  r.solver_fixed = fix.status == solver::FixStatus::kFixed || r.pipeline.prior_rejected;
  if (r.solver_fixed) ++summary_.solver_fixed;
  const Candidate c{t, fix.heading_deg, FixSigma(fix)};

  if (r.prior_set) {
    if (fix.status == solver::FixStatus::kFixed) {
      predictor_.Update(t, c.heading_deg, c.sigma_deg);
      rejected_.clear();
    } else if (r.pipeline.prior_rejected) {
      r.rejected_by_gyro = true;
      ++summary_.rejected_by_gyro;
      const Votes v = Vote(&rejected_, c);
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "gyro contradicts the fix: %.2f deg vs predicted %.2f +- %.2f", c.heading_deg,
                    r.prediction.heading_deg, r.prediction.sigma_deg);
      r.message = buf;
      if (Confirmed(v, options_.realign_fixes)) {
        StartChain(c);
        ++summary_.realignments;
        r.aligned_here = true;
        fix.status = solver::FixStatus::kFixed;
        r.message += "; the gyro chain restarts at it";
      } else if (static_cast<int>(rejected_.size()) + 1 >= options_.max_consecutive_rejections) {
        // The gyro may be the one that is off: start over, less sure of the bias.
        aligned_ = false;
        predictor_.Reset();
        predictor_.SetBias(predictor_.bias_dps(),
                           std::max(std::sqrt(predictor_.covariance()(1, 1)),
                                    options_.gyro.gyro.turn_on_bias_sigma_dps));
        candidates_ = std::move(rejected_);
        candidates_.push_back(c);
        rejected_.clear();
        ++summary_.chain_losses;
        r.message += "; too many rejections in a row, aligning again";
      } else {
        rejected_.push_back(c);
      }
    }
  } else if (fix.status == solver::FixStatus::kFixed) {
    // Not aligned: the fix must be confirmed by earlier ones through the gyro.
    const Votes v = Vote(&candidates_, c);
    if (Confirmed(v, options_.alignment_fixes)) {
      StartChain(c);
      r.aligned_here = true;
    } else {
      candidates_.push_back(c);
      fix.status = solver::FixStatus::kFloat;
      r.awaiting_alignment = true;
      ++summary_.awaiting_alignment;
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "awaiting gyro alignment (%d fixes agree, %d not, over %.0f deg and %.0f s)",
                    v.agree, v.disagree, v.turn_deg, v.span_s);
      r.message = buf;
    }
  }
  if (fix.status == solver::FixStatus::kFixed) ++summary_.fixed;
  if (!r.message.empty()) r.pipeline.message = r.message;
  return r;
}

}  // namespace dualheading::nav
