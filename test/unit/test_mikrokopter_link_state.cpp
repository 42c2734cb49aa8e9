// Link state machine: nothing is commanded before an explicit enable, frames are paced by
// their wire time, the debug subscription is renewed, the watchdog sends Config = 0 50 ms
// after the last fresh command, and every hand-back is latched until the next enable.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pole_quad/mikrokopter/command_conversion.h"
#include "pole_quad/mikrokopter/link_state.h"

using namespace pole_quad::mikrokopter;

namespace {
struct Sent {
  double t;
  Frame f;
};

// Polls every 1 ms from t0 to t1, decoding every frame sent.
std::vector<Sent> run(LinkState& l, double t0, double t1, double dt = 0.001) {
  std::vector<Sent> out;
  for (double t = t0; t < t1 - 1e-12; t += dt) {
    const std::string s = l.poll(t);
    if (s.empty()) continue;
    Sent x{t, {}};
    EXPECT_EQ(decodeFrame(s, x.f), FrameError::kNone);
    out.push_back(x);
  }
  return out;
}

struct Commanded {
  double t;
  ExternControl e;
};

// The ExternControl ('b') frames among sent, decoded. Use under ASSERT_NO_FATAL_FAILURE.
void externControls(const std::vector<Sent>& sent, std::vector<Commanded>* out) {
  for (const auto& s : sent) {
    if (s.f.command != 'b') continue;
    ExternControl e;
    ASSERT_TRUE(ExternControl::unpack(s.f.payload, e));
    out->push_back({s.t, e});
  }
}

ExternControl validCommand(int8_t nick) {
  ExternControl e;
  e.nick = nick;
  e.gas = 100;
  e.config = 1;
  return e;
}
}  // namespace

TEST(MikroKopterLinkState, StartUpAsksForDebugAndVersionButNeverCommands) {
  LinkState l;
  EXPECT_EQ(l.portState(0.0), PortState::kClosed);
  EXPECT_TRUE(l.poll(0.0).empty());  // port closed: nothing
  l.onPortOpened(0.0);
  EXPECT_EQ(l.portState(0.0), PortState::kWaitingForData);
  l.onCommand(validCommand(10), 0.0);  // not enabled: ignored
  const auto sent = run(l, 0.0, 1.0);
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].f.command, 'd');
  EXPECT_EQ(sent[0].f.payload[0], 1);  // 10 ms interval
  EXPECT_EQ(sent[1].f.command, 'v');
  EXPECT_EQ(l.counters().commands_ignored, 1u);
  EXPECT_EQ(l.counters().commands_sent, 0u);
  EXPECT_EQ(l.controlState(), ControlState::kDisabled);
}

TEST(MikroKopterLinkState, FramesArePacedByWireTimePlusGap) {
  LinkParams p;
  LinkState l(p);
  l.setExternalControlEnabled(true, 0.0);
  l.onPortOpened(0.0);  // enabled: a fresh connection starts with a hand-back frame
  const auto sent = run(l, 0.0, 0.05, 0.0001);
  ASSERT_GE(sent.size(), 3u);
  for (std::size_t i = 1; i < sent.size(); ++i) {
    const double prev_wire = wireTimeS(
        encodeFrame(1, sent[i - 1].f.command, std::vector<uint8_t>(sent[i - 1].f.payload.size()))
            .size(),
        p.baud);
    EXPECT_GE(sent[i].t - sent[i - 1].t, prev_wire + p.min_frame_gap_s - 1e-9);
  }
}

TEST(MikroKopterLinkState, DebugSubscriptionRenewedWellInsideFourSeconds) {
  LinkState l;
  l.onPortOpened(0.0);
  int d = 0;
  double last = -10, max_gap = 0;
  for (const auto& s : run(l, 0.0, 10.0)) {
    if (s.f.command != 'd') continue;
    if (d++ > 0) max_gap = std::max(max_gap, s.t - last);
    last = s.t;
  }
  EXPECT_EQ(d, 5);  // at 0, 2, 4, 6, 8 s
  EXPECT_LE(max_gap, 2.001);
}

