// AmbiguityTracker on simulated sequences (rotating baseline, rising and
// setting satellites, reference changes, slips, loss-of-lock windows, a gap)
// and, through HeadingPipeline, on the real Septentrio sample.
#include "dualheading/solver/heading/ambiguity_tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/solver/gnss/epoch_pairer.h"
#include "dualheading/solver/heading/heading_pipeline.h"
#include "dualheading/solver/heading/heading_solver.h"
#include "dualheading/solver/heading/sphere_refiner.h"
#include "dualheading/solver/sim/dd_simulation.h"
#include "test_paths.h"

namespace dualheading::solver {
namespace {

using io::GnssSystem;
using io::SatId;

// A satellite moving linearly in azimuth and elevation over [rise, set).
struct SimTrack {
  SatId sat;
  double az0_deg, az_rate_dps, el0_deg, el_rate_dps;
  double rise_s = -1.0, set_s = 1e9;
};

enum class SlipKind { kFlagged, kUnflagged };
struct SlipEvent {
  double t_s;
  SatId sat;
  int cycles;
  SlipKind kind;
};

struct Epoch {
  double t_s;
  DdSystem system;
  std::map<std::pair<SatId, SatId>, double> truth;  // (sat, ref) -> DD integer
  double heading_deg;
};

// Builds a sequence: DdSimulator draws the geometry and noise of each epoch;
// its random integers are replaced by a_sat - a_ref of per-satellite integers
// that stay constant except at slips, so the DD integers are consistent over
// time and across reference changes.
class Scenario {
 public:
  std::vector<SimTrack> tracks;
  std::vector<SlipEvent> slips;
  // (sat, from, to): absent (loss of lock / half-cycle flag) and back with a
  // different integer.
  std::vector<std::tuple<SatId, double, double, int>> outages;
  std::pair<double, double> gap = {-1, -1};  // no epochs of one receiver
  int num_epochs = 300;
  bool doppler = true;
  double length_m = 1.0;
  // Time-correlated phase error per satellite (first-order Gauss-Markov,
  // zenith sigma in cycles of its single difference, scaled by 1 / sin(el)),
  // on top of the nominal white noise the DD covariance describes.
  double multipath_cycles = 0.0;
  double multipath_tau_s = 30.0;

  static double HeadingAt(double t) { return io::Wrap360_deg(40.0 + 6.0 * t); }
  static double PitchAt(double t) { return 3.0 * std::sin(t / 20.0); }

