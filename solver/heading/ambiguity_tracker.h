// AmbiguityTracker: heading through a whole log (DESIGN.md "solver::track").
// SEARCH -> FIXED: the first epoch (and any epoch after a loss) runs the
// full HeadingSolver search; once a validated fix exists its integers are
// kept and later epochs only refine the baseline with them held.
//
// Integers are kept per (satellite, signal) as single-difference-like values
// a_k, defined up to one constant per (system, signal) group: the DD integer
// of row (k, ref) is a_k - a_ref. A change of the reference satellite (the
// builder always takes the highest one) therefore maps the integers,
// N_k,new = N_k,old - N_new,old, instead of dropping the fix. A group whose
// reference has no known integer is differenced against a known member
// ("pivot") instead, by a linear transform of its rows and covariance.
//
// Per epoch in FIXED:
//   1. slips: the LLI slip bit (DdRow::slip / ref_slip), the Doppler-
//      predicted DD phase change (|d dd - (-D dt)| > doppler_slip_cycles),
//      absence from the previous epoch (half-cycle windows, loss of lock):
//      those satellites' integers are forgotten;
//   2. fit of the rows whose integers are held (SphereRefiner::
//      RefineWithIntegers, no search), each row's variance scaled by what
//      its satellite showed lately (SatelliteNoiseModel: slow multipath).
//      While the fit fails its chi^2 test: once, Huber re-weighting of the
//      rows beyond huber_sigma_factor * sigma; then the worst row is taken
//      out, and if the fit without it predicts it within
//      integer_doubt_cycles of its integer it is only set aside for the
//      epoch (integer kept, at most max_set_aside_rows), otherwise its
//      integer is in doubt: forgotten and re-resolved (unflagged slips;
//      beyond outlier_sigma_factor * sigma, at most max_outlier_rows);
//      anything else -> back to SEARCH;
//   3. satellites without an integer (new, slipped) are resolved with the
//      others held: f = dd - h.b-hat with sigma_f^2 = Q + h Sigma_b h^T, taken
//      when sigma_f < max_resolve_sigma_cycles and the nearest integer beats
//      the second nearest by resolve_difference (in (f - n)^2 / sigma_f^2);
//      otherwise that row waits for a later epoch;
//   4. the final fit must pass chi^2, the free-length test (its integers
//      fitted with the length free agree with the given length,
//      AmbiguityValidation::FreeLengthAgrees) and the heading rate bound,
//      else SEARCH.
// A time gap of more than max_gap_factor nominal intervals, or time running
// backwards, restarts the search. A newly searched fix is accepted only if
// it agrees with the previous heading within temporal_sigma_factor sigma plus
// max_heading_rate_dps * dt (and with a heading prior if one was set),
// otherwise it is reported as float and the search repeats next epoch.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/io/signal.h"
#include "dualheading/solver/dd/dd_system.h"
#include "dualheading/solver/heading/heading_fix.h"
#include "dualheading/solver/heading/heading_solver.h"
#include "dualheading/solver/heading/satellite_noise_model.h"

namespace dualheading::solver {

// Per-epoch working types of AmbiguityTracker::Track (ambiguity_tracker.cpp).
namespace tracker_detail {
struct Combo;
struct Fit;
}  // namespace tracker_detail

class AmbiguityTracker {
 public:
  enum class State { kSearch, kFixed };

  // The tracking thresholds: what HeadingPipeline holds (its own `heading`
  // is the search's one source).
  struct Tuning {
    // Nominal epoch interval [s]; 0 learns it as the smallest step seen.
    double nominal_interval_s = 0.0;
    // A step longer than this many intervals forgets every integer.
    double max_gap_factor = 1.5;
    // |residual| > factor * sqrt(Q_ii) marks a held row as an outlier
    // (looked at only while the fit fails its chi^2 test).
    double outlier_sigma_factor = 4.0;
    // Outlier rows re-resolved per epoch before giving up and searching.
    int max_outlier_rows = 2;
    // Chi^2 probability of the tracked fit's test, dof = rows - 2.
    double chi2_probability = 0.999;
    // Held rows needed to keep tracking (fewer: SEARCH).
    int min_held_rows = 4;
    // Resolution of one integer with the others held.
    double max_resolve_sigma_cycles = 0.15;
    double resolve_max_offset_sigma = 3.0;  // |f - n1| <= this * sigma_f
    double resolve_difference = 10.0;       // d(n2) - d(n1) in sigma^2 units
    // Doppler check of the DD phase change between consecutive epochs
    // [cycles]; <= 0 disables it.
    double doppler_slip_cycles = 0.5;
    // Largest plausible heading rate [deg/s] for the temporal checks.
    double max_heading_rate_dps = 90.0;
    double temporal_sigma_factor = 4.0;
    // Floor of the heading sigma [deg] used in the temporal checks (the
    // formal sigma of a good fix is optimistic at the 0.1 deg level).
    double min_temporal_sigma_deg = 0.2;
    // Per-(satellite, signal) variance scales learned from the residuals of
    // accepted tracked fits (time-correlated multipath).
    SatelliteNoiseModel::Options noise;
    // Huber re-weighting of a fit failing chi^2: a row at |z| > this many
    // sigma gets its variance scaled by |z| / factor; 0 disables.
    double huber_sigma_factor = 2.5;
    // |predicted residual| [cycles] of a row taken out of a failing fit up to
    // which its integer is kept (the row only set aside for the epoch);
    // beyond it the integer is re-resolved. Multipath of 4 mm at 30 deg
    // elevation is ~0.1 cycle of L1 DD; a wrong integer is ~1 cycle.
    double integer_doubt_cycles = 0.3;
    // Rows set aside per epoch before giving up and searching.
    int max_set_aside_rows = 3;
  };
  struct Options : Tuning {
    // The search (and baseline length, mounting, pitch band) used in SEARCH.
    HeadingSolver::Options heading;

