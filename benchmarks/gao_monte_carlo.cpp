// Monte-Carlo of the paper's experiment (nav::PaperExperiment): N runs of the
// simulated 1600 m / 275 s loop with independent Table I gyro noise,
// accelerometer noise and bias, and an initial heading error drawn from
// N(0, 0.4 deg); GAO (nav::GaoSmoother, one heading fix at the start, dead
// reckoning after it) and SMC (nav::SmcNavigator, strapdown + non-holonomic
// constraints). Prints the RMS position errors at the loop's farthest point
// and at its end against nav::ErrorBudget (eq. 3) as a Markdown report.
//
//   gao_monte_carlo [--runs N] [--seed S] [--stratified] [--smc-wheels]
//                   [--accel-bias-sigma MPS2]
// Exit code 0 if GAO's RMS at the farthest point is within 20 % of eq. 3 and
// SMC's RMS is larger than GAO's, 1 if not, 2 on bad usage.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "dualheading/nav/experiment/paper_experiment.h"

namespace {

using dualheading::nav::PaperExperiment;

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// Standard error of an RMS from n samples: sd(x^2) / (2 RMS sqrt(n)).
double RmsStandardError(const std::vector<double>& v) {
  const double rms = Rms(v);
  double m2 = 0.0, m4 = 0.0;
  for (double x : v) {
    m2 += x * x;
    m4 += x * x * x * x;
  }
  const double n = static_cast<double>(v.size());
  m2 /= n;
  m4 /= n;
  return std::sqrt(std::max(0.0, m4 - m2 * m2) / n) / (2.0 * rms);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 100;
  unsigned long long seed = 1;
  bool stratified = false;
  PaperExperiment::Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--stratified") {
      stratified = true;
    } else if (a == "--smc-wheels") {
      opt.smc_wheel_speed = true;
    } else if (a == "--accel-bias-sigma" && i + 1 < argc) {
      opt.accel_bias_sigma_mps2 = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: gao_monte_carlo [--runs N] [--seed S] [--stratified] [--smc-wheels] "
                   "[--accel-bias-sigma MPS2]\n");
      return 2;
    }
  }
  if (runs < 2) {
    std::fprintf(stderr, "--runs must be >= 2\n");
    return 2;
  }
  const PaperExperiment ex(opt);
  if (!ex.ok()) {
    std::fprintf(stderr, "trajectory: %s\n", ex.trajectory().message().c_str());
    return 1;
  }
  const std::vector<double> heading_err = ex.HeadingErrors(runs, stratified, seed);
  std::vector<double> gao_far, gao_end, smc_far, smc_end, head_end;
  const auto t_start = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) {
    const auto r = ex.Run(seed * 1000003ULL + static_cast<unsigned long long>(i),
                          heading_err[static_cast<std::size_t>(i)]);
    if (!r.ok) {
      std::fprintf(stderr, "run %d failed\n", i);
      return 1;
    }
    gao_far.push_back(r.gao_far_error_m);
    gao_end.push_back(r.gao_end_error_m);
    smc_far.push_back(r.smc_far_error_m);
    smc_end.push_back(r.smc_end_error_m);
    head_end.push_back(r.gao_end_heading_error_deg);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const auto far = ex.FarBudget(), end = ex.EndBudget();
  const auto far_state = ex.trajectory().StateAt(ex.far_time_s());
  const double ratio = Rms(gao_far) / far.sigma_pos_m;
  const bool pass = std::abs(ratio - 1.0) <= 0.2 && Rms(smc_far) > Rms(gao_far);

  std::printf("## Monte-Carlo: %d runs, seed %llu, %s initial heading errors\n\n", runs, seed,
              stratified ? "stratified" : "independent");
  std::printf(
      "Initial heading error: RMS %.3f deg of the %d draws (model sigma %.2f deg); "
      "accelerometer bias sigma %.3f m/s^2 per axis; SMC %s wheel speed. %.1f s (%.2f s "
      "per run).\n\n",
      Rms(heading_err), runs, opt.heading_sigma_deg, opt.accel_bias_sigma_mps2,
      opt.smc_wheel_speed ? "with" : "without", seconds, seconds / runs);
  std::printf(
      "| point | t [s] | v [m/s] | abs(u) [m] | eq. 1 [m] | eq. 2 [m] | eq. 3 [m] | GAO RMS [m] "
      "| GAO / eq. 3 | SMC RMS [m] | SMC / GAO |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  const auto row = [](const char* name, double t, double v, double u,
                      const dualheading::nav::ErrorBudget& b, const std::vector<double>& g,
                      const std::vector<double>& s) {
    std::printf(
        "| %s | %.1f | %.2f | %.1f | %.2f | %.2f | %.2f | %.2f +- %.2f | %.3f | %.1f +- "
        "%.1f | %.1f |\n",
        name, t, v, u, b.sigma_pos_heading_m, b.sigma_pos_gyro_m, b.sigma_pos_m, Rms(g),
        RmsStandardError(g), Rms(g) / b.sigma_pos_m, Rms(s), RmsStandardError(s), Rms(s) / Rms(g));
  };
  const double t_far = ex.far_time_s() - opt.vehicle.start_wait_s;
  const double t_end = ex.trajectory().duration_s() - opt.vehicle.start_wait_s;
  row("farthest point", t_far, far_state.distance_m / t_far, far_state.pos_enu_m.head<2>().norm(),
      far, gao_far, smc_far);
  const auto end_state = ex.trajectory().StateAt(ex.trajectory().duration_s());
  row("end of the loop", t_end, end_state.distance_m / t_end, end_state.pos_enu_m.head<2>().norm(),
      end, gao_end, smc_end);
  std::printf("\nGAO heading error at the end: RMS %.3f deg (start fix RMS %.3f deg).\n",
              Rms(head_end), Rms(heading_err));
  std::printf(
      "\nResult: GAO / eq. 3 at the farthest point = %.3f (%s 20 %%), SMC / GAO = %.1f: "
      "%s\n",
      ratio, std::abs(ratio - 1.0) <= 0.2 ? "within" : "NOT within", Rms(smc_far) / Rms(gao_far),
      pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
