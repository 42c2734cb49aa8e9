// The engagement state machine: PX4's 1 s set-point stream before OFFBOARD (a gap restarts the
// count), ArduPilot's GUIDED_NOGPS at once, and every way out latched: the pilot's mode switch,
// a stale stream, a refused mode, a lost link, a disarm. Plus the pre-flight checks.
#include <gtest/gtest.h>

#include <optional>

#include "pole_quad/mavlink/engagement.h"

using namespace pole_quad::mavlink;

namespace {

Heartbeat px4(uint32_t main_mode, bool armed = true) {
  Heartbeat h;
  h.autopilot = 12;
  h.custom_mode = main_mode << 16;
  h.armed = armed;
  h.base_mode = armed ? 0x81 : 0x01;
  return h;
}
Heartbeat ardupilot(uint32_t mode, bool armed = true) {
  Heartbeat h;
  h.autopilot = 3;
  h.custom_mode = mode;
  h.armed = armed;
  return h;
}

// Runs commands and polls every 10 ms over [t0, t1) with a heartbeat every 0.1 s; returns the
// time of the first mode request (or -1).
double run(Engagement* e, double t0, double t1, const Heartbeat& hb, bool send_commands = true,
           std::optional<ModeRequest>* first = nullptr) {
  double requested = -1.0;
  for (int i = 0;; ++i) {
    const double t = t0 + 0.01 * i;
    if (t >= t1 - 1e-9) break;
    if (i % 10 == 0) e->onHeartbeat(hb, t);
    if (send_commands) e->onCommand(true, t);
    const auto r = e->poll(t);
    if (r && requested < 0.0) {
      requested = t;
      if (first) *first = r;
    }
  }
  return requested;
}

// PX4 at exactly its 1 s rule (the default adds a margin: below).
EngagementParams px4Params() {
  EngagementParams p;
  p.px4_stream_before_mode_s = 1.0;
  return p;
}

}  // namespace

TEST(MavlinkEngagement, TheDefaultStreamsLongerThanPx4sSecond) {
  EXPECT_EQ(EngagementParams().autopilot, Autopilot::kPx4);
  EXPECT_GT(EngagementParams().px4_stream_before_mode_s, 1.0);
  Engagement e;
  e.enable(0.0);
  const double t = run(&e, 0.0, 2.0, px4(3));
  EXPECT_GE(t, 1.1 - 1e-9);
  EXPECT_LE(t, 1.11 + 1e-9);
}

TEST(MavlinkEngagement, Px4AsksForOffboardOnlyAfterOneSecondOfSetpoints) {
  Engagement e(px4Params());
  e.onHeartbeat(px4(3), 0.0);
  e.enable(0.0);
  std::optional<ModeRequest> req;
  const double t = run(&e, 0.0, 2.0, px4(3), true, &req);
  EXPECT_GE(t, 1.0 - 1e-9);
  EXPECT_LE(t, 1.01 + 1e-9);
  ASSERT_TRUE(req.has_value());
  EXPECT_EQ(req->mode, 6u);
  EXPECT_FALSE(req->hand_back);
  EXPECT_EQ(e.state(), EngageState::kModeRequested);
  // The HEARTBEAT shows OFFBOARD: engaged.
  e.onHeartbeat(px4(6), 2.0);
  EXPECT_EQ(e.state(), EngageState::kEngaged);
  EXPECT_EQ(e.counters().engagements, 1u);
}

TEST(MavlinkEngagement, AGapInTheStreamRestartsTheSecond) {
  Engagement e(px4Params());
  e.enable(0.0);
  EXPECT_LT(run(&e, 0.0, 0.5, px4(3)), 0.0);
  // 0.2 s without set-points (command_timeout_s 0.1), then the stream resumes at 0.7 s.
  EXPECT_LT(run(&e, 0.5, 0.7, px4(3), false), 0.0);
  const double t = run(&e, 0.7, 3.0, px4(3));
  EXPECT_GE(t, 1.7 - 1e-9);
  EXPECT_LE(t, 1.71 + 1e-9);
  EXPECT_EQ(e.counters().stream_restarts, 1u);
}

