// PrefetchObsSource: the consumer sees the inner source's exact sequence —
// every epoch in order, each epoch's ephemerides with that epoch and not
// before, the inner ParseError after the last good epoch — through queues of
// any size, with a slow consumer, and when it stops reading early; and the
// real pair read through it equals the plain reader epoch for epoch.
#include "dualheading/io/prefetch_obs_source.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

// Epochs at t = 0, 1, 2, ... s; epoch k carries one ephemeris when k % 3 == 0;
// after `good` epochs it throws ParseError (line = good + 1) or, when
// `fail` is false, ends.
class CountingSource : public ObsSource {
 public:
  CountingSource(int good, bool fail) : good_(good), fail_(fail) {}
  bool Next(ObsEpoch* epoch) override {
    if (next_ == good_) {
      if (fail_) throw ParseError(name_, good_ + 1, "bad epoch");
      return false;
    }
    epoch->time = GnssTime::FromGpsSeconds(next_);
    epoch->sats.assign(1, SatObs());
    if (next_ % 3 == 0) {
      KeplerEphemeris k;
      k.toe = epoch->time;
      nav_.kepler.push_back(k);
    }
    ++next_;
    return true;
  }
  const std::string& name() const override { return name_; }
  void DrainNavData(NavData* out) override {
    out->kepler.insert(out->kepler.end(), nav_.kepler.begin(), nav_.kepler.end());
    nav_ = NavData();
  }

 private:
  int good_, next_ = 0;
  bool fail_;
  NavData nav_;
  std::string name_ = "counting.obs";
};

TEST(PrefetchObsSource, SameEpochsNavAndErrorAsTheInnerSource) {
  for (const std::size_t queue : {1u, 2u, 7u, 64u}) {
    SCOPED_TRACE(queue);
    PrefetchObsSource::Options o;
    o.max_queued = queue;
    PrefetchObsSource source(std::make_unique<CountingSource>(50, true), o);
    EXPECT_EQ(source.name(), "counting.obs");
    ObsEpoch epoch;
    int k = 0;
    try {
      while (source.Next(&epoch)) {
        EXPECT_EQ(epoch.time, GnssTime::FromGpsSeconds(k));
        NavData nav;
        source.DrainNavData(&nav);
        // Epoch k's ephemeris arrives with epoch k, never with an earlier one.
        ASSERT_EQ(nav.kepler.size(), k % 3 == 0 ? 1u : 0u) << "epoch " << k;
        if (!nav.kepler.empty()) {
          EXPECT_EQ(nav.kepler[0].toe, epoch.time);
        }
        if (k % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
        ++k;
      }
      FAIL() << "the inner ParseError was not rethrown";
    } catch (const ParseError& e) {
      EXPECT_EQ(k, 50);
      EXPECT_EQ(e.file(), "counting.obs");
      EXPECT_EQ(e.line(), 51);
    }
  }
}

TEST(PrefetchObsSource, EndsCleanlyAndStopsEarlyWithoutHanging) {
  {
    PrefetchObsSource source(std::make_unique<CountingSource>(5, false));
    ObsEpoch epoch;
    int n = 0;
    while (source.Next(&epoch)) ++n;
    EXPECT_EQ(n, 5);
    EXPECT_FALSE(source.Next(&epoch));  // stays at the end
  }
  // Destroyed while its thread waits for queue space.
  PrefetchObsSource::Options o;
  o.max_queued = 2;
  auto source =
      std::make_unique<PrefetchObsSource>(std::make_unique<CountingSource>(1000000, false), o);
  ObsEpoch epoch;
  ASSERT_TRUE(source->Next(&epoch));
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  source.reset();  // must join, not hang
}

TEST(PrefetchObsSource, RealLogEqualsThePlainReader) {
  const std::string path = test::DataPath("real/septentrio_static_1m/rover.obs");
  WarningLog plain_log, prefetch_log;
  RinexObsReader plain(path, &plain_log);
  PrefetchObsSource prefetched(std::make_unique<RinexObsReader>(path, &prefetch_log));
  auto same = [](double x, double y) { return x == y || (x != x && y != y); };  // NaN == NaN
  ObsEpoch a, b;
  int n = 0;
  while (plain.Next(&a)) {
    ASSERT_TRUE(prefetched.Next(&b)) << "epoch " << n;
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.sats.size(), b.sats.size());
    for (std::size_t i = 0; i < a.sats.size(); ++i) {
      ASSERT_EQ(a.sats[i].sat, b.sats[i].sat);
      ASSERT_EQ(a.sats[i].signals.size(), b.sats[i].signals.size());
      for (std::size_t j = 0; j < a.sats[i].signals.size(); ++j) {
        const SignalObs &x = a.sats[i].signals[j], &y = b.sats[i].signals[j];
        EXPECT_TRUE(x.signal == y.signal && same(x.phase_cycles, y.phase_cycles) &&
                    same(x.pseudorange_m, y.pseudorange_m))
            << "epoch " << n << " " << a.sats[i].sat.ToString();
      }
    }
    ++n;
  }
  EXPECT_FALSE(prefetched.Next(&b));
  EXPECT_EQ(n, 301);
  EXPECT_EQ(plain_log.count(), prefetch_log.count());
}

}  // namespace
}  // namespace dualheading::io