    bool IsValid(std::string* error) const;
  };

  struct Summary {
    State state_before = State::kSearch;
    State state_after = State::kSearch;
    bool searched = false;          // HeadingSolver ran this epoch
    std::string search_reason;      // why (first epoch, gap, too many outliers, ...)
    HeadingSolver::Summary search;  // valid when searched
    bool time_gap = false;
    bool reference_changed = false;  // some group's reference differs from the last epoch
    int held_rows = 0;               // rows whose integers were carried over
    int resolved_rows = 0;           // integers resolved with the others held
    int unresolved_rows = 0;         // rows left out this epoch
    // Integers forgotten for an LLI slip bit, a Doppler-predicted jump or a
    // residual outlier; (satellite, signal)s new or back since the last epoch.
    int lli_slips = 0, doppler_slips = 0, residual_slips = 0, returned_sats = 0;
    std::vector<io::SatId> reresolved;  // satellites given a new integer (tracking)
    int set_aside_rows = 0;             // rows left out this epoch, integers kept
    bool reweighted = false;            // the Huber re-weighting ran
    double noise_scale = 1.0;           // median learned variance scale
    bool temporal_ok = true;            // a searched fix agreed with the previous heading / prior
    double ssr = 0.0;
    double chi2_threshold = 0.0;
    double total_time_s = 0.0;
    std::string message;  // why the fix is not fixed, if it is not
  };

  explicit AmbiguityTracker(const Options& options);

  // One epoch; epochs must come in time order.
  HeadingFix Process(const DdSystem& system, Summary* summary = nullptr);

  // Heading prior [deg] (e.g. gyro-propagated) for the next Process call
  // only: a searched fix must agree with it, a tracked one is re-searched if
  // it does not.
  void SetHeadingPrior(double heading_deg, double sigma_deg);
  // Takes the integers of `fix` (rows of `system`) as the tracked state, e.g.
  // from another solver; the next epoch is tracked with them.
  void Adopt(const DdSystem& system, const HeadingFix& fix);
  // Forgets everything (state SEARCH).
  void Reset();

  State state() const { return state_; }
  const Options& options() const { return options_; }

 private:
  using Key = std::pair<io::SatId, io::Signal>;
  struct GroupKey {
    io::GnssSystem system;
    io::Signal signal;
    auto operator<=>(const GroupKey&) const = default;
  };
  struct RowMemory {
    double dd_cycles = 0.0;
    double dd_doppler_hz = 0.0;
  };

  // Track's steps (ambiguity_tracker.cpp): 1. ForgetSlips, 2. PivotCombos,
  // 3. FitHeld, 4. ResolveNew, then the final fit.
  HeadingFix Track(const DdSystem& system, Summary* summary, bool* need_search);
  void ForgetSlips(const DdSystem& system, double dt, Summary* summary);
  std::vector<tracker_detail::Combo> PivotCombos(const DdSystem& system);
  std::string FitHeld(const DdSystem& system, const Eigen::Vector3d& b_start,
                      std::vector<tracker_detail::Combo>* combos, std::vector<int>* held,
                      std::vector<int>* set_aside, tracker_detail::Fit* fit, Summary* summary);
  // Feeds the residuals of an accepted fit (rows `used`, set-aside rows
  // predicted) to noise_.
  void LearnNoise(const DdSystem& system, const std::vector<tracker_detail::Combo>& combos,
                  const std::vector<int>& used, const std::vector<int>& set_aside,
                  const tracker_detail::Fit& fit);
  std::vector<int> ResolveNew(const DdSystem& system, const tracker_detail::Fit& fit,
                              const std::vector<int>& held,
                              std::vector<tracker_detail::Combo>* combos, Summary* summary);
  HeadingFix Search(const DdSystem& system, Summary* summary);
  void AdoptIntegers(const DdSystem& system, const Eigen::VectorXd& integers);
  void Remember(const DdSystem& system, const HeadingFix& fix);
  // kNone, or why `fix` is not plausible: kHeadingJump (previous heading
  // plus the rate bound), kGyroDisagrees (the heading prior).
  FixReason HeadingPlausible(const HeadingFix& fix, double dt_s) const;

  Options options_;
  HeadingSolver solver_;
  State state_ = State::kSearch;
  std::map<Key, double> integers_;  // a_k, integral values
  SatelliteNoiseModel noise_;
  std::map<std::tuple<io::SatId, io::SatId, io::Signal>, RowMemory> last_rows_;
  std::map<GroupKey, io::SatId> last_refs_;
  std::optional<io::GnssTime> last_time_;
  double interval_s_ = 0.0;
  // Last fixed solution, for the temporal checks and as a starting point.
  std::optional<io::GnssTime> last_fix_time_;
  double last_heading_deg_ = 0.0, last_sigma_heading_deg_ = 0.0;
  Eigen::Vector3d last_b_enu_m_ = Eigen::Vector3d::Zero();
  double last_ratio_ = 0.0;
  std::optional<std::pair<double, double>> prior_;  // heading, sigma [deg]
};

std::string ToString(AmbiguityTracker::State state);

}  // namespace dualheading::solver