TEST(MavlinkEngagement, ThePilotsModeSwitchIsALatchedHandBack) {
  Engagement e(px4Params());
  e.enable(0.0);
  run(&e, 0.0, 1.5, px4(3));
  e.onHeartbeat(px4(6), 1.5);
  ASSERT_EQ(e.state(), EngageState::kEngaged);
  e.onHeartbeat(px4(3), 1.6);  // POSCTL on the RC
  EXPECT_EQ(e.state(), EngageState::kHandedBack);
  EXPECT_EQ(e.lastReason(), HandBackReason::kPilotMode);
  // Latched: set-points are refused, and the pilot's choice is not overridden by a mode request.
  for (int i = 0; i < 50; ++i) {
    EXPECT_FALSE(e.onCommand(true, 1.6 + 0.01 * i));
    EXPECT_FALSE(e.poll(1.6 + 0.01 * i).has_value());
  }
  EXPECT_EQ(e.counters().commands_refused_latched, 50u);
  EXPECT_EQ(e.counters().hand_backs_by[static_cast<int>(HandBackReason::kPilotMode)], 1u);
  // Only the operator's enable leaves the latch, and the 1 s starts again.
  e.enable(2.2);
  EXPECT_EQ(e.state(), EngageState::kStreaming);
  const double t = run(&e, 2.2, 4.0, px4(3));
  EXPECT_GE(t, 3.2 - 1e-9);
}

TEST(MavlinkEngagement, AStaleStreamWhileEngagedHandsBackAndAsksForTheFallbackMode) {
  Engagement e(px4Params());
  e.enable(0.0);
  run(&e, 0.0, 1.5, px4(3));
  e.onHeartbeat(px4(6), 1.5);
  ASSERT_EQ(e.state(), EngageState::kEngaged);
  EXPECT_FALSE(e.poll(1.58).has_value());  // last set-point at 1.49: 0.09 s old, still fresh
  const auto r = e.poll(1.6);
  EXPECT_EQ(e.state(), EngageState::kHandedBack);
  EXPECT_EQ(e.lastReason(), HandBackReason::kStaleStream);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->hand_back);
  EXPECT_EQ(r->mode, 2u);  // ALTCTL
  // Repeated every mode_retry_s while the autopilot stays in OFFBOARD, stopped once it left.
  EXPECT_FALSE(e.poll(1.7).has_value());
  EXPECT_TRUE(e.poll(2.1).has_value());
  e.onHeartbeat(px4(2), 2.2);
  EXPECT_FALSE(e.poll(2.7).has_value());
  EXPECT_EQ(e.counters().hand_back_requests, 2u);
}

TEST(MavlinkEngagement, ArduPilotAsksForGuidedNoGpsAtOnce) {
  EngagementParams p;
  p.autopilot = Autopilot::kArduPilot;
  Engagement e(p);
  e.onHeartbeat(ardupilot(2), 0.0);
  e.enable(0.0);
  EXPECT_FALSE(e.poll(0.0).has_value());  // no set-point yet
  EXPECT_TRUE(e.onCommand(true, 0.01));
  const auto r = e.poll(0.01);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->mode, 20u);
  e.onHeartbeat(ardupilot(20), 0.05);
  EXPECT_EQ(e.state(), EngageState::kEngaged);
  e.onHeartbeat(ardupilot(5), 0.1);  // LOITER on the RC
  EXPECT_EQ(e.lastReason(), HandBackReason::kPilotMode);
  // PX4's OFFBOARD number means nothing to ArduPilot.
  EXPECT_FALSE(inControlMode(Autopilot::kArduPilot, 6u << 16));
  EXPECT_TRUE(inControlMode(Autopilot::kPx4, (6u << 16) | (3u << 24)));
}