TEST(MikroKopterLinkState, WatchdogSendsConfigZero50msAfterTheLastCommand) {
  LinkState l;
  l.onPortOpened(0.0);
  run(l, 0.0, 0.1);
  l.setExternalControlEnabled(true, 0.1);
  run(l, 0.1, 0.5);  // the connection's hand-back frames
  const uint64_t releases0 = l.counters().releases_sent;
  double t = 0.5;
  std::vector<Sent> sent;
  for (int i = 0; i < 50; ++i, t += 0.01) {  // 100 Hz commands for 0.5 s
    l.onCommand(validCommand(static_cast<int8_t>(i)), t);
    auto s = run(l, t, t + 0.01);
    sent.insert(sent.end(), s.begin(), s.end());
  }
  const double t_last = t - 0.01;
  EXPECT_EQ(l.controlState(), ControlState::kActive);
  std::vector<Commanded> commands;
  ASSERT_NO_FATAL_FAILURE(externControls(sent, &commands));
  for (const auto& c : commands) EXPECT_TRUE(c.e.valid());
  EXPECT_EQ(commands.size(), 50u);  // 22-byte frames at 100 Hz fit the wire: every command goes out
  EXPECT_EQ(l.counters().releases_sent, releases0);
  // Stop commanding: the first Config = 0 goes out 50 ms (+ one 1 ms poll) later.
  std::vector<Commanded> releases;
  ASSERT_NO_FATAL_FAILURE(externControls(run(l, t, t + 0.5), &releases));
  for (const auto& c : releases) EXPECT_FALSE(c.e.valid());
  const double first_release = releases.empty() ? -1 : releases.front().t;
  EXPECT_NEAR(first_release - t_last, 0.050, 0.0025);
  EXPECT_EQ(releases.size(), 3u);  // release_repeats
  EXPECT_EQ(l.controlState(), ControlState::kHandedBack);
  EXPECT_EQ(l.lastHandBackReason(), HandBackReason::kWatchdog);
  EXPECT_EQ(l.counters().watchdog_trips, 1u);
  // Poll time from the last command frame to the first Config = 0 (what diagnostics report).
  EXPECT_NEAR(l.lastHandBackGapS(), 0.050, 0.0025);
  // Latched: a new command does not retake control (a stock FlightCtrl would take any frame
  // as a new grant); it is refused and counted, and nothing but Config = 0 goes out.
  l.onCommand(validCommand(1), t + 0.5);
  EXPECT_EQ(l.controlState(), ControlState::kHandedBack);
  EXPECT_EQ(l.counters().commands_refused_latched, 1u);
  std::vector<Commanded> after;
  ASSERT_NO_FATAL_FAILURE(externControls(run(l, t + 0.5, t + 0.6), &after));
  EXPECT_TRUE(after.empty());
  // Only the operator's enable re-arms it.
  l.setExternalControlEnabled(true, t + 0.6);
  EXPECT_EQ(l.controlState(), ControlState::kEnabledIdle);
  l.onCommand(validCommand(1), t + 0.6);
  EXPECT_EQ(l.controlState(), ControlState::kActive);
}

TEST(MikroKopterLinkState, InvalidCommandAndDisableHandBackAtOnce) {
  LinkState l;
  l.onPortOpened(0.0);
  run(l, 0.0, 0.1);
  l.setExternalControlEnabled(true, 0.1);
  run(l, 0.1, 0.5);
  l.onCommand(validCommand(5), 0.5);
  run(l, 0.5, 0.51);
  const uint64_t r0 = l.counters().releases_sent;
  ExternControl invalid = validCommand(5);
  invalid.config = 0;
  l.onCommand(invalid, 0.51);
  run(l, 0.51, 0.52);
  EXPECT_EQ(l.counters().releases_sent, r0 + 1);
  EXPECT_EQ(l.controlState(), ControlState::kHandedBack);  // the controller's release: latched
  EXPECT_EQ(l.lastHandBackReason(), HandBackReason::kReleased);
  EXPECT_EQ(l.counters().watchdog_trips, 0u);
  l.setExternalControlEnabled(true, 0.55);
  l.onCommand(validCommand(5), 0.6);
  l.setExternalControlEnabled(false, 0.6);
  const auto s = run(l, 0.6, 0.61);
  ASSERT_EQ(s.size(), 1u);
  ExternControl e;
  ASSERT_TRUE(ExternControl::unpack(s[0].f.payload, e));
  EXPECT_FALSE(e.valid());  // the pending valid command was dropped, the release sent
}

