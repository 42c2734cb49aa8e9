// The controller's cycle (servo_cycle.h): vision-fix detection from the EKF's update count,
// staleness of both estimates, the watchdog's decision, hand-back on disable, the pad's
// enable/disable, topic set-points in joystick mode, and refused battery readings.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/control/servo_cycle.h"

using namespace pole_quad::control;

namespace {

HorizontalEstimate horizontal(double stamp_s, std::uint64_t updates, double x = -1.2) {
  HorizontalEstimate h;
  h.stamp_s = stamp_s;
  h.position_m << x, 0.0;
  h.velocity_mps << 0.01, -0.02;
  h.updates = updates;
  return h;
}

AltitudeEstimate altitude(double stamp_s, double height_m = 0.6) {
  AltitudeEstimate a;
  a.stamp_s = stamp_s;
  a.z_m = -height_m;
  a.vz_mps = 0.05;  // sinking at 5 cm/s
  return a;
}

}  // namespace

TEST(ServoCycle, AVisionFixIsAGrowingUpdateCountNeverTheFirstEstimate) {
  ServoCycle c;
  const CycleTrigger first = c.onHorizontal(horizontal(1.00, 7), 1.02);
  EXPECT_TRUE(first.run);
  EXPECT_DOUBLE_EQ(first.stamp_s, 1.00);
  EXPECT_FALSE(first.vision_fix);  // nothing to compare with yet
  EXPECT_TRUE(c.onHorizontal(horizontal(1.01, 9), 1.03).vision_fix);
  // The same count again: an IMU-only prediction, no fix.
  EXPECT_FALSE(c.onHorizontal(horizontal(1.02, 9), 1.04).vision_fix);
  // Bad input: the count going backwards (an EKF restarted from zero) is no fix either.
  EXPECT_FALSE(c.onHorizontal(horizontal(1.03, 2), 1.05).vision_fix);
  EXPECT_TRUE(c.onHorizontal(horizontal(1.04, 3), 1.06).vision_fix);
}

TEST(ServoCycle, InputAppliesBothTimeouts) {
  ServoCycleParams p;  // 0.05 s horizontal, 0.2 s altitude
  ServoCycle c(p);
  // No estimate at all: position NaN, altitude not valid, the default battery.
  ServoInput in = c.input(5.0, false);
  EXPECT_TRUE(std::isnan(in.position_m.x()));
  EXPECT_FALSE(in.altitude_valid);
  EXPECT_DOUBLE_EQ(in.battery_voltage_v, 12.0);

  c.onHorizontal(horizontal(5.0, 1, -1.3), 5.0);
  c.onAltitude(altitude(4.9, 0.7));
  in = c.input(5.04, true);
  EXPECT_TRUE(in.horizontal_valid);
  EXPECT_DOUBLE_EQ(in.stamp_s, 5.04);
  EXPECT_DOUBLE_EQ(in.position_m.x(), -1.3);
  EXPECT_DOUBLE_EQ(in.velocity_mps.y(), -0.02);
  EXPECT_TRUE(in.altitude_valid);
  EXPECT_DOUBLE_EQ(in.height_m, 0.7);          // W z down -> height up
  EXPECT_DOUBLE_EQ(in.climb_rate_mps, -0.05);  // sinking

  // 0.06 s after the horizontal estimate: its position is not used, its velocity is kept.
  in = c.input(5.06, false);
  EXPECT_TRUE(std::isnan(in.position_m.x()));
  EXPECT_TRUE(std::isnan(in.position_m.y()));
  EXPECT_DOUBLE_EQ(in.velocity_mps.x(), 0.01);
  EXPECT_TRUE(in.altitude_valid);  // 0.16 s old, within 0.2 s
  // 0.21 s after the altitude estimate: stale.
  EXPECT_FALSE(c.input(5.11, false).altitude_valid);
  // Bad input: a cycle stamped before the estimates (a horizontal estimate from the future,
  // clocks apart) is stale by the same absolute age.
  EXPECT_TRUE(std::isnan(c.input(4.94, false).position_m.x()));
  EXPECT_FALSE(c.input(4.69, false).altitude_valid);
}

