// ImuArray: 14 gyros with independent white noise averaged into one stream
// cut the angle random walk (read by nav::AllanDeviation) by sqrt(14); gaps,
// dropouts, offset clocks and a chosen output rate are accounted for exactly.
#include "dualheading/nav/sensors/imu_array.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "dualheading/io/constants.h"
#include "dualheading/nav/sensors/allan_deviation.h"

namespace dualheading::nav {
namespace {

constexpr double kRateHz = 200.0;
constexpr double kDuration_s = 400.0;
constexpr double kArwDpsRtHz = 2.0e-3;  // 2 mdps/sqrt(Hz), the order of the paper's Table I

// One gyro with white rate noise on every axis around a constant turn rate;
// time stamps k / rate + clock_offset_s.
std::vector<io::ImuSample> WhiteGyro(unsigned seed, double clock_offset_s) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double sigma_radps = kArwDpsRtHz * std::sqrt(kRateHz) * io::kDegToRad;
  const auto n = static_cast<std::size_t>(kDuration_s * kRateHz);
  std::vector<io::ImuSample> s(n);
  for (std::size_t k = 0; k < n; ++k) {
    s[k].time_s = static_cast<double>(k) / kRateHz + clock_offset_s;
    s[k].gyro_radps =
        Eigen::Vector3d(0.01, -0.02, 0.1) + sigma_radps * Eigen::Vector3d(g(rng), g(rng), g(rng));
    s[k].accel_mps2 = Eigen::Vector3d(0.0, 0.0, 9.8);
  }
  return s;
}

// ARW of the z gyro in deg/s/sqrt(Hz) from the Allan deviation.
double ArwZ(const std::vector<io::ImuSample>& s) {
  std::vector<double> z(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) z[k] = s[k].gyro_radps.z() * io::kRadToDeg;
  const auto fit = AllanDeviation::Fit(AllanDeviation::Compute(z, 1.0 / kRateHz));
  EXPECT_TRUE(fit.arw_found);
  return fit.arw;
}

void CheckArwReduction(ImuArray::Options options, double max_clock_offset_s,
                       double dropout_fraction) {
  constexpr int kSensors = 14;
  std::vector<std::vector<io::ImuSample>> streams;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> offset(-max_clock_offset_s, max_clock_offset_s);
  std::bernoulli_distribution lost(dropout_fraction);
  for (int i = 0; i < kSensors; ++i) {
    auto s = WhiteGyro(1000 + i, i == 0 ? 0.0 : offset(rng));
    if (i > 0 && dropout_fraction > 0.0)  // sensor 0 (the time base) stays complete
      s.erase(std::remove_if(s.begin(), s.end(), [&](const io::ImuSample&) { return lost(rng); }),
              s.end());
    streams.push_back(std::move(s));
  }
  const auto r = ImuArray(options).Combine(streams);
  ASSERT_TRUE(r.summary.usable) << r.summary.message;
  EXPECT_EQ(r.summary.output_samples, streams[0].size());
  std::size_t missing = 0, lost_samples = 0;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    missing += r.summary.per_sensor[i].missing;
    lost_samples += streams[0].size() - streams[i].size();
  }
  // Every lost sample is a missing one (offset clocks add at most one per
  // sensor at the ends).
  EXPECT_GE(missing, lost_samples);
  EXPECT_LE(missing, lost_samples + kSensors);
  std::printf("%s\n", r.summary.BriefReport().c_str());
  const double single = ArwZ(streams[0]);
  const double array = ArwZ(r.samples);
  const double ratio = single / array;
  std::printf("ARW single %.4f mdps/rtHz, array of 14 %.4f, ratio %.3f (sqrt(14) = %.3f)\n",
              single * 1e3, array * 1e3, ratio, std::sqrt(14.0));
  EXPECT_NEAR(single, kArwDpsRtHz, 0.1 * kArwDpsRtHz);
  EXPECT_NEAR(ratio, std::sqrt(14.0), 0.1 * std::sqrt(14.0));
  EXPECT_NEAR(array, kArwDpsRtHz / std::sqrt(14.0), 0.1 * kArwDpsRtHz / std::sqrt(14.0));
  // The mean rate is the common one (white noise averages out).
  double mean_z = 0.0;
  for (const auto& s : r.samples) mean_z += s.gyro_radps.z();
  EXPECT_NEAR(mean_z / r.samples.size(), 0.1, 1e-5);
}

TEST(ImuArray, FourteenGyrosCutArwBySqrt14) { CheckArwReduction(ImuArray::Options(), 0.0, 0.0); }

TEST(ImuArray, FourteenGyrosOnOffsetClocksWithDropouts) {
  ImuArray::Options o;
  o.resampling = ImuArray::Options::Resampling::kNearest;
  // Clocks up to +-1 ms apart (within the default 2.5 ms tolerance), 3 % of
  // the samples of sensors 1..13 lost: ~13.6 sensors per output sample.
  CheckArwReduction(o, 1.0e-3, 0.03);
}

// Sensor i reads (i + 1) on every axis; times k / 100 Hz for k < 1000.
std::vector<io::ImuSample> Constant(int i, const std::function<bool(int)>& keep) {
  std::vector<io::ImuSample> s;
  for (int k = 0; k < 1000; ++k) {
    if (!keep(k)) continue;
    io::ImuSample x;
    x.time_s = k / 100.0;
    x.gyro_radps = Eigen::Vector3d::Constant(i + 1.0);
    x.accel_mps2 = Eigen::Vector3d::Constant(10.0 * (i + 1.0));
    s.push_back(x);
  }
  return s;
}

