// Simulated FlightCtrl: the D rate is the link budget's (94 bytes at 57600 baud = 61.3 Hz
// when asked for 100 Hz), ExternControl drives the eq. 23 model, the firmware's timeouts
// (the stock 5.1 s without any frame, or the 'b'-only option; 4 s without 'd') apply, the stock
// stick mixing and RC switch hold, and injected faults reach the receiver exactly.
#include <gtest/gtest.h>

#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/stream_decoder.h"
#include "pole_quad/sim/simulated_flight_ctrl.h"

using namespace pole_quad::mikrokopter;
using pole_quad::sim::SimulatedFlightCtrl;

namespace {
struct Harness {
  SimulatedFlightCtrl fc;
  StreamDecoder rx;
  std::vector<std::pair<double, Frame>> frames;
  double t = 0.0;
  explicit Harness(const pole_quad::sim::SimulatedFlightCtrlParams& p = {}) : fc(p) {
    rx.setFrameHandler([this](const Frame& f, std::size_t) { frames.emplace_back(t, f); });
    fc.step(0.0, buf);
  }
  void send(char cmd, const std::vector<uint8_t>& p) { fc.receive(encodeFrame(1, cmd, p), t); }
  void runUntil(double t_end, double dt = 0.001) {
    while (t < t_end - 1e-12) {
      t += dt;
      buf.clear();
      fc.step(t, buf);
      rx.feed(buf);
    }
  }
  int count(char c, double from, double to) const {
    int n = 0;
    for (const auto& f : frames) n += (f.second.command == c && f.first > from && f.first <= to);
    return n;
  }
  FlightCtrlSample lastSample() const {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
      if (it->second.command != 'D') continue;
      DebugOut d;
      EXPECT_TRUE(DebugOut::unpack(it->second.payload, d));
      return sampleFromDebug(d, AnalogMap());
    }
    return FlightCtrlSample();
  }
  std::string buf;
};
}  // namespace

TEST(MikroKopterSimulatedFc, DebugRateIsSetByTheLinkBudget) {
  Harness h;
  for (int i = 0; i < 5; ++i) {  // renewed every 2 s (the FC drops it after 4 s)
    h.send('d', {1});            // 10 ms asked; the 94-byte frame needs 16.32 ms at 57600
    h.runUntil(2.0 * (i + 1));
  }
  // 9 s at 57600 / 940 = 61.28 Hz.
  EXPECT_NEAR(h.count('D', 1.0, 10.0), 9.0 * 57600.0 / 940.0, 1.5);
  Harness slow;
  slow.send('d', {5});  // 50 ms: below the budget, the requested rate holds
  slow.runUntil(3.0);
  EXPECT_NEAR(slow.count('D', 1.0, 3.0), 40, 1);
}

TEST(MikroKopterSimulatedFc, FasterBaudGivesThePapersSeventyHz) {
  pole_quad::sim::SimulatedFlightCtrlParams p;
  p.baud = 115200;
  Harness h(p);
  h.send('d', {1});
  h.runUntil(3.0);
  // At 115200 the wire allows 122 Hz; the requested 100 Hz (10 ms) holds.
  EXPECT_NEAR(h.count('D', 1.0, 3.0), 200, 1);
}

TEST(MikroKopterSimulatedFc, SubscriptionExpiresAfterFourSecondsWithoutRenewal) {
  Harness h;
  h.send('d', {1});
  h.runUntil(6.0);
  EXPECT_GT(h.count('D', 3.0, 3.9), 50);
  EXPECT_EQ(h.count('D', 4.05, 6.0), 0);
  EXPECT_FALSE(h.fc.streaming());
}

TEST(MikroKopterSimulatedFc, AnswersVersionAndLabels) {
  Harness h;
  h.send('v', {});
  h.send('a', {9});
  h.runUntil(0.1);
  ASSERT_EQ(h.count('V', 0, 1), 1);
  ASSERT_EQ(h.count('A', 0, 1), 1);
  for (const auto& f : h.frames) {
    if (f.second.command == 'V') {
      VersionInfo v;
      ASSERT_TRUE(VersionInfo::unpack(f.second.payload, v));
      EXPECT_EQ(v.sw_minor, 84);
    } else if (f.second.command == 'A') {
      AnalogLabel l;
      ASSERT_TRUE(AnalogLabel::unpack(f.second.payload, l));
      EXPECT_EQ(l.index, 9);
      EXPECT_EQ(l.label, "Voltage [0.1V]");
    }
  }
}