TEST(ServoCycle, BatteryReadingsThatAreNoVoltageAreRefusedAndCounted) {
  ServoCycle c;
  EXPECT_TRUE(c.onBattery(11.4));
  // Bad input: NaN, infinite, zero and negative voltages; each keeps the last good one.
  EXPECT_FALSE(c.onBattery(std::nan("")));
  EXPECT_FALSE(c.onBattery(INFINITY));
  EXPECT_FALSE(c.onBattery(0.0));
  EXPECT_FALSE(c.onBattery(-11.1));
  EXPECT_DOUBLE_EQ(c.batteryVoltage(), 11.4);
  EXPECT_DOUBLE_EQ(c.input(0.0, false).battery_voltage_v, 11.4);
  EXPECT_EQ(c.counters().batteries_refused, 4u);
}

TEST(ServoCycle, WatchdogRunsOnlyWhenEnabledWithAnAltitudeAndNoRecentHorizontal) {
  ServoCycle c;  // horizontal timeout 0.05 s
  c.onAltitude(altitude(10.0));
  EXPECT_FALSE(c.watchdog(10.0).run);  // not enabled
  c.enable(true);
  CycleTrigger t = c.watchdog(10.0);  // never a horizontal estimate
  ASSERT_TRUE(t.run);
  EXPECT_DOUBLE_EQ(t.stamp_s, 10.0);
  EXPECT_FALSE(t.vision_fix);
  EXPECT_TRUE(t.watchdog);
  c.cycle(t, 10.0);
  // The same altitude estimate again: nothing new to act on.
  EXPECT_FALSE(c.watchdog(10.01).run);
  c.onAltitude(altitude(10.01));
  EXPECT_TRUE(c.watchdog(10.01).run);

  // A horizontal estimate received 0.04 s ago (local clock) keeps the watchdog quiet ...
  c.onHorizontal(horizontal(10.0, 1), 10.02);
  c.onAltitude(altitude(10.03));
  EXPECT_FALSE(c.watchdog(10.06).run);
  // ... 0.06 s after it the watchdog has taken over.
  EXPECT_TRUE(c.watchdog(10.08).run);
  EXPECT_EQ(c.counters().watchdog_cycles, 1u);
  EXPECT_EQ(c.counters().cycles, 1u);

  // Bad input: an altitude estimate stamped before the last cycle (a replayed or reordered
  // message) does not run a cycle.
  c.cycle(c.watchdog(10.08), 10.08);
  c.onAltitude(altitude(10.02));
  EXPECT_FALSE(c.watchdog(10.2).run);
  c.enable(false);
  c.onAltitude(altitude(10.3));
  EXPECT_FALSE(c.watchdog(10.3).run);
}