TEST(ImuArray, GapsAndDropoutsAreCountedAndAveragedAround) {
  const std::vector<std::vector<io::ImuSample>> streams = {
      Constant(0, [](int) { return true; }),
      Constant(1, [](int k) { return k <= 200 || k >= 300; }),  // 1 s gap: 99 samples
      Constant(2, [](int k) { return k % 10 != 5; }),           // every 10th sample lost
  };
  const auto r = ImuArray().Combine(streams);
  ASSERT_TRUE(r.summary.usable);
  const auto& s = r.summary;
  EXPECT_EQ(s.candidate_times, 1000u);
  EXPECT_EQ(s.output_samples, 1000u);
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_EQ(s.per_sensor[0].missing, 0u);
  EXPECT_EQ(s.per_sensor[1].missing, 99u);
  EXPECT_EQ(s.per_sensor[2].missing, 100u);
  EXPECT_EQ(s.per_sensor[1].used, 901u);
  EXPECT_EQ(s.full, 1000u - 99u - 100u + 10u);  // 10 losses of sensor 2 fall in the gap
  EXPECT_EQ(s.per_sensor[2].input_samples, 900u);
  EXPECT_DOUBLE_EQ(r.samples[0].gyro_radps.x(), 2.0);     // (1 + 2 + 3) / 3
  EXPECT_DOUBLE_EQ(r.samples[250].gyro_radps.y(), 2.0);   // sensors 0 and 2
  EXPECT_DOUBLE_EQ(r.samples[255].gyro_radps.z(), 1.0);   // sensor 0 only
  EXPECT_DOUBLE_EQ(r.samples[305].accel_mps2.x(), 15.0);  // sensors 0 and 1
  EXPECT_NE(s.BriefReport().find("199 sensor samples missing"), std::string::npos)
      << s.BriefReport();

  ImuArray::Options o;
  o.min_sensors = 2;  // times with sensor 0 alone are dropped
  const auto r2 = ImuArray(o).Combine(streams);
  EXPECT_EQ(r2.summary.dropped, 10u);
  EXPECT_EQ(r2.summary.output_samples, 990u);
  EXPECT_EQ(r2.summary.per_sensor[0].used, 990u);
}

TEST(ImuArray, InterpolatesOffsetClocksExactlyOnARamp) {
  // The same ramp rate sampled by two sensors whose clocks differ by 4 ms.
  const auto ramp = [](double t) { return Eigen::Vector3d(0.1 + 0.02 * t, -0.3 * t, 1.0); };
  std::vector<std::vector<io::ImuSample>> streams(2);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 500; ++k) {
      io::ImuSample x;
      x.time_s = 50.0 + k * 0.01 + i * 0.004;
      x.gyro_radps = ramp(x.time_s);
      streams[i].push_back(x);
    }
  const auto r = ImuArray().Combine(streams);
  ASSERT_TRUE(r.summary.usable);
  EXPECT_EQ(r.summary.per_sensor[1].missing, 1u);  // before its first sample
  EXPECT_EQ(r.summary.output_samples, 500u);
  double worst = 0.0;
  for (const auto& s : r.samples) worst = std::max(worst, (s.gyro_radps - ramp(s.time_s)).norm());
  EXPECT_LT(worst, 1e-12);

  // A chosen output rate: 25 Hz from the earliest to the latest sample.
  ImuArray::Options o;
  o.output_rate_hz = 25.0;
  const auto r25 = ImuArray(o).Combine(streams);
  EXPECT_EQ(r25.summary.candidate_times, 125u);  // 50.000 .. 54.960 (last sample 54.994)
  ASSERT_EQ(r25.samples.size(), 125u);
  EXPECT_NEAR(r25.samples[1].time_s - r25.samples[0].time_s, 0.04, 1e-12);
  for (const auto& s : r25.samples) EXPECT_LT((s.gyro_radps - ramp(s.time_s)).norm(), 1e-12);
}

TEST(ImuArray, NearestOutsideToleranceIsMissing) {
  std::vector<std::vector<io::ImuSample>> streams(2);
  for (int k = 0; k < 100; ++k) {
    io::ImuSample a;
    a.time_s = k * 0.01;
    streams[0].push_back(a);
    a.time_s += 0.006;  // more than half an interval late
    streams[1].push_back(a);
  }
  ImuArray::Options o;
  o.resampling = ImuArray::Options::Resampling::kNearest;
  o.tolerance_s = 0.005;
  const auto r = ImuArray(o).Combine(streams);
  EXPECT_EQ(r.summary.per_sensor[1].missing, 1u);  // t = 0: nearest is 6 ms away
  o.tolerance_s = 0.003;  // now 4 ms to the previous sample, 6 ms to the next: always missing
  EXPECT_EQ(ImuArray(o).Combine(streams).summary.per_sensor[1].missing, 100u);
}

TEST(ImuArray, RefusesBadInput) {
  EXPECT_FALSE(ImuArray().Combine({}).summary.usable);
  EXPECT_FALSE(ImuArray().Combine({{}, Constant(0, [](int) { return true; })}).summary.usable);
  ImuArray::Options o;
  o.min_sensors = 0;
  const auto r = ImuArray(o).Combine({Constant(0, [](int) { return true; })});
  EXPECT_FALSE(r.summary.usable);
  EXPECT_NE(r.summary.message.find("min_sensors"), std::string::npos);
  o.min_sensors = 3;
  EXPECT_FALSE(ImuArray(o).Combine({Constant(0, [](int) { return true; })}).summary.usable);
}

}  // namespace
}  // namespace dualheading::nav