  std::vector<Epoch> Build(unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> amb(-40, 40);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::map<SatId, int> a;
    std::map<SatId, double> mp;  // unit Gauss-Markov state
    for (const auto& tr : tracks) a[tr.sat] = amb(rng);
    for (const auto& tr : tracks) mp[tr.sat] = gauss(rng);
    const double mp_keep = std::exp(-1.0 / multipath_tau_s);
    DdSimulator::Options opt;
    std::vector<Epoch> out;
    for (int k = 0; k < num_epochs; ++k) {
      const double t = k;
      std::set<SatId> flagged;
      for (const auto& s : slips) {
        if (s.t_s == t) {
          a[s.sat] += s.cycles;
          if (s.kind == SlipKind::kFlagged) flagged.insert(s.sat);
        }
      }
      for (const auto& [sat, from, to, jump] : outages)
        if (t == to) a[sat] += jump;
      for (auto& [sat, u] : mp) u = mp_keep * u + std::sqrt(1.0 - mp_keep * mp_keep) * gauss(rng);
      if (t >= gap.first && t <= gap.second) continue;
      std::vector<SimSatellite> sky;
      for (const auto& tr : tracks) {
        if (t < tr.rise_s || t >= tr.set_s) continue;
        bool out_now = false;
        for (const auto& [sat, from, to, jump] : outages)
          out_now = out_now || (sat == tr.sat && t >= from && t < to);
        if (out_now) continue;
        SimSatellite s;
        s.sat = tr.sat;
        s.azimuth_rad = (tr.az0_deg + tr.az_rate_dps * t) * io::kDegToRad;
        s.elevation_rad = (tr.el0_deg + tr.el_rate_dps * t) * io::kDegToRad;
        if (s.elevation_rad < 10.0 * io::kDegToRad) continue;
        sky.push_back(s);
      }
      const Eigen::Vector3d b = DdSimulator::Baseline(length_m, HeadingAt(t), PitchAt(t));
      auto sim = DdSimulator::Simulate(sky, b, opt, rng);
      Epoch e;
      e.t_s = t;
      e.heading_deg = HeadingAt(t);
      e.system = sim.system;
      e.system.time = io::GnssTime::FromWeekTow(2300, 100000.0 + t);
      const Eigen::Vector3d b_before =
          DdSimulator::Baseline(length_m, HeadingAt(t - 0.5), PitchAt(t - 0.5));
      const Eigen::Vector3d b_after =
          DdSimulator::Baseline(length_m, HeadingAt(t + 0.5), PitchAt(t + 0.5));
      for (int i = 0; i < e.system.NumRows(); ++i) {
        DdRow& r = e.system.rows[i];
        const double n = a[r.sat] - a[r.ref];
        r.dd_cycles += n - sim.true_integers(i);
        if (multipath_cycles > 0.0)
          r.dd_cycles += multipath_cycles * (mp[r.sat] / std::sin(r.elevation_rad) -
                                             mp[r.ref] / std::sin(r.ref_elevation_rad));
        r.slip = flagged.count(r.sat) > 0;
        r.ref_slip = flagged.count(r.ref) > 0;
        r.dd_doppler_hz = doppler ? -r.h_enu_cpm.dot(b_after - b_before) + 0.05 * gauss(rng)
                                  : std::numeric_limits<double>::quiet_NaN();
        e.truth[{r.sat, r.ref}] = n;
      }
      out.push_back(std::move(e));
    }
    return out;
  }
};

SatId G(int prn) { return SatId{GnssSystem::kGps, prn}; }
SatId E(int prn) { return SatId{GnssSystem::kGalileo, prn}; }

// GPS + Galileo; G1 (the GPS reference) sinks while G2 rises past it at
// t = 150 s (reference change), G9 rises at 50 s, G8 sets at 200 s; E1 (the
// Galileo reference) sets at 120 s (reference change by setting).
Scenario BaseScenario() {
  Scenario s;
  s.tracks = {
      {G(1), 10, 0.02, 80, -0.2},     {G(2), 130, 0.02, 50, 0.0},
      {G(3), 200, -0.01, 35, 0.02},   {G(4), 280, 0.01, 25, 0.01},
      {G(5), 60, 0.0, 45, -0.02},     {G(6), 320, 0.01, 60, -0.03},
      {G(7), 170, 0.0, 20, 0.03},     {G(8), 100, 0.0, 30, -0.01, -1, 200},
      {G(9), 240, 0.0, 15, 0.05, 50}, {E(1), 30, 0.0, 75, -0.01, -1, 120},
      {E(2), 150, 0.02, 55, 0.0},     {E(3), 260, 0.0, 40, 0.01},
      {E(4), 350, 0.0, 30, 0.0},      {E(5), 90, 0.0, 20, 0.04},
  };
  return s;
}

Scenario SlipScenario() {
  Scenario s = BaseScenario();
  s.slips = {{60, G(3), 1, SlipKind::kUnflagged},
             {90, G(5), 5, SlipKind::kUnflagged},
             {110, G(4), -2, SlipKind::kFlagged},
             {130, G(1), 3, SlipKind::kFlagged},  // the GPS reference at that time
             {170, E(3), -1, SlipKind::kUnflagged}};
  s.outages = {{G(6), 70, 80, 4}, {E(4), 180, 186, -3}};
  s.gap = {230, 239};
  return s;
}

AmbiguityTracker::Options TrackerOptions(double length_m) {
  AmbiguityTracker::Options opt;
  opt.heading.baseline_length_m = length_m;
  return opt;
}

struct RunStats {
  int epochs = 0, fixed_after_first = 0, wrong_fixes = 0, wrong_integers = 0;
  double sq_err = 0.0;
  int num_err = 0;
  std::vector<AmbiguityTracker::Summary> summaries;
  std::vector<HeadingFix> fixes;
  double Rmse() const { return std::sqrt(sq_err / std::max(1, num_err)); }
};

RunStats RunTracker(const std::vector<Epoch>& epochs, const AmbiguityTracker::Options& opt) {
  AmbiguityTracker tracker(opt);
  RunStats st;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    AmbiguityTracker::Summary s;
    const HeadingFix fix = tracker.Process(epochs[k].system, &s);
    ++st.epochs;
    if (fix.status == FixStatus::kFixed) {
      if (k > 0) ++st.fixed_after_first;
      const double err = std::abs(io::AngleDiff_deg(fix.heading_deg, epochs[k].heading_deg));
      if (err > 1.0) ++st.wrong_fixes;
      st.sq_err += err * err;
      ++st.num_err;
      for (int i = 0; i < epochs[k].system.NumRows(); ++i) {
        const DdRow& r = epochs[k].system.rows[i];
        if (std::isfinite(fix.ambiguities(i)) &&
            fix.ambiguities(i) != epochs[k].truth.at({r.sat, r.ref}))
          ++st.wrong_integers;
      }
    }
    st.summaries.push_back(s);
    st.fixes.push_back(fix);
  }
  return st;
}

int IndexAt(const std::vector<Epoch>& epochs, double t) {
  for (std::size_t k = 0; k < epochs.size(); ++k)
    if (epochs[k].t_s == t) return static_cast<int>(k);
  return -1;
}

bool Reresolved(const AmbiguityTracker::Summary& s, const SatId& sat) {
  return std::find(s.reresolved.begin(), s.reresolved.end(), sat) != s.reresolved.end();
}

class TrackerSequenceTest : public ::testing::TestWithParam<bool> {};

TEST_P(TrackerSequenceTest, SlipsGapsAndReferenceChangesWithoutWrongFix) {
  Scenario sc = SlipScenario();
  sc.doppler = GetParam();
  const auto epochs = sc.Build(7);
  const auto opt = TrackerOptions(sc.length_m);
  const RunStats st = RunTracker(epochs, opt);

  // No wrong fix, no wrong integer in any fixed epoch.
  EXPECT_EQ(st.wrong_fixes, 0);
  EXPECT_EQ(st.wrong_integers, 0);
  // Availability after the first epoch (the gap's epochs do not exist).
  const double availability = static_cast<double>(st.fixed_after_first) / (st.epochs - 1);
  EXPECT_GE(availability, 0.99);
  int searches = 0;
  for (const auto& s : st.summaries) searches += s.searched;
  std::printf("doppler %d: availability %.4f, searches %d, RMSE %.4f deg\n", sc.doppler,
              availability, searches, st.Rmse());

  // Each slip: caught at its epoch, re-resolved to the new integer without
  // a search (checked by wrong_integers above), and the fix kept.
  for (const auto& slip : sc.slips) {
    const int k = IndexAt(epochs, slip.t_s);
    ASSERT_GE(k, 0);
    const auto& s = st.summaries[k];
    SCOPED_TRACE("slip of " + slip.sat.ToString() + " at " + std::to_string(slip.t_s));
    EXPECT_FALSE(s.searched) << s.search_reason;
    EXPECT_EQ(st.fixes[k].status, FixStatus::kFixed);
    if (slip.kind == SlipKind::kFlagged) {
      EXPECT_GE(s.lli_slips, 1);
    } else {
      EXPECT_GE(s.doppler_slips + s.residual_slips, 1);
      if (!sc.doppler) {
        EXPECT_GE(s.residual_slips, 1);
      }
    }
    // The slipped satellite got a new integer (the reference's slip shows as
    // its new pivot difference).
    EXPECT_TRUE(Reresolved(s, slip.sat));
  }
  // Loss-of-lock windows: back with a new integer, resolved with the others held.
  for (const auto& [sat, from, to, jump] : sc.outages) {
    const int k = IndexAt(epochs, to);
    EXPECT_FALSE(st.summaries[k].searched);
    EXPECT_TRUE(Reresolved(st.summaries[k], sat)) << sat.ToString();
    // Absent while out.
    const int kin = IndexAt(epochs, from + 1);
    for (const auto& sid : st.fixes[kin].sats) EXPECT_NE(sid, sat);
  }
  // Rising satellite: resolved with the others held.
  EXPECT_TRUE(Reresolved(st.summaries[IndexAt(epochs, 50)], G(9)));
  // Reference changes keep the fix without a search.
  int ref_changes = 0;
  for (std::size_t k = 1; k < st.summaries.size(); ++k) {
    const auto& s = st.summaries[k];
    if (!s.reference_changed || s.time_gap) continue;
    ++ref_changes;
    EXPECT_FALSE(s.searched) << "epoch " << k << ": " << s.search_reason;
    EXPECT_EQ(st.fixes[k].status, FixStatus::kFixed);
  }
  EXPECT_GE(ref_changes, 2);
  // The gap restarts the search.
  const int after_gap = IndexAt(epochs, sc.gap.second + 1);
  EXPECT_TRUE(st.summaries[after_gap].time_gap);
  EXPECT_TRUE(st.summaries[after_gap].searched);

  // At least as accurate as instantaneous.
  HeadingSolver solver(opt.heading);
  double sq = 0.0;
  int num = 0, inst_fixed = 0, inst_wrong = 0;
  for (const auto& e : epochs) {
    const HeadingFix f = solver.Solve(e.system);
    if (f.status != FixStatus::kFixed) continue;
    ++inst_fixed;
    const double err = std::abs(io::AngleDiff_deg(f.heading_deg, e.heading_deg));
    if (err > 1.0) ++inst_wrong;
    sq += err * err;
    ++num;
  }
  const double rmse_inst = std::sqrt(sq / std::max(1, num));
  std::printf("instantaneous: fixed %d / %zu, wrong %d, RMSE %.4f deg\n", inst_fixed, epochs.size(),
              inst_wrong, rmse_inst);
  EXPECT_LE(st.Rmse(), rmse_inst * 1.01);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutDoppler, TrackerSequenceTest, ::testing::Bool());

TEST(AmbiguityTrackerTest, TrackedEpochsDoNotSearchAndAreFast) {
  const Scenario sc = BaseScenario();
  const auto epochs = sc.Build(11);
  AmbiguityTracker tracker(TrackerOptions(sc.length_m));
  double tracked_s = 0.0, searched_s = 0.0;
  int tracked = 0, searched = 0, compared = 0;
  for (const auto& e : epochs) {
    AmbiguityTracker::Summary s;
    const HeadingFix fix = tracker.Process(e.system, &s);
    EXPECT_EQ(fix.status, FixStatus::kFixed);
    // The tracked fit is the optimum Ceres finds with the same integers.
    if (!s.searched && fix.ambiguities.allFinite()) {
      SphereRefiner::Options ropt;
      const auto ref = SphereRefiner::RefineWithIntegers(e.system, sc.length_m, fix.baseline_enu_m,
                                                         fix.ambiguities, ropt);
      ASSERT_TRUE(ref.converged);
      EXPECT_LT(std::abs(io::AngleDiff_deg(ref.heading_deg, fix.heading_deg)), 1e-5);
      EXPECT_NEAR(ref.ssr, fix.ssr, 1e-6 * (1.0 + ref.ssr));
      EXPECT_NEAR(ref.covariance_deg2(0, 0), fix.covariance_deg2(0, 0),
                  1e-3 * ref.covariance_deg2(0, 0));
      ++compared;
    }
    (s.searched ? searched_s : tracked_s) += s.total_time_s;
    (s.searched ? searched : tracked) += 1;
  }
  EXPECT_EQ(searched, 1);
  EXPECT_GT(compared, 250);
  EXPECT_EQ(tracker.state(), AmbiguityTracker::State::kFixed);
  std::printf("search %.1f us, tracked epoch mean %.1f us\n", 1e6 * searched_s,
              1e6 * tracked_s / std::max(1, tracked));
}

// A wrong integer set handed to the tracker is dropped once the rotation
// makes its residuals grow, and the tracker recovers the right heading.
TEST(AmbiguityTrackerTest, WrongFixDoesNotPropagate) {
  // Few satellites, so that a wrong minimum passes the chi^2 test at first.
  Scenario sc = BaseScenario();
  sc.tracks.resize(6);
  // The first seed whose epoch 0 has such a minimum (deterministic).
  std::vector<Epoch> epochs;
  SphereRefiner::Result wrong;
  double chi2 = 0.0;
  for (unsigned seed = 13; seed < 60; ++seed) {
    epochs = sc.Build(seed);
    const DdSystem& sys = epochs[0].system;
    chi2 = AmbiguityValidation::Chi2Quantile(0.999, sys.NumRows() - 2);
    SphereRefiner::Options ropt;
    ropt.compute_covariance = false;
    wrong = SphereRefiner::Result();
    wrong.ssr = std::numeric_limits<double>::infinity();
    for (double hd = 0; hd < 360; hd += 0.5) {
      if (std::abs(io::AngleDiff_deg(hd, epochs[0].heading_deg)) < 5.0) continue;
      SearchSeed sd;
      sd.azimuth_rad = hd * io::kDegToRad;
      sd.elevation_rad = 0.0;
      const auto r = SphereRefiner::Refine(sys, sc.length_m, sd, ropt);
      if (r.converged && std::abs(io::AngleDiff_deg(r.heading_deg, epochs[0].heading_deg)) > 3.0 &&
          r.ssr < wrong.ssr)
        wrong = r;
    }
    if (wrong.ssr < chi2) break;
  }
  ASSERT_LT(wrong.ssr, chi2);
  const auto opt = TrackerOptions(sc.length_m);
  const DdSystem& sys0 = epochs[0].system;
  std::printf("wrong minimum: heading %.2f (truth %.2f), SSR %.2f, %d rows\n", wrong.heading_deg,
              epochs[0].heading_deg, wrong.ssr, sys0.NumRows());
  HeadingFix seeded;
  seeded.time = sys0.time;
  seeded.status = FixStatus::kFixed;
  seeded.heading_deg = wrong.heading_deg;
  seeded.baseline_enu_m = wrong.b_enu_m;
  seeded.ambiguities = wrong.integers;
  AmbiguityTracker tracker(opt);
  tracker.Adopt(sys0, seeded);
  int wrong_fixed = 0, last_wrong = -1, correct_late = 0, initial_wrong_run = 0;
  bool in_initial_run = true;
  for (std::size_t k = 1; k < epochs.size(); ++k) {
    const HeadingFix fix = tracker.Process(epochs[k].system);
    const bool is_wrong = fix.status == FixStatus::kFixed &&
                          std::abs(io::AngleDiff_deg(fix.heading_deg, epochs[k].heading_deg)) > 1.0;
    in_initial_run = in_initial_run && is_wrong;
    initial_wrong_run += in_initial_run;
    if (fix.status != FixStatus::kFixed) continue;
    if (is_wrong) {
      ++wrong_fixed;
      last_wrong = static_cast<int>(k);
    } else if (k >= 100) {
      ++correct_late;
    }
  }
  std::printf(
      "seeded wrong fix kept %d epochs; wrong fixed epochs %d (last %d), correct after "
      "100 s %d\n",
      initial_wrong_run, wrong_fixed, last_wrong, correct_late);
  // The seeded wrong set is dropped within a few epochs of rotation; later
  // searches on 5 rows may rarely fix wrongly themselves (instantaneous rate).
  EXPECT_LE(initial_wrong_run, 3);
  EXPECT_LE(wrong_fixed, 5);
  EXPECT_GE(correct_late, 190);
}

// Slowly varying multipath several times the nominal noise: the held fit
// learns each satellite's variance and sets rows aside instead of dropping
// the fix; no wrong integer is ever reported.
TEST(AmbiguityTrackerTest, CorrelatedMultipathKeepsTheFix) {
  Scenario sc = BaseScenario();
  sc.multipath_cycles = 0.03;
  sc.multipath_tau_s = 30.0;
  const auto epochs = sc.Build(21);
  const RunStats st = RunTracker(epochs, TrackerOptions(sc.length_m));
  int searches = 0, set_aside = 0;
  for (const auto& s : st.summaries) {
    searches += s.searched;
    set_aside += s.set_aside_rows;
  }
  const double availability = static_cast<double>(st.fixed_after_first) / (st.epochs - 1);
  std::printf("multipath: availability %.4f, searches %d, rows set aside %d, RMSE %.3f deg\n",
              availability, searches, set_aside, st.Rmse());
  EXPECT_GE(availability, 0.99);
  // This much multipath moves the heading by more than RunTracker's 1 deg at
  // times; a wrong integer set would be several degrees off.
  int far_off = 0;
  for (std::size_t k = 0; k < epochs.size(); ++k)
    far_off += st.fixes[k].status == FixStatus::kFixed &&
               std::abs(io::AngleDiff_deg(st.fixes[k].heading_deg, epochs[k].heading_deg)) > 3.0;
  EXPECT_EQ(far_off, 0);
  EXPECT_EQ(st.wrong_integers, 0);
  EXPECT_LE(searches, 3);
  // The learned variances are above the nominal model by the end.
  EXPECT_GT(st.summaries.back().noise_scale, 1.0);

  // Without learning and re-weighting the same data drops the fix repeatedly.
  AmbiguityTracker::Options plain = TrackerOptions(sc.length_m);
  plain.noise.max_scale = 1.0;
  plain.huber_sigma_factor = 0.0;
  plain.max_set_aside_rows = 0;
  const RunStats base = RunTracker(epochs, plain);
  EXPECT_LT(base.fixed_after_first, st.fixed_after_first);
}

// A wrong integer forced into the tracked set under multipath (one
// satellite off by one cycle, or two off in opposite directions) is not set
// aside as "multipath": the fit without it predicts it a cycle away, so it is
// re-resolved; no wrong heading or integer is reported.
TEST(AmbiguityTrackerTest, ForcedWrongIntegerUnderMultipathIsCaught) {
  Scenario sc = BaseScenario();
  sc.multipath_cycles = 0.03;
  const auto epochs = sc.Build(22);
  for (const int offsets : {1, 2}) {
    SCOPED_TRACE(std::to_string(offsets) + " wrong integers");
    AmbiguityTracker tracker(TrackerOptions(sc.length_m));
    HeadingFix last;
    for (int k = 0; k < 60; ++k) last = tracker.Process(epochs[k].system);
    ASSERT_EQ(last.status, FixStatus::kFixed);
    const DdSystem& sys = epochs[59].system;
    HeadingFix forced = last;
    for (int i = 0, done = 0; i < sys.NumRows() && done < offsets; ++i) {
      if (sys.rows[i].sat.system != GnssSystem::kGps) continue;
      forced.ambiguities(i) += done == 0 ? 1.0 : -1.0;
      ++done;
    }
    tracker.Adopt(sys, forced);
    int wrong_heading = 0, wrong_integers = 0, fixed = 0, residual_slips = 0;
    for (std::size_t k = 60; k < epochs.size(); ++k) {
      AmbiguityTracker::Summary s;
      const HeadingFix fix = tracker.Process(epochs[k].system, &s);
      residual_slips += s.residual_slips;
      if (fix.status != FixStatus::kFixed) continue;
      ++fixed;
      wrong_heading += std::abs(io::AngleDiff_deg(fix.heading_deg, epochs[k].heading_deg)) > 3.0;
      for (int i = 0; i < epochs[k].system.NumRows(); ++i) {
        const DdRow& r = epochs[k].system.rows[i];
        if (std::isfinite(fix.ambiguities(i)) &&
            fix.ambiguities(i) != epochs[k].truth.at({r.sat, r.ref}))
          ++wrong_integers;
      }
    }
    EXPECT_EQ(wrong_heading, 0);
    EXPECT_EQ(wrong_integers, 0);
    EXPECT_GE(residual_slips, offsets);
    EXPECT_GE(fixed, 0.98 * (epochs.size() - 60));
  }
}

TEST(AmbiguityTrackerTest, HeadingPriorRejectsADisagreeingSearch) {
  const Scenario sc = BaseScenario();
  const auto epochs = sc.Build(17);
  AmbiguityTracker tracker(TrackerOptions(sc.length_m));
  tracker.SetHeadingPrior(epochs[0].heading_deg + 30.0, 2.0);
  AmbiguityTracker::Summary s;
  HeadingFix fix = tracker.Process(epochs[0].system, &s);
  EXPECT_EQ(fix.status, FixStatus::kFloat);
  EXPECT_FALSE(s.temporal_ok);
  EXPECT_EQ(tracker.state(), AmbiguityTracker::State::kSearch);
  // The prior lasts one epoch: the next search fixes.
  fix = tracker.Process(epochs[1].system, &s);
  EXPECT_EQ(fix.status, FixStatus::kFixed);
  EXPECT_LT(std::abs(io::AngleDiff_deg(fix.heading_deg, epochs[1].heading_deg)), 1.0);
  // A tracked epoch that disagrees with the prior goes back to the search.
  tracker.SetHeadingPrior(epochs[2].heading_deg + 30.0, 2.0);
  fix = tracker.Process(epochs[2].system, &s);
  EXPECT_TRUE(s.searched);
  EXPECT_NE(fix.status, FixStatus::kFixed);
}

TEST(AmbiguityTrackerTest, InvalidOptionsAreReported) {
  AmbiguityTracker::Options opt = TrackerOptions(1.0);
  std::string error;
  EXPECT_TRUE(opt.IsValid(&error)) << error;
  opt.max_resolve_sigma_cycles = 0.7;
  EXPECT_FALSE(opt.IsValid(&error));
  opt = TrackerOptions(0.0);
  EXPECT_FALSE(opt.IsValid(&error));
  opt = TrackerOptions(1.0);
  opt.integer_doubt_cycles = 0.5;
  EXPECT_FALSE(opt.IsValid(&error));
  EXPECT_NE(error.find("integer_doubt_cycles"), std::string::npos);
  opt = TrackerOptions(1.0);
  opt.huber_sigma_factor = 0.5;
  EXPECT_FALSE(opt.IsValid(&error));
  opt = TrackerOptions(1.0);
  opt.max_set_aside_rows = -1;
  EXPECT_FALSE(opt.IsValid(&error));
  opt = TrackerOptions(1.0);
  opt.noise.max_scale = 0.0;
  EXPECT_FALSE(opt.IsValid(&error));
  EXPECT_NE(error.find("noise: max_scale"), std::string::npos);
}

// The real sample through HeadingPipeline: continuous vs instantaneous.
struct RealRun {
  int epochs = 0, fixed_after_first = 0, wrong = 0, searches = 0;
  double sq = 0.0, time_s = 0.0;
  int num = 0;
  double Rmse() const { return std::sqrt(sq / std::max(1, num)); }
};

RealRun RunReal(HeadingMode mode) {
  constexpr double kTruthHeadingDeg = 193.028;
  EphemerisStore eph;
  eph.Add(io::ReadRinexNav(test::DataPath("real/septentrio_static_1m/base.nav")));
  io::RinexObsReader base(test::DataPath("real/septentrio_static_1m/base.obs"));
  io::RinexObsReader rover(test::DataPath("real/septentrio_static_1m/rover.obs"));
  HeadingPipeline::Options opt;
  opt.mode = mode;
  opt.heading.baseline_length_m = 0.9902;
  HeadingPipeline pipeline(opt, eph);
  EpochPairer pairer(base, rover);
  io::ObsEpoch b;
  std::optional<io::ObsEpoch> r;
  RealRun run;
  const auto t0 = std::chrono::steady_clock::now();
  while (pairer.Next(&b, &r)) {
    const auto res = pipeline.Process(b, r ? &*r : nullptr);
    if (res.tracker_summary.searched) ++run.searches;
    if (run.epochs > 0 && res.fix.status == FixStatus::kFixed) ++run.fixed_after_first;
    ++run.epochs;
    if (res.fix.status != FixStatus::kFixed) continue;
    const double err = std::abs(io::AngleDiff_deg(res.fix.heading_deg, kTruthHeadingDeg));
    if (err > 1.5) ++run.wrong;
    run.sq += err * err;
    ++run.num;
  }
  run.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

TEST(AmbiguityTrackerRealTest, ContinuousModeOnSeptentrioSample) {
  const RealRun cont = RunReal(HeadingMode::kContinuous);
  const RealRun inst = RunReal(HeadingMode::kInstantaneous);
  std::printf(
      "continuous: %d epochs, fixed after first %d, wrong %d, searches %d, RMSE %.4f deg, "
      "%.3f s\n",
      cont.epochs, cont.fixed_after_first, cont.wrong, cont.searches, cont.Rmse(), cont.time_s);
  std::printf("instantaneous: fixed after first %d, wrong %d, RMSE %.4f deg, %.3f s\n",
              inst.fixed_after_first, inst.wrong, inst.Rmse(), inst.time_s);
  ASSERT_GT(cont.epochs, 250);
  EXPECT_EQ(cont.fixed_after_first, cont.epochs - 1);
  EXPECT_EQ(cont.wrong, 0);
  EXPECT_LE(cont.Rmse(), inst.Rmse() * 1.01);
}

}  // namespace
}  // namespace dualheading::solver