TEST(ServoCycle, CyclesServoOnFixesAndHandBackWhenVisionStops) {
  ServoParams sp;  // hold after 0.1 s without a fix, hand back after lost_handback_after_s
  ServoCycle c(ServoCycleParams(), sp);
  c.onAltitude(altitude(0.0));
  // Idle: the cycle runs but publishes nothing.
  CycleResult r = c.cycle(c.onHorizontal(horizontal(0.0, 1), 0.0), 0.0);
  EXPECT_FALSE(r.publish);
  EXPECT_FALSE(r.mode.changed);
  EXPECT_EQ(c.counters().commands, 0u);

  c.enable(true);
  std::uint64_t updates = 1;
  double t = 0.0;
  ModeChange to_servoing;
  for (int i = 1; i <= 50; ++i) {
    t = 0.01 * i;
    c.onAltitude(altitude(t));
    r = c.cycle(c.onHorizontal(horizontal(t, ++updates), t), t);
    if (r.mode.changed) to_servoing = r.mode;
    EXPECT_TRUE(r.publish);
  }
  EXPECT_TRUE(to_servoing.changed);
  EXPECT_EQ(to_servoing.from, ServoMode::kIdle);
  EXPECT_EQ(to_servoing.to, ServoMode::kServoing);
  EXPECT_EQ(c.mode(), ServoMode::kServoing);
  EXPECT_TRUE(r.command.valid);
  EXPECT_DOUBLE_EQ(c.lastCycleStamp(), 0.5);

  // The camera stops: the watchdog cycles on the altitude alone; after 0.1 s hold level, after
  // lost_handback_after_s hand back (latched: resume_after_hand_back false).
  ServoMode seen_hold = ServoMode::kIdle;
  double hold_at = -1.0, hand_back_at = -1.0;
  for (int i = 1; i <= 400; ++i) {
    const double now = t + 0.01 * i + 0.005;  // off the timeouts' edges
    c.onAltitude(altitude(now));
    const CycleTrigger w = c.watchdog(now);
    if (!w.run) continue;
    r = c.cycle(w, now);
    if (r.mode.changed && r.mode.to == ServoMode::kHoldLevel) {
      seen_hold = r.mode.to;
      hold_at = now;
    }
    if (r.mode.changed && r.mode.to == ServoMode::kHandedBack) hand_back_at = now;
  }
  EXPECT_EQ(seen_hold, ServoMode::kHoldLevel);
  // The first watchdog cycle (0.055 s after the last estimate) already holds: the horizontal
  // position is older than 0.05 s, so not used. The last fix at 0.5 s; the first cycle past the
  // hand-back time is on the grid's 0.005 s offset.
  EXPECT_NEAR(hold_at, 0.555, 1e-9);
  EXPECT_NEAR(hand_back_at, 0.505 + sp.lost_handback_after_s, 1e-9);
  EXPECT_FALSE(r.command.valid);
  EXPECT_TRUE(c.controller().handBackLatched());
  // The watchdog did not run during the first 0.05 s after the last horizontal estimate.
  EXPECT_EQ(c.counters().watchdog_cycles, 400u - 4u);
  EXPECT_EQ(c.counters().transitions, 3u);  // idle -> servoing -> hold -> handed back
}

TEST(ServoCycle, DisableSendsAReleaseStampedLikeTheLastCycle) {
  ServoCycle c;
  EnableResult e = c.enable(true);
  EXPECT_TRUE(e.applied);
  EXPECT_FALSE(e.send_release);
  EXPECT_FALSE(e.mode.changed);
  c.onAltitude(altitude(2.0));
  c.cycle(c.onHorizontal(horizontal(2.0, 1), 2.0), 2.0);
  c.cycle(c.onHorizontal(horizontal(2.01, 2), 2.01), 2.01);
  ASSERT_EQ(c.mode(), ServoMode::kServoing);
  e = c.enable(false);
  EXPECT_TRUE(e.send_release);
  EXPECT_DOUBLE_EQ(e.release_stamp_s, 2.01);
  EXPECT_TRUE(e.mode.changed);
  EXPECT_EQ(e.mode.from, ServoMode::kServoing);
  EXPECT_EQ(e.mode.to, ServoMode::kIdle);
  // Disabling again: another release (the bridge may have missed one), no mode change.
  e = c.enable(false);
  EXPECT_TRUE(e.send_release);
  EXPECT_FALSE(e.mode.changed);
}

