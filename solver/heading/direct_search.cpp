// DirectSearch: NLopt DIRECT-L global stage, BOBYQA polish, seed selection.
#include "dualheading/solver/heading/direct_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>

#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"

namespace dualheading::solver {
namespace {

struct Evaluated {
  double azimuth_rad;
  double elevation_rad;
  double cost;
};

// What the C-style objective sees; records every point it evaluates.
struct ObjectiveData {
  const WrappedPhaseCost* cost = nullptr;
  double length_m = 0.0;
  int evaluations = 0;
  std::vector<Evaluated>* record = nullptr;  // null: do not record
};

double Objective(unsigned /*n*/, const double* x, double* grad, void* data) {
  auto* d = static_cast<ObjectiveData*>(data);
  if (grad) grad[0] = grad[1] = 0.0;  // derivative-free algorithms only
  const double f = (*d->cost)(d->length_m * WrappedPhaseCost::Direction(x[0], x[1]));
  ++d->evaluations;
  if (d->record) d->record->push_back({x[0], x[1], f});
  return f;
}

double Wrap2Pi(double a) {
  a = std::fmod(a, 2.0 * io::kPi);
  return a < 0.0 ? a + 2.0 * io::kPi : a;
}

// Angle between two directions on the sphere.
double Separation(double az1, double el1, double az2, double el2) {
  const double c = WrappedPhaseCost::Direction(az1, el1).dot(WrappedPhaseCost::Direction(az2, el2));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

const char* ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget used";
    case nlopt::MAXTIME_REACHED:
      return "time budget used";
    default:
      return "stopped";
  }
}

}  // namespace

bool DirectSearch::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (max_evaluations < 100) return fail("max_evaluations must be >= 100");
  if (!(max_time_s > 0.0)) return fail("max_time_s must be > 0");
  if (!(pitch_min_deg >= -90.0 && pitch_max_deg <= 90.0 && pitch_min_deg < pitch_max_deg)) {
    return fail("need -90 <= pitch_min_deg < pitch_max_deg <= 90");
  }
  if (max_seeds < 1) return fail("max_seeds must be >= 1");
  if (azimuth_sectors < 1 || azimuth_sectors > max_evaluations / 20) {
    return fail("azimuth_sectors must be in [1, max_evaluations / 20]");
  }
  if (polish_evaluations < 0) return fail("polish_evaluations must be >= 0");
  if (!(min_separation_rad >= 0.0)) return fail("min_separation_rad must be >= 0");
  return true;
}