TEST(MikroKopterSimulatedFc, ExternControlDrivesEq23AndFallsBackAfterFiveSeconds) {
  // The 'b'-only watchdog option (the stock one, reset by the 'd' renewals below, is tested in
  // StockWatchdogIsResetByAnyFrameAndHoldsTheLastCommand).
  pole_quad::sim::SimulatedFlightCtrlParams p;
  p.extern_timeout_s = 5.0;
  p.extern_timeout_any_frame = false;
  Harness h(p);
  h.send('d', {1});
  ExternControl e;
  e.nick = 20;  // 80 stick units -> 0.35 rad at steady state
  e.gas = 120;
  e.config = 1;
  e.frame = 3;  // asks for a confirm
  h.send('b', e.pack());
  h.runUntil(2.0);
  EXPECT_TRUE(h.fc.externalActive());
  EXPECT_NEAR(h.fc.pitchRad(), 80 * 8.75e-5 / 0.02, 1e-4);
  EXPECT_EQ(h.count('B', 0, 1), 1);
  // The bridge decodes the FC's angle (0.1 deg quantisation) and specific force.
  const FlightCtrlSample s = h.lastSample();
  EXPECT_NEAR(s.pitch_rad, 0.35, 0.002);
  EXPECT_NEAR(s.acc_x_mps2, 9.80665 * std::sin(0.35), 0.16);  // 64 counts per g
  EXPECT_NEAR(s.voltage_v, 12.0, 1e-9);
  EXPECT_NEAR(s.altitude_m, 1.0, 1e-9);
  // Keep renewing the debug subscription only; no more 'b': back to RC after 5 s.
  h.send('d', {1});
  h.runUntil(4.0);
  h.send('d', {1});
  h.runUntil(4.9);
  EXPECT_TRUE(h.fc.externalActive());
  h.runUntil(5.1);
  EXPECT_FALSE(h.fc.externalActive());
  h.runUntil(7.0);
  EXPECT_NEAR(h.fc.pitchRad(), 0.0, 1e-3);  // RC sticks centred
}

namespace {
uint8_t lastStatus(const Harness& h) {
  for (auto it = h.frames.rbegin(); it != h.frames.rend(); ++it) {
    if (it->second.command != 'D') continue;
    DebugOut d;
    EXPECT_TRUE(DebugOut::unpack(it->second.payload, d));
    return d.status[0];
  }
  return 0xff;
}
}  // namespace

TEST(MikroKopterSimulatedFc, StockWatchdogIsResetByAnyFrameAndHoldsTheLastCommand) {
  Harness h;                                              // defaults: the stock firmware
  EXPECT_DOUBLE_EQ(h.fc.params().extern_timeout_s, 5.1);  // 255 x 20 ms
  h.send('d', {1});
  ExternControl e;
  e.nick = 20;  // 0.35 rad
  e.gas = 120;
  e.config = 1;
  h.send('b', e.pack());
  // Only debug renewals from here on: each one resets the watchdog, the last command stays.
  h.runUntil(4.0);
  h.send('d', {1});
  h.runUntil(8.0);
  h.send('d', {1});
  h.runUntil(13.0);
  EXPECT_TRUE(h.fc.externalActive()) << "a 'd' at 8.0 s keeps it to 13.1 s";
  EXPECT_NEAR(h.fc.pitchRad(), 0.35, 1e-3) << "the 13 s old command is still flown";
  EXPECT_EQ(lastStatus(h), 0x01);
  EXPECT_NEAR(h.fc.watchdogAgeS(h.t), 5.0, 0.002);  // to the harness's 1 ms step
  h.runUntil(13.2);
  EXPECT_FALSE(h.fc.externalActive());
  // Silence from the start: exactly 5.1 s.
  Harness q;
  q.send('b', e.pack());
  q.runUntil(5.09);
  EXPECT_TRUE(q.fc.externalActive());
  q.runUntil(5.11);
  EXPECT_FALSE(q.fc.externalActive());
}

TEST(MikroKopterSimulatedFc, StockMixingAddsTheSticksAndGasIsAtMostTheStickThrottle) {
  Harness h;
  ExternControl rc;
  rc.nick = 10;  // the pilot holds a little nick
  rc.gas = 100;  // and his throttle stick at 100
  h.fc.setRcInput(rc);
  h.send('d', {1});
  ExternControl e;
  e.nick = 20;
  e.gas = 120;
  e.config = 1;
  h.send('b', e.pack());
  h.runUntil(2.0);
  // (10 + 20) units x STICK_GAIN 4 = 120 stick units -> 120 x 8.75e-5 / 0.02 rad.
  EXPECT_NEAR(h.fc.pitchRad(), 120 * 8.75e-5 / 0.02, 1e-4);
  EXPECT_EQ(h.fc.appliedInput().gas, 100);  // min(120, 100)
  EXPECT_NEAR(h.lastSample().gas, 100.0, 1e-9);
  e.gas = 80;
  h.send('b', e.pack());
  h.runUntil(2.1);
  EXPECT_EQ(h.fc.appliedInput().gas, 80);  // the computer can only lower it
  // Bad input: sums beyond int8 saturate instead of wrapping.
  e.nick = 127;
  h.send('b', e.pack());
  EXPECT_EQ(h.fc.appliedInput().nick, 127);
  // The option: ExternControl replaces the sticks.
  pole_quad::sim::SimulatedFlightCtrlParams p;
  p.external_adds_to_sticks = false;
  Harness r(p);
  r.fc.setRcInput(rc);
  e.nick = 20;
  e.gas = 120;
  r.send('b', e.pack());
  r.runUntil(2.0);
  EXPECT_NEAR(r.fc.pitchRad(), 80 * 8.75e-5 / 0.02, 1e-4);
  EXPECT_EQ(r.fc.appliedInput().gas, 120);
}

