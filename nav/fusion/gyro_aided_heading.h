// GyroAidedHeading: gyro-validated integer fixing (issue 6, "feedback to the
// solver"). Drives a solver::HeadingPipeline epoch by epoch; before each
// epoch the GyroHeadingPredictor's heading and sigma go in as the pipeline's
// heading prior, so a fix the gyro contradicts is reported as float; after
// it, an accepted fix updates the predictor.
//
// The gyro only knows heading changes, so the first heading must come from
// the GNSS fixes themselves (alignment): a fix is reported fixed only when
// at least alignment_fixes solver fixes of the last alignment_window_s,
// carried to its time by the gyro, agree with it (the newest included), they
// outnumber the ones that do not, and they are independent evidence: the
// vehicle turned by alignment_min_turn_deg between them, or they span
// alignment_min_span_s of satellite motion. Agreement alone is not enough:
// while the geometry stands still (standing, driving straight) a wrong
// integer vector repeats epoch after epoch with the same heading (seen in the
// simulated car at 1 m, GPS L1 only), but a wrong fix does not follow the
// gyro through a turn. Until then fixes are reported as float ("awaiting
// gyro alignment"). If the chain itself is wrong, every right fix is
// rejected; realign_fixes rejected fixes in a row (no accepted fix between,
// within alignment_window_s) that agree with each other the same way start
// it again; max_consecutive_rejections rejected fixes in a row drop it.
// Without a usable prediction (IMU gap or end of log, sigma beyond
// max_prior_sigma_deg) the chain is dropped and the alignment starts again:
// a fix is never reported fixed without the gyro's agreement.
//
// Agreement everywhere is the pipeline's test: |dpsi| <= k hypot(max(sigma_fix,
// floor), sigma_gyro) with k = tracker.temporal_sigma_factor and floor =
// tracker.min_temporal_sigma_deg of the pipeline's options.
//
// Time: IMU sample times are GPS seconds of the week of the GNSS epochs (as
// `simulate` writes them and `fuse` reads them).
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/obs_epoch.h"
#include "dualheading/nav/fusion/gyro_heading_predictor.h"
#include "dualheading/solver/heading/heading_fix.h"
#include "dualheading/solver/heading/heading_pipeline.h"

namespace dualheading::nav {

struct GyroAidedHeadingOptions {
  GyroHeadingPredictorOptions gyro;
  // Gyro bias from the standstill the IMU log starts with (if there is one);
  // otherwise gyro.initial_bias_dps with its sigma.
  bool standstill_bias = true;
  // Alignment: solver fixes that must agree, the span they may come from,
  // and the heading change [deg] or time span [s] they must cover.
  int alignment_fixes = 3;
  double alignment_window_s = 600.0;
  double alignment_min_turn_deg = 30.0;
  double alignment_min_span_s = 300.0;
  // Rejected fixes in a row, agreeing with each other (with the same turn or
  // span), that restart the chain.
  int realign_fixes = 5;
  // Solver fixes rejected in a row that drop the chain even when they do not
  // agree with each other (the gyro itself may be off, e.g. a bias change):
  // the bias sigma is widened to at least gyro.gyro.turn_on_bias_sigma_dps and
  // the alignment starts again.
  int max_consecutive_rejections = 10;
  // A prediction less certain than this [deg] no longer validates anything.
  double max_prior_sigma_deg = 5.0;

  bool IsValid(std::string* why) const;
};

class GyroAidedHeading {
 public:
  using Options = GyroAidedHeadingOptions;

  struct Result {
    // The pipeline's result; pipeline.fix carries the validated status.
    solver::HeadingPipeline::Result pipeline;
    // The solver validated a fix (before the gyro's check).
    bool solver_fixed = false;
    bool prior_set = false;                       // a gyro prior went into the pipeline
    GyroHeadingPredictor::Prediction prediction;  // valid when prior_set
    bool rejected_by_gyro = false;                // solver fix contradicted by the gyro
    bool awaiting_alignment = false;              // solver fix not yet confirmed
    bool aligned_here = false;                    // the chain (re)started at this fix
    std::string message;                          // why the gyro changed the status
  };

  struct Summary {
    int epochs = 0;
    int solver_fixed = 0;                           // fixes the solver validated
    int fixed = 0;                                  // fixes reported fixed after the gyro's check
    int rejected_by_gyro = 0;                       // solver fixes the gyro prior contradicted
    int awaiting_alignment = 0;                     // solver fixes held back before alignment
    int alignments = 0;                             // chain starts (the first one included)
    int realignments = 0;                           // of those, from rejected fixes
    int chain_losses = 0;                           // IMU gap, end of log or sigma too large
    GyroHeadingPredictor::BiasEstimate standstill;  // the start's standstill, if used
    std::string BriefReport() const;
  };

  // `pipeline` must outlive this object; `imu` in time order.
  GyroAidedHeading(const Options& options, solver::HeadingPipeline* pipeline,
                   std::vector<io::ImuSample> imu);

  Result Process(const io::ObsEpoch& base, const io::ObsEpoch* rover);

  const Summary& summary() const { return summary_; }
  const GyroHeadingPredictor& predictor() const { return predictor_; }
  bool aligned() const { return aligned_; }

 private:
  struct Candidate {
    double time_s = 0.0;
    double heading_deg = 0.0;
    double sigma_deg = 0.0;
  };
  double FixSigma(const solver::HeadingFix& fix) const;
  bool Agree(double a_deg, double sigma_a_deg, double b_deg, double sigma_b_deg) const;
  struct Votes {
    int agree = 1, disagree = 0;  // `c` itself agrees
    double turn_deg = 0.0;        // heading change spanned by the agreeing fixes
    double span_s = 0.0;          // time spanned by them
  };
  // Candidates agreeing with `c` once carried to its time by the gyro; first
  // drops those older than alignment_window_s and those the gyro cannot carry.
  Votes Vote(std::deque<Candidate>* pool, const Candidate& c) const;
  bool Confirmed(const Votes& v, int needed) const;
  void StartChain(const Candidate& c);

  Options options_;
  solver::HeadingPipeline* pipeline_;
  GyroHeadingPredictor predictor_;
  bool aligned_ = false;
  std::deque<Candidate> candidates_;  // while not aligned
  std::deque<Candidate> rejected_;    // while aligned, since the last accepted fix
  Summary summary_;
};

}  // namespace dualheading::nav
