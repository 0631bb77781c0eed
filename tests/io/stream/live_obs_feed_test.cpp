// LiveObsFeed: every epoch of a source arrives in order with its arrival
// time through a small bounded queue and a slow consumer, a source that
// cannot be opened reports an error item and ends without blocking the
// other, the format is detected from the stream, and Stop() ends followed
// files that never end by themselves. A heading CSV source delivers records.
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
      default:
        ADD_FAILURE() << "a sensor or heading item from observation streams";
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

// A heading stream in solve's CSV (`fuse --live`): one record per good row in
// order, a bad row skipped with a warning naming its line.
TEST(LiveObsFeed, HeadingCsvRowsArriveAsRecords) {
  const std::string path = test::WriteTmpFile(
      "feed_heading.csv",
      std::string(HeadingCsv::kHeader) +
          "\n2320,116400.000,fixed,193.05,1.2,0.05,0.1,-0.22,-0.96,0.02,0.99,"
          "12,4.5\n2320,116401.000,fixed,x,1.2,0.05,0.1,-0.22,-0.96,0.02,0.99,12,"
          "4.5\n2320,116402.000,none,,,,,,,,,0,nan\n");
  LiveObsFeed::Options o;
  o.kinds = {LiveObsFeed::SourceKind::kHeadingCsv};
  LiveObsFeed feed({path}, o);
  std::vector<HeadingRecord> records;
  LiveObsFeed::Item item;
  const auto deadline = LiveObsFeed::Clock::now() + 30s;
  while (feed.Pop(deadline, &item) && item.kind != LiveObsFeed::Item::Kind::kEnd) {
    ASSERT_EQ(item.kind, LiveObsFeed::Item::Kind::kHeading) << item.error;
    records.push_back(item.heading);
  }
  feed.Stop();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].status, HeadingStatus::kFixed);
  EXPECT_DOUBLE_EQ(records[0].heading_deg, 193.05);
  EXPECT_DOUBLE_EQ(records[1].tow_s, 116402.0);
  EXPECT_EQ(records[1].status, HeadingStatus::kNone);
  ASSERT_EQ(feed.warnings(0).count(), 1u);
  EXPECT_NE(feed.warnings(0).messages()[0].find(":3:"), std::string::npos)
      << feed.warnings(0).messages()[0];
}

}  // namespace
}  // namespace dualheading::io