// Each way of handing back, then 20 valid commands at 100 Hz: none goes out until enabled.
struct HandBackCase {
  const char* what;
  HandBackReason reason;
};
class MikroKopterLinkLatch : public ::testing::TestWithParam<HandBackCase> {};

TEST_P(MikroKopterLinkLatch, NoCommandRetakesControlUntilEnabledAgain) {
  const HandBackCase& c = GetParam();
  LinkState l;
  l.onPortOpened(0.0);
  l.setExternalControlEnabled(true, 0.0);
  run(l, 0.0, 0.5);
  for (int i = 0; i < 10; ++i) {  // active at 100 Hz
    l.onCommand(validCommand(3), 0.5 + 0.01 * i);
    run(l, 0.5 + 0.01 * i, 0.51 + 0.01 * i);
  }
  ASSERT_EQ(l.controlState(), ControlState::kActive);
  const uint64_t sent0 = l.counters().commands_sent;
  double t = 0.6;
  switch (c.reason) {
    case HandBackReason::kReleased: {  // the controller's valid = false
      ExternControl r = validCommand(3);
      r.config = 0;
      l.onCommand(r, t);
      break;
    }
    case HandBackReason::kWatchdog:  // commands stop for more than 50 ms
      t = 0.7;
      break;
    case HandBackReason::kPortLost:  // the device goes away and comes back
      l.onPortClosed(t);
      l.onPortOpened(t + 0.05);
      break;
    case HandBackReason::kBattery:  // the failsafe (BatteryMonitor) asks for it
      EXPECT_TRUE(l.handBack(HandBackReason::kBattery, t));
      break;
    default:
      FAIL();
  }
  std::vector<Commanded> frames;
  ASSERT_NO_FATAL_FAILURE(externControls(run(l, 0.6, t + 0.01), &frames));
  EXPECT_EQ(l.controlState(), ControlState::kHandedBack) << c.what;
  EXPECT_EQ(l.lastHandBackReason(), c.reason) << c.what;
  EXPECT_EQ(l.counters().hand_backs, 1u) << c.what;
  EXPECT_EQ(l.counters().hand_backs_by[static_cast<int>(c.reason)], 1u) << c.what;
  EXPECT_FALSE(l.externalControlEnabled());
  // 20 fresh valid commands: all refused, counted; only Config = 0 frames on the wire.
  for (int i = 0; i < 20; ++i) {
    l.onCommand(validCommand(4), t + 0.01 + 0.01 * i);
    ASSERT_NO_FATAL_FAILURE(
        externControls(run(l, t + 0.01 + 0.01 * i, t + 0.02 + 0.01 * i), &frames));
  }
  for (const auto& f : frames) EXPECT_FALSE(f.e.valid()) << c.what << " at " << f.t;
  EXPECT_EQ(l.counters().commands_sent, sent0) << c.what;
  EXPECT_EQ(l.counters().commands_refused_latched, 20u) << c.what;
  EXPECT_FALSE(l.handBack(HandBackReason::kBattery, t + 0.3));  // already handed back: no-op
  EXPECT_EQ(l.counters().hand_backs, 1u);
  // The operator's enable: the next valid command is forwarded.
  l.setExternalControlEnabled(true, t + 0.3);
  EXPECT_EQ(l.counters().enables, 2u);
  l.onCommand(validCommand(4), t + 0.3);
  frames.clear();
  ASSERT_NO_FATAL_FAILURE(externControls(run(l, t + 0.3, t + 0.31), &frames));
  ASSERT_EQ(frames.size(), 1u) << c.what;
  EXPECT_TRUE(frames[0].e.valid());
  EXPECT_EQ(frames[0].e.nick, 4);
  EXPECT_EQ(l.controlState(), ControlState::kActive);
}

