// LiveObsFeed: every epoch of a source arrives in order with its arrival
// time through a small bounded queue and a slow consumer, a source that
// cannot be opened reports an error item and ends without blocking the
// other, the format is detected from the stream, and Stop() ends followed
// files that never end by themselves.
#include "dualheading/io/stream/live_obs_feed.h"

#include <gtest/gtest.h>

#include <thread>

#include "test_paths.h"

namespace dualheading::io {
namespace {

using namespace std::chrono_literals;

TEST(LiveObsFeed, DeliversEveryEpochInOrderAndReportsABadSource) {
  LiveObsFeed::Options o;
  o.max_queued_per_source = 4;
  LiveObsFeed feed(
      {test::DataPath("real/septentrio_static_1m/base.obs"), test::TmpPath("no_such_stream.obs")},
      o);
  int epochs = 0, ends = 0, errors = 0;
  std::optional<GnssTime> last;
  std::string error;
  const auto deadline = LiveObsFeed::Clock::now() + 60s;
  LiveObsFeed::Item item;
  while (ends < 2 && feed.Pop(deadline, &item)) {
    switch (item.kind) {
      case LiveObsFeed::Item::Kind::kEpoch:
        EXPECT_EQ(item.source, 0);
        if (last) {
          EXPECT_GT(item.epoch.time, *last);
        }
        last = item.epoch.time;
        EXPECT_LE(item.arrival, LiveObsFeed::Clock::now());
        ++epochs;
        if (epochs % 50 == 0) std::this_thread::sleep_for(20ms);  // a slow consumer
        break;
      case LiveObsFeed::Item::Kind::kError:
        EXPECT_EQ(item.source, 1);
        error = item.error;
        ++errors;
        break;
      case LiveObsFeed::Item::Kind::kEnd:
        ++ends;
        break;
    }
  }
  feed.Stop();
  EXPECT_EQ(epochs, 301);
  EXPECT_EQ(errors, 1);
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  EXPECT_EQ(ends, 2);
  EXPECT_EQ(feed.format(0), ObsFormat::kRinex);
  EXPECT_EQ(feed.warnings(0).count(), 0u);
}

TEST(LiveObsFeed, StopEndsFollowedFiles) {
  LiveObsFeed::Options o;
  o.stream.follow = true;
  const std::string ubx =
      test::DataPath("ubx/pygnssutils_f9p_rawx_sfrbx/pygpsdata_testobsnavdata.log");
  auto feed = std::make_unique<LiveObsFeed>(std::vector<std::string>{ubx, ubx}, o);
  int epochs = 0;
  bool nav = false;
  LiveObsFeed::Item item;
  const auto deadline = LiveObsFeed::Clock::now() + 30s;
  while (epochs < 150 && feed->Pop(deadline, &item)) {
    ASSERT_EQ(item.kind, LiveObsFeed::Item::Kind::kEpoch) << item.error;
    nav = nav || !item.nav.kepler.empty();
    ++epochs;
  }
  EXPECT_EQ(epochs, 150);
  EXPECT_TRUE(nav);  // SFRBX ephemerides travel with the epochs
  // Both files are at their end now and followed: only Stop() ends them.
  EXPECT_FALSE(feed->Pop(LiveObsFeed::Clock::now() + 200ms, &item));
  const auto start = LiveObsFeed::Clock::now();
  feed->Stop();
  EXPECT_LT(LiveObsFeed::Clock::now() - start, 2s);
  EXPECT_EQ(feed->format(1), ObsFormat::kUbx);
}

}  // namespace
}  // namespace dualheading::io
