// TIMESYNC: the offset of the autopilot's clock from a simulated exchange with known link delays,
// the rejection of slow replies, a reboot of the autopilot followed, and the autopilot's own
// requests answered.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/mavlink/time_sync.h"

using namespace pole_quad::mavlink;

namespace {
// The autopilot booted 1.7e9 s after our epoch began plus a fraction: local = autopilot + boot.
constexpr double kBootLocalS = 1.7e9 + 0.123456;

// One exchange: our request at local t, delays up and down [s]; returns what arrives.
Timesync reply(const Timesync& request, double t_local, double up_s) {
  Timesync r;
  r.ts1 = request.ts1;
  r.tc1 = secondsToNs(t_local + up_s - kBootLocalS);
  return r;
}
}  // namespace

TEST(MavlinkTimeSync, SymmetricDelaysGiveTheOffsetExactly) {
  TimeSync ts;
  double t = kBootLocalS + 100.0;
  for (int i = 0; i < 5; ++i, t += 0.1) {
    EXPECT_FALSE(ts.synced());
    const Timesync q = ts.request(t);
    ts.onTimesync(reply(q, t, 0.004), t + 0.008);
  }
  ASSERT_TRUE(ts.synced());
  EXPECT_NEAR(ts.offsetS(), -kBootLocalS, 1e-6);
  // Local times near 1.7e9 s carry 0.24 us of double rounding.
  EXPECT_NEAR(ts.lastRttS(), 0.008, 1e-6);
  // An IMU sample taken at autopilot time 250.0 s maps to local kBootLocalS + 250.
  EXPECT_NEAR(ts.toLocal(250.0, kBootLocalS + 250.01), kBootLocalS + 250.0, 1e-6);
  // A sample that would have been taken after it arrived, or 2 s before: reception time.
  EXPECT_DOUBLE_EQ(ts.toLocal(250.2, kBootLocalS + 250.01), kBootLocalS + 250.01);
  EXPECT_DOUBLE_EQ(ts.toLocal(248.0, kBootLocalS + 250.01), kBootLocalS + 250.01);
  EXPECT_EQ(ts.counters().implausible_stamps, 2u);
  EXPECT_EQ(ts.counters().samples, 5u);
}

TEST(MavlinkTimeSync, AsymmetryBiasesByHalfTheDifferenceAndSlowRepliesAreIgnored) {
  TimeSync ts;
  double t = kBootLocalS + 5.0;
  for (int i = 0; i < 20; ++i, t += 0.1) {
    const Timesync q = ts.request(t);
    ts.onTimesync(reply(q, t, 0.001), t + 0.004);  // 1 ms up, 3 ms down
  }
  // The midpoint rule sees the autopilot 1 ms behind: (3 - 1) / 2.
  EXPECT_NEAR(ts.offsetS() + kBootLocalS, -0.001, 1e-6);
  const double before = ts.offsetS();
  const Timesync q = ts.request(t);
  ts.onTimesync(reply(q, t, 0.1), t + 0.2);  // 200 ms round trip > max_rtt_s 50 ms
  EXPECT_EQ(ts.counters().rejected_rtt, 1u);
  EXPECT_DOUBLE_EQ(ts.offsetS(), before);
}

TEST(MavlinkTimeSync, OneOutlierIsIgnoredAndARebootIsFollowed) {
  TimeSync ts;
  double t = kBootLocalS + 5.0;
  for (int i = 0; i < 10; ++i, t += 0.1) ts.onTimesync(reply(ts.request(t), t, 0.002), t + 0.004);
  ASSERT_TRUE(ts.synced());
  // One reply 5 s off (a stray answer): ignored.
  Timesync odd = reply(ts.request(t), t, 0.002);
  odd.tc1 += secondsToNs(5.0);
  ts.onTimesync(odd, t + 0.004);
  t += 0.1;
  EXPECT_NEAR(ts.offsetS(), -kBootLocalS, 1e-6);
  // The autopilot reboots: its clock restarts at 0 now. Three disagreeing replies restart.
  const double reboot_local = t;
  for (int i = 0; i < 3; ++i, t += 0.1) {
    Timesync r = ts.request(t);
    Timesync a;
    a.ts1 = r.ts1;
    a.tc1 = secondsToNs(t + 0.002 - reboot_local);
    ts.onTimesync(a, t + 0.004);
  }
  EXPECT_EQ(ts.counters().resets, 1u);
  EXPECT_NEAR(ts.offsetS(), -reboot_local, 1e-6);
  EXPECT_FALSE(ts.synced());  // min_samples again before stamps use it
}

TEST(MavlinkTimeSync, TheAutopilotsRequestIsAnsweredAndUnsyncedStampsCounted) {
  TimeSync ts;
  Timesync q;
  q.tc1 = 0;
  q.ts1 = 777;
  const auto a = ts.onTimesync(q, 12.5);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->ts1, 777);
  EXPECT_EQ(a->tc1, 12500000000LL);
  EXPECT_DOUBLE_EQ(ts.toLocal(3.0, 99.0), 99.0);
  EXPECT_EQ(ts.counters().unsynced_stamps, 1u);
}