INSTANTIATE_TEST_SUITE_P(
    EveryHandBack, MikroKopterLinkLatch,
    ::testing::Values(HandBackCase{"controller release", HandBackReason::kReleased},
                      HandBackCase{"watchdog", HandBackReason::kWatchdog},
                      HandBackCase{"port lost", HandBackReason::kPortLost},
                      HandBackCase{"battery failsafe", HandBackReason::kBattery}),
    [](const ::testing::TestParamInfo<HandBackCase>& i) {
      return std::string(handBackReasonName(i.param.reason));
    });

TEST(MikroKopterLinkState, InvalidCommandBeforeAnyValidOneKeepsTheEnable) {
  // Enabled but nothing commanded yet (the controller still idle): nothing to hand back.
  LinkState l;
  l.onPortOpened(0.0);
  l.setExternalControlEnabled(true, 0.0);
  run(l, 0.0, 0.5);
  ExternControl invalid = validCommand(2);
  invalid.config = 0;
  l.onCommand(invalid, 0.5);
  EXPECT_EQ(l.controlState(), ControlState::kEnabledIdle);
  EXPECT_EQ(l.counters().hand_backs, 0u);
  // A low battery latches an idle enable too: the next valid command must not take control.
  EXPECT_TRUE(l.handBack(HandBackReason::kBattery, 0.5));
  EXPECT_EQ(l.controlState(), ControlState::kHandedBack);
  EXPECT_EQ(l.counters().hand_backs_by[static_cast<int>(HandBackReason::kBattery)], 1u);
  // Disabled: handBack has nothing to do.
  LinkState d;
  EXPECT_FALSE(d.handBack(HandBackReason::kBattery, 0.0));
  EXPECT_EQ(d.controlState(), ControlState::kDisabled);
  EXPECT_EQ(d.counters().hand_backs, 0u);
}

TEST(MikroKopterLinkState, StaleAndReconnect) {
  LinkState l;
  l.onPortOpened(0.0);
  Frame v;
  v.command = 'V';
  v.payload = VersionInfo{0, 84, 11, 0, 2, {0, 0, 0, 0, 0}}.pack();
  l.onFrameReceived(v, 0.1);
  EXPECT_EQ(l.portState(0.2), PortState::kStreaming);
  EXPECT_EQ(l.portState(0.7), PortState::kStale);
  ASSERT_TRUE(l.version().has_value());
  EXPECT_EQ(l.version()->sw_minor, 84);
  l.onPortClosed(1.0);
  EXPECT_EQ(l.portState(1.0), PortState::kClosed);
  l.onPortOpened(2.0);
  EXPECT_EQ(l.counters().connections, 2u);
  const auto s = run(l, 2.0, 2.1);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s[0].f.command, 'd');  // the subscription is renewed at once after reconnecting
}

TEST(MikroKopterCommandConversion, ScalingClampingAndNaN) {
  CommandScaling s;
  AttitudeThrust c;
  c.pitch_rad = 0.1;
  c.roll_rad = -0.05;
  c.yaw_rate_radps = 0.2;
  c.thrust = 0.5;
  c.valid = true;
  ExternControl e = externControlFromCommand(c, s);
  EXPECT_EQ(e.nick, 6);   // 0.1 * 57.14 = 5.7
  EXPECT_EQ(e.roll, -3);  // -2.857
  EXPECT_EQ(e.yaw, 8);
  EXPECT_EQ(e.gas, 128);  // 127.5 rounds away from zero
  EXPECT_TRUE(e.valid());
  const AttitudeThrust back = commandFromExternControl(e, s);
  EXPECT_NEAR(back.pitch_rad, 0.1, 0.5 / 57.14);
  c.pitch_rad = 10.0;  // saturates
  c.thrust = 3.0;
  e = externControlFromCommand(c, s);
  EXPECT_EQ(e.nick, 127);
  EXPECT_EQ(e.gas, 255);
  c.roll_rad = std::numeric_limits<double>::quiet_NaN();  // never a command from NaN
  e = externControlFromCommand(c, s);
  EXPECT_FALSE(e.valid());
  EXPECT_EQ(e.gas, 0);
  c.roll_rad = 0.0;
  c.valid = false;
  EXPECT_FALSE(externControlFromCommand(c, s).valid());
}