TEST(MavlinkEngagement, ARefusedOrTimedOutModeIsLatched) {
  Engagement e(px4Params());
  e.enable(0.0);
  run(&e, 0.0, 1.1, px4(3));
  ASSERT_EQ(e.state(), EngageState::kModeRequested);
  e.onModeAck(4 /* MAV_RESULT_FAILED */, 1.1);
  EXPECT_EQ(e.lastReason(), HandBackReason::kModeRefused);
  EXPECT_EQ(e.state(), EngageState::kHandedBack);

  Engagement f(px4Params());
  f.enable(0.0);
  run(&f, 0.0, 5.0, px4(3));  // the HEARTBEAT never shows OFFBOARD
  EXPECT_EQ(f.lastReason(), HandBackReason::kModeRefused);
  // Requests at 1.0 and then every 0.5 s until the 3 s timeout: 1.0, 1.5, ..., 4.0.
  EXPECT_EQ(f.counters().mode_requests, 7u);
}

TEST(MavlinkEngagement, LinkLossAndDisarmHandBack) {
  Engagement e(px4Params());
  e.onHeartbeat(px4(3), 0.0);
  e.enable(0.0);
  e.onCommand(true, 0.1);
  e.poll(1.5);
  EXPECT_EQ(e.state(), EngageState::kStreaming);
  e.poll(1.51);  // last HEARTBEAT 1.51 s ago, link_timeout_s 1.5
  EXPECT_EQ(e.lastReason(), HandBackReason::kLinkLost);

  Engagement f(px4Params());
  f.enable(0.0);
  run(&f, 0.0, 1.5, px4(3));
  f.onHeartbeat(px4(6), 1.5);
  f.onHeartbeat(px4(6, false), 1.6);
  EXPECT_EQ(f.lastReason(), HandBackReason::kDisarmed);
}

TEST(MavlinkEngagement, TheReleaseIsLatchedAndDisabledCommandsAreIgnored) {
  Engagement e(px4Params());
  EXPECT_FALSE(e.onCommand(true, 0.0));
  EXPECT_EQ(e.counters().commands_ignored, 1u);
  e.onHeartbeat(px4(3), 0.0);
  e.enable(0.0);
  EXPECT_TRUE(e.onCommand(true, 0.01));
  EXPECT_FALSE(e.onCommand(false, 0.02));
  EXPECT_EQ(e.lastReason(), HandBackReason::kReleased);
  EXPECT_FALSE(e.onCommand(true, 0.03));
}

TEST(MavlinkPreflight, EachCheckIsNamed) {
  PreflightParams p;
  p.min_battery_v = 14.0;
  EngagementParams e;
  PreflightInputs in;
  in.t_s = 10.0;
  EXPECT_EQ(preflightCheck(in, p, e).failed_check, "link");
  in.has_heartbeat = true;
  in.heartbeat_t_s = 9.5;
  in.heartbeat = ardupilot(2, false);
  EXPECT_EQ(preflightCheck(in, p, e).failed_check, "autopilot");
  in.heartbeat = px4(3, false);
  EXPECT_EQ(preflightCheck(in, p, e).failed_check, "armed");
  in.heartbeat = px4(3, true);
  in.attitude_t_s = 9.7;  // 0.3 s old
  EXPECT_EQ(preflightCheck(in, p, e).failed_check, "attitude");
  in.attitude_t_s = 9.95;
  EXPECT_EQ(preflightCheck(in, p, e).failed_check, "imu");
  in.imu_t_s = 9.99;
  EXPECT_EQ(preflightCheck(in, p, e).failed_check, "timesync");
  in.timesync_ok = true;
  in.has_battery = true;
  in.battery_v = 13.9;
  const PreflightResult r = preflightCheck(in, p, e);
  EXPECT_EQ(r.failed_check, "battery");
  EXPECT_NE(r.message.find("13.9"), std::string::npos) << r.message;
  in.battery_v = 14.0;
  EXPECT_TRUE(preflightCheck(in, p, e).ok);
}