DirectSearch::Result DirectSearch::Run(const DdSystem& system, double length_m,
                                       const Options& options) {
  const auto start = std::chrono::steady_clock::now();
  Result result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.message = "invalid options: " + error;
    return result;
  }
  if (!(length_m > 0.0)) {
    result.message = "baseline length must be > 0";
    return result;
  }
  if (system.NumRows() < 2 || system.covariance_cycles2.rows() != system.NumRows()) {
    result.message = "need at least 2 DD rows with their covariance";
    return result;
  }
  const WrappedPhaseCost cost(system);
  double h_max = 0.0;
  for (const auto& r : system.rows) h_max = std::max(h_max, r.h_enu_cpm.norm());
  const double period_rad = 1.0 / (h_max * length_m);
  const double separation =
      options.min_separation_rad > 0.0 ? options.min_separation_rad : 0.5 * period_rad;
  const double el_min = options.pitch_min_deg * io::kDegToRad;
  const double el_max = options.pitch_max_deg * io::kDegToRad;

  // Candidates polished: a few more than returned, since polishes can merge.
  const int num_candidates = 2 * options.max_seeds;
  const int polish_budget = (options.polish_evaluations + 1) * num_candidates;
  const int direct_budget =
      std::max(options.max_evaluations / 2, options.max_evaluations - polish_budget);

  std::vector<Evaluated> points;
  points.reserve(direct_budget + 16);
  ObjectiveData data{&cost, length_m, 0, &points};
  std::string stop, early_reason;
  int early_stops = 0;
  const int sectors = options.azimuth_sectors;
  const double w = 2.0 * io::kPi / sectors;
  for (int sector = 0; sector < sectors; ++sector) {
    // Constructed in place per sector: an nlopt::opt is never copied or
    // moved after set_min_objective.
    nlopt::opt opt(nlopt::GN_DIRECT_L, 2);
    opt.set_lower_bounds({sector * w, el_min});
    opt.set_upper_bounds({(sector + 1) * w, el_max});
    opt.set_min_objective(Objective, &data);
    opt.set_maxeval(std::max(10, direct_budget / sectors));
    opt.set_maxtime(options.max_time_s / sectors);
    std::vector<double> x = {(sector + 0.5) * w, 0.5 * (el_min + el_max)};
    double f = 0.0;
    try {
      stop = ResultName(opt.optimize(x, f));
    } catch (const std::exception& e) {
      // roundoff_limited, forced_stop, ...: the recorded points still hold
      // the best found so far.
      ++early_stops;
      early_reason = e.what();
    }
  }
  result.direct_evaluations = data.evaluations;
  if (early_stops > 0) {
    stop += (stop.empty() ? "" : "; ") + std::to_string(early_stops) + " of " +
            std::to_string(sectors) + " DIRECT sectors stopped early (" + early_reason + ")";
  }
  if (points.empty()) {
    result.message = "DIRECT evaluated no points: " + stop;
    return result;
  }

  // Best mutually separated points, best first.
  std::sort(points.begin(), points.end(),
            [](const Evaluated& a, const Evaluated& b) { return a.cost < b.cost; });
  std::vector<Evaluated> picked;
  for (const Evaluated& p : points) {
    bool distinct = true;
    for (const Evaluated& q : picked) {
      if (Separation(p.azimuth_rad, p.elevation_rad, q.azimuth_rad, q.elevation_rad) < separation) {
        distinct = false;
        break;
      }
    }
    if (distinct) picked.push_back(p);
    if (static_cast<int>(picked.size()) >= num_candidates) break;
  }

  // Local polish inside a box of one separation around each candidate; the
  // azimuth may leave [0, 2 pi) there and is wrapped afterwards.
  ObjectiveData polish_data{&cost, length_m, 0, nullptr};
  if (options.polish_evaluations > 0) {
    for (Evaluated& p : picked) {
      nlopt::opt local(nlopt::LN_BOBYQA, 2);
      const double lo_el = std::max(el_min, p.elevation_rad - separation);
      const double hi_el = std::min(el_max, p.elevation_rad + separation);
      local.set_lower_bounds({p.azimuth_rad - separation, lo_el});
      local.set_upper_bounds({p.azimuth_rad + separation, hi_el});
      local.set_min_objective(Objective, &polish_data);
      local.set_maxeval(options.polish_evaluations);
      local.set_xtol_abs(1e-7);
      local.set_initial_step({0.25 * separation, 0.25 * separation});
      std::vector<double> x = {p.azimuth_rad, p.elevation_rad};
      double f = p.cost;
      try {
        local.optimize(x, f);
      } catch (const std::exception&) {
        // Keep whatever x holds if it improved; BOBYQA leaves the best point.
      }
      const double f_check = cost(length_m * WrappedPhaseCost::Direction(x[0], x[1]));
      ++polish_data.evaluations;
      if (f_check < p.cost) p = {x[0], x[1], f_check};
    }
  }
  for (Evaluated& p : picked) p.azimuth_rad = Wrap2Pi(p.azimuth_rad);
  std::sort(picked.begin(), picked.end(),
            [](const Evaluated& a, const Evaluated& b) { return a.cost < b.cost; });
  for (const Evaluated& p : picked) {
    bool distinct = true;
    for (const SearchSeed& s : result.seeds) {
      if (Separation(p.azimuth_rad, p.elevation_rad, s.azimuth_rad, s.elevation_rad) <
          0.5 * separation) {
        distinct = false;
        break;
      }
    }
    if (distinct) result.seeds.push_back({p.azimuth_rad, p.elevation_rad, p.cost});
    if (static_cast<int>(result.seeds.size()) >= options.max_seeds) break;
  }
  result.evaluations = data.evaluations + polish_data.evaluations;
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.message = stop;
  return result;
}

}  // namespace dualheading::solver