TEST(ServoCycle, ThePadEnablesAndDisablesOnlyInJoystickModeWithButtons) {
  JoystickParams jp;  // LB (4) dead-man, Start (7) enable, Back (6) disable
  ServoCycle c(ServoCycleParams(), ServoParams(), jp);
  const std::vector<float> axes(8, 0.0f);
  std::vector<int> none(11, 0), start(11, 0), back(11, 0);
  start[4] = start[7] = 1;
  back[6] = 1;
  double t = 0.0;
  auto joy = [&](const std::vector<int>& b) { return c.onJoy(axes, b, t += 0.05); };
  // Topic mode: Start is ignored.
  joy(none);
  EXPECT_FALSE(joy(start).enable.applied);
  EXPECT_FALSE(c.enabled());
  c.setJoystickMode(true);
  joy(none);
  ServoCycle::JoyResult r = joy(start);
  EXPECT_TRUE(r.enable.applied);
  EXPECT_TRUE(r.enable.on);
  EXPECT_TRUE(c.enabled());
  joy(none);
  EXPECT_FALSE(joy(start).enable.applied);  // already enabled: nothing to do
  r = joy(back);
  EXPECT_TRUE(r.enable.applied);
  EXPECT_FALSE(r.enable.on);
  EXPECT_TRUE(r.enable.send_release);
  EXPECT_FALSE(c.enabled());
  // Buttons switched off: Start does nothing even in joystick mode.
  c.setJoystickButtonsEnable(false);
  joy(none);
  EXPECT_FALSE(joy(start).enable.applied);
  // Bad input: a message with too few buttons is refused (and counted by the mapping).
  r = c.onJoy(axes, std::vector<int>(3, 1), t += 0.05);
  EXPECT_EQ(r.rejection, JoystickRejection::kTooFewButtons);
  EXPECT_FALSE(r.enable.applied);
  EXPECT_EQ(c.joystick().counters().too_few_buttons, 1u);
}

TEST(ServoCycle, TopicSetpointsAreIgnoredInJoystickModeAndClippedOtherwise) {
  ServoCycle c;  // envelope: stand-off 0.6-3 m, height 0.2-1.8 m
  Setpoint sp;
  sp.x_m = -1.5;
  sp.height_m = 1.0;
  EXPECT_EQ(c.onSetpoint(sp), SetpointOutcome::kAccepted);
  EXPECT_DOUBLE_EQ(c.controller().setpoint().x_m, -1.5);
  // Bad input: 0.3 m from the pole, inside the envelope's stand-off: clipped to 0.6 m.
  sp.x_m = -0.3;
  EXPECT_EQ(c.onSetpoint(sp), SetpointOutcome::kClipped);
  EXPECT_DOUBLE_EQ(c.controller().setpoint().x_m, -0.6);
  // Bad input: a NaN height is refused, the previous set-point kept.
  sp.x_m = -1.0;
  sp.height_m = std::nan("");
  EXPECT_EQ(c.onSetpoint(sp), SetpointOutcome::kClipped);
  EXPECT_DOUBLE_EQ(c.controller().setpoint().x_m, -0.6);
  c.setJoystickMode(true);
  sp.height_m = 1.0;
  EXPECT_EQ(c.onSetpoint(sp), SetpointOutcome::kIgnoredJoystick);
  EXPECT_DOUBLE_EQ(c.controller().setpoint().x_m, -0.6);
  EXPECT_EQ(c.counters().setpoints_ignored_joystick, 1u);
}

TEST(ServoCycle, ReconfiguredParametersApplyAtTheNextCycle) {
  ServoCycle c;
  ServoParams p;
  p.horizontal.position_kp = 2.5;
  c.setServoParamsAtNextCycle(p);
  EXPECT_DOUBLE_EQ(c.controller().params().horizontal.position_kp, 1.0);
  CycleTrigger quiet;  // a trigger that does not run changes nothing
  c.cycle(quiet, 0.0);
  EXPECT_DOUBLE_EQ(c.controller().params().horizontal.position_kp, 1.0);
  EXPECT_EQ(c.counters().cycles, 0u);
  c.cycle(c.onHorizontal(horizontal(1.0, 1), 1.0), 1.0);
  EXPECT_DOUBLE_EQ(c.controller().params().horizontal.position_kp, 2.5);
  EXPECT_EQ(c.counters().cycles, 1u);
}