TEST(MikroKopterSimulatedFc, RcSwitchOffIgnoresExternControlAndOnRestoresIt) {
  Harness h;
  h.send('d', {1});
  ExternControl e;
  e.nick = 20;
  e.config = 1;
  h.send('b', e.pack());
  h.runUntil(1.5);
  EXPECT_TRUE(h.fc.externalActive());
  h.fc.setRcSwitch(false);  // the pilot takes over
  EXPECT_FALSE(h.fc.externalActive());
  h.send('b', e.pack());  // still commanding: ignored
  h.runUntil(3.0);
  EXPECT_NEAR(h.fc.pitchRad(), 0.0, 1e-3);  // the pilot's centred sticks
  EXPECT_EQ(lastStatus(h), 0x00);
  h.fc.setRcSwitch(true);  // given back: the last ExternControl applies at once
  EXPECT_TRUE(h.fc.externalActive());
  h.runUntil(4.5);
  EXPECT_NEAR(h.fc.pitchRad(), 0.35, 2e-3);
  EXPECT_EQ(lastStatus(h), 0x01);
}

TEST(MikroKopterSimulatedFc, ConfigZeroHandsBackAtOnce) {
  Harness h;
  ExternControl e;
  e.nick = -30;
  e.config = 1;
  h.send('b', e.pack());
  h.runUntil(1.0);
  EXPECT_LT(h.fc.pitchRad(), -0.4);
  h.send('b', ExternControl().pack());
  EXPECT_FALSE(h.fc.externalActive());
}

TEST(MikroKopterSimulatedFc, InjectedFaultsAreCountedExactlyByTheReceiver) {
  Harness h;
  h.send('d', {1});
  h.runUntil(0.5);
  const uint64_t ok0 = h.rx.stats().frames;
  h.fc.injectBadCrc(3);
  h.fc.injectTruncated(2);
  h.fc.injectGarbage(25);
  h.runUntil(1.5);
  EXPECT_EQ(h.rx.stats().count(Rejection::kBadCrc), 3u);
  EXPECT_EQ(h.rx.stats().count(Rejection::kTruncated), 2u);
  EXPECT_EQ(h.rx.stats().count(Rejection::kGarbage), 25u);
  EXPECT_EQ(h.rx.stats().count(Rejection::kMalformed), 0u);
  // Every frame the FC sent intact arrived.
  EXPECT_EQ(h.rx.stats().frames, h.fc.stats().debug_frames_sent - 5);
  EXPECT_GT(h.rx.stats().frames, ok0);
}

TEST(MikroKopterSimulatedFc, MalformedRequestsChangeNothingAndAreCounted) {
  Harness h;
  h.send('d', {});                            // debug request without its interval byte: ignored
  h.send('b', std::vector<uint8_t>(5));       // ExternControl of 6 bytes (5 + pad): ignored
  h.send('a', {});                            // label request without index: ignored
  h.send('Z', {1, 2, 3});                     // not a FlightCtrl command: counted, ignored
  h.fc.receive(std::string("#bv@y\r"), h.t);  // bad CRC
  h.fc.receive(std::string("\x01\x02garbage"), h.t);
  h.runUntil(0.5);
  EXPECT_FALSE(h.fc.streaming());
  EXPECT_FALSE(h.fc.externalActive());
  EXPECT_EQ(h.fc.stats().commands_received, 0u);
  EXPECT_TRUE(h.frames.empty());  // nothing was answered
  EXPECT_EQ(h.fc.rxStats().count(Rejection::kUnknownCommand), 1u);
  EXPECT_EQ(h.fc.rxStats().count(Rejection::kBadCrc), 1u);
  EXPECT_EQ(h.fc.rxStats().count(Rejection::kGarbage), 9u);
  EXPECT_EQ(h.fc.rxStats().frames, 3u);
}

TEST(MikroKopterSimulatedFc, HangIsSilentAndDeaf) {
  Harness h;
  h.send('d', {1});
  h.runUntil(0.5);
  h.fc.hang(1.5);
  h.send('v', {});  // ignored while hung
  h.runUntil(2.0);
  EXPECT_EQ(h.count('D', 0.52, 1.5), 0);
  EXPECT_EQ(h.count('V', 0, 2.0), 0);
  EXPECT_GT(h.count('D', 1.5, 2.0), 25);  // the subscription (from t = 0) is still alive
}
