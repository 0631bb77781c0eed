// LiveEpochPairer: pairs as soon as both epochs are in, gives a base epoch up
// after the partner timeout (stalled rover) and drops the late partner,
// decides at once when the rover is ahead or ended, keeps base order, bounds
// the rover backlog.
#include "dualheading/solver/gnss/live_epoch_pairer.h"

#include <gtest/gtest.h>

namespace dualheading::solver {
namespace {

io::ObsEpoch At(double tow_s) {
  io::ObsEpoch e;
  e.time = io::GnssTime::FromWeekTow(2320, tow_s);
  return e;
}

TEST(LiveEpochPairer, PairsWhenBothAreInWithTheLaterArrival) {
  LiveEpochPairer p;
  LiveEpochPairer::Decision d;
  p.AddBase(At(100), 10.0);
  EXPECT_FALSE(p.Pop(10.1, &d));  // rover not in yet, timeout not reached
  ASSERT_TRUE(p.NextDeadline());
  EXPECT_DOUBLE_EQ(*p.NextDeadline(), 11.0);
  p.AddRover(At(100.001), 10.3);
  ASSERT_TRUE(p.Pop(10.3, &d));
  EXPECT_TRUE(d.rover.has_value());
  EXPECT_DOUBLE_EQ(d.ready_s, 10.3);
  EXPECT_FALSE(d.timed_out);
  EXPECT_EQ(p.counts().paired, 1);
}

TEST(LiveEpochPairer, StalledRoverTimesOutThenPairingResumes) {
  LiveEpochPairer::Options o;
  o.partner_timeout_s = 1.0;
  LiveEpochPairer p(o);
  LiveEpochPairer::Decision d;
  // Base epochs 0..4 arrive at 0..4 s; the rover stalls after epoch 0 and
  // delivers its backlog 1..4 at once at 3.5 s.
  p.AddBase(At(0), 0.0);
  p.AddRover(At(0), 0.0);
  ASSERT_TRUE(p.Pop(0.0, &d));
  EXPECT_TRUE(d.rover);
  p.AddBase(At(1), 1.0);
  p.AddBase(At(2), 2.0);
  EXPECT_FALSE(p.Pop(1.9, &d));
  ASSERT_TRUE(p.Pop(2.0, &d));  // epoch 1 timed out at 2.0
  EXPECT_FALSE(d.rover);
  EXPECT_TRUE(d.timed_out);
  EXPECT_DOUBLE_EQ(d.ready_s, 2.0);
  p.AddBase(At(3), 3.0);
  ASSERT_TRUE(p.Pop(3.0, &d));  // epoch 2 timed out at 3.0
  EXPECT_EQ(d.base.time, At(2).time);
  EXPECT_FALSE(d.rover);
  for (double t : {1.0, 2.0, 3.0, 4.0}) p.AddRover(At(t), 3.5);
  ASSERT_TRUE(p.Pop(3.5, &d));  // epoch 3 still waited: paired
  EXPECT_EQ(d.base.time, At(3).time);
  EXPECT_TRUE(d.rover);
  EXPECT_EQ(p.counts().rover_late, 2);  // rover 1 and 2 came after their base gave up
  p.AddBase(At(4), 4.0);
  ASSERT_TRUE(p.Pop(4.0, &d));
  EXPECT_TRUE(d.rover);
  EXPECT_EQ(p.counts().timed_out, 2);
  EXPECT_EQ(p.counts().paired, 3);
}

TEST(LiveEpochPairer, RoverAheadOrEndedDecidesAtOnce) {
  LiveEpochPairer p;
  LiveEpochPairer::Decision d;
  p.AddBase(At(10), 1.0);
  p.AddRover(At(11), 1.2);  // rover skipped epoch 10
  ASSERT_TRUE(p.Pop(1.2, &d));
  EXPECT_FALSE(d.rover);
  EXPECT_FALSE(d.timed_out);
  EXPECT_DOUBLE_EQ(d.ready_s, 1.2);
  p.AddRover(At(12), 1.3);
  p.AddRover(At(13), 1.4);
  p.AddBase(At(13), 1.5);  // base skipped 11 and 12
  ASSERT_TRUE(p.Pop(1.5, &d));
  ASSERT_TRUE(d.rover);
  EXPECT_EQ(d.rover->time, At(13).time);
  EXPECT_EQ(p.counts().rover_only, 2);
  p.EndRover();
  p.AddBase(At(14), 2.0);
  ASSERT_TRUE(p.Pop(2.0, &d));
  EXPECT_FALSE(d.rover);
  EXPECT_FALSE(p.Finished());
  p.EndBase();
  EXPECT_TRUE(p.Finished());
  EXPECT_EQ(p.counts().base_only, 2);
}

TEST(LiveEpochPairer, RoverBacklogIsBoundedWhileTheBaseIsSilent) {
  LiveEpochPairer::Options o;
  o.max_waiting_rover = 10;
  LiveEpochPairer p(o);
  for (int k = 0; k < 25; ++k) p.AddRover(At(k), k);
  EXPECT_EQ(p.counts().rover_only, 15);
  p.AddBase(At(20), 25.0);  // the newest ten are kept: 15..24
  LiveEpochPairer::Decision d;
  ASSERT_TRUE(p.Pop(25.0, &d));
  ASSERT_TRUE(d.rover);
  EXPECT_EQ(p.counts().rover_only, 20);  // 15..19 had no base
}

}  // namespace
}  // namespace dualheading::solver
