// The controller's side of the safety case (servo_cycle.h, keep_out_monitor.h,
// pole_servo_controller.h): each bad input and what must happen. Out-of-order and stale
// estimates hold the last command or latch, never a one-cycle invalid command; an enable that
// never sees the pole expires; the keep-out monitor's range from the edges, its breaches and
// the hand-back they cause; braking on loss; the stand-off checks; the pre-flight checks; why a
// wrong pole diameter needs a pre-flight check (the bound on its observability in flight).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "pole_quad/control/keep_out_monitor.h"
#include "pole_quad/control/servo_cycle.h"
#include "pole_quad/geometry/pole_projection.h"

using namespace pole_quad::control;
namespace geo = pole_quad::geometry;

namespace {

HorizontalEstimate horizontal(double stamp_s, std::uint64_t updates, double x = -1.2,
                              double vx = 0.0) {
  HorizontalEstimate h;
  h.stamp_s = stamp_s;
  h.position_m << x, 0.0;
  h.velocity_mps << vx, 0.0;
  h.updates = updates;
  return h;
}

AltitudeEstimate altitude(double stamp_s, double height_m = 0.6) {
  AltitudeEstimate a;
  a.stamp_s = stamp_s;
  a.z_m = -height_m;
  return a;
}

// The exact edges of the pole seen from (x, y) with the default camera and a 0.15 m pole.
std::array<geo::ImageLine, 2> edges(double x, double y, double roll = 0.0, double pitch = 0.0,
                                    double yaw = 0.0, double diameter = 0.15) {
  geo::PoleParams pole;
  pole.diameter_m = diameter;
  geo::PoleView v;
  EXPECT_TRUE(geo::projectPoleEdges(geo::CameraIntrinsics(), pole, x, y, roll, pitch, yaw, &v));
  return v.lines;
}

// Servoing at x = -1.2 m with fixes every 10 ms from t = 0 to `until`, the edges agreeing.
double servoUntil(ServoCycle* c, double until, std::uint64_t* updates) {
  c->enable(true, 0.0);
  double t = 0.0;
  for (int i = 0; t < until - 1e-9; ++i) {
    t = 0.01 * i;
    c->onAltitude(altitude(t));
    c->onEdges(t, true, edges(-1.2, 0.0));
    c->cycle(c->onHorizontal(horizontal(t, ++*updates), t + 0.02), t + 0.02);
  }
  EXPECT_EQ(c->mode(), ServoMode::kServoing);
  return t;
}

}  // namespace

TEST(ControlSafety, AnOutOfOrderEstimateIsRefusedAndTheLastCommandHolds) {
  ServoCycle c;
  std::uint64_t n = 0;
  const double t = servoUntil(&c, 1.0, &n);
  const std::uint64_t commands = c.counters().commands;
  // Stamped before the previous estimate (a reordered message): no cycle, nothing sent.
  CycleTrigger tr = c.onHorizontal(horizontal(t - 0.05, ++n), t + 0.03);
  EXPECT_FALSE(tr.run);
  EXPECT_EQ(c.lastRefusal(), EstimateRefusal::kOutOfOrder);
  CycleResult r = c.cycle(tr, t + 0.03);
  EXPECT_FALSE(r.publish);
  // ... and a duplicate stamp likewise.
  EXPECT_FALSE(c.onHorizontal(horizontal(t, ++n), t + 0.03).run);
  EXPECT_EQ(c.counters().estimates_refused_order, 2u);
  EXPECT_EQ(c.counters().commands, commands);
  EXPECT_EQ(c.mode(), ServoMode::kServoing);
  // The next good one servos on: one refused does not latch.
  r = c.cycle(c.onHorizontal(horizontal(t + 0.01, ++n), t + 0.03), t + 0.03);
  EXPECT_TRUE(r.publish);
  EXPECT_TRUE(r.command.valid);
  EXPECT_FALSE(c.controller().handBackLatched());
}

TEST(ControlSafety, TheControlLawAnswersAnOutOfOrderInputWithThePreviousCommand) {
  PoleServoController ctl;
  ctl.enable(true);
  ServoInput in;
  in.horizontal_valid = in.altitude_valid = true;
  in.position_m << -1.1, 0.05;
  in.height_m = 0.6;
  ServoCommand last;
  for (int i = 0; i < 20; ++i) {
    in.stamp_s = 0.01 * i;
    last = ctl.update(in);
  }
  ASSERT_TRUE(last.valid);
  in.stamp_s = 0.1;  // before the last input's 0.19 s
  const ServoCommand again = ctl.update(in);
  EXPECT_TRUE(again.valid);  // not the one-cycle invalid command (a Config = 0 blip)
  EXPECT_EQ(again.mode, ServoMode::kServoing);
  EXPECT_DOUBLE_EQ(again.pitch_rad, last.pitch_rad);
  EXPECT_DOUBLE_EQ(again.roll_rad, last.roll_rad);
  EXPECT_DOUBLE_EQ(again.thrust, last.thrust);
  EXPECT_EQ(ctl.outOfOrderInputs(), 1u);
  in.stamp_s = std::nan("");
  EXPECT_TRUE(ctl.update(in).valid);
  EXPECT_EQ(ctl.outOfOrderInputs(), 2u);
}

TEST(ControlSafety, StaleEstimatesAreRefusedAndFiveInARowLatchAHandBack) {
  ServoCycle c;  // max_estimate_age_s 0.2, max_refused_estimates 5
  std::uint64_t n = 0;
  double t = servoUntil(&c, 1.0, &n);
  for (int i = 1; i <= 4; ++i) {
    t += 0.01;
    const CycleTrigger tr = c.onHorizontal(horizontal(t, ++n), t + 0.25);  // 0.25 s old
    EXPECT_FALSE(tr.run) << i;
    EXPECT_FALSE(c.cycle(tr, t + 0.25).publish);
  }
  EXPECT_EQ(c.counters().estimates_refused_stale, 4u);
  EXPECT_EQ(c.mode(), ServoMode::kServoing);
  // The fifth: a latched hand-back, reported as a mode change with one invalid command.
  t += 0.01;
  const CycleTrigger tr = c.onHorizontal(horizontal(t, ++n), t + 0.25);
  ASSERT_TRUE(tr.run);
  EXPECT_TRUE(tr.refused_latch);
  const CycleResult r = c.cycle(tr, t + 0.25);
  EXPECT_TRUE(r.publish);
  EXPECT_FALSE(r.command.valid);
  EXPECT_TRUE(r.mode.changed);
  EXPECT_EQ(r.mode.to, ServoMode::kHandedBack);
  EXPECT_TRUE(c.controller().handBackLatched());
  EXPECT_EQ(c.handBackReason(), HandBackReason::kRefusedEstimates);
  EXPECT_EQ(c.counters().refused_hand_backs, 1u);
  // Good estimates again do not take the vehicle back: latched until ~enable.
  for (int i = 1; i <= 10; ++i) {
    t += 0.01;
    c.onAltitude(altitude(t));
    const CycleResult g = c.cycle(c.onHorizontal(horizontal(t, ++n), t + 0.02), t + 0.02);
    EXPECT_FALSE(g.command.valid);
  }
  EXPECT_EQ(c.mode(), ServoMode::kHandedBack);
  // An estimate from the future (a clock step) is stale too.
  EXPECT_FALSE(c.onHorizontal(horizontal(t + 1.0, ++n), t).run);
  EXPECT_EQ(c.counters().estimates_refused_stale, 6u);
}

TEST(ControlSafety, AnEstimateOlderThanTheWatchdogsCycleIsHeldNotRun) {
  ServoCycle c;
  std::uint64_t n = 0;
  double t = servoUntil(&c, 1.0, &n);
  // The horizontal estimates pause: the watchdog cycles on a newer altitude stamp.
  c.onAltitude(altitude(t + 0.09));
  const CycleTrigger w = c.watchdog(t + 0.1);
  ASSERT_TRUE(w.run);
  c.cycle(w, t + 0.1);
  ASSERT_DOUBLE_EQ(c.lastCycleStamp(), t + 0.09);
  // An estimate stamped before that cycle (but after the previous estimate) arrives.
  const CycleResult r = c.cycle(c.onHorizontal(horizontal(t + 0.05, ++n), t + 0.1), t + 0.1);
  EXPECT_TRUE(r.held);
  EXPECT_FALSE(r.publish);  // no invalid command: nothing at all, the last one holds
  EXPECT_EQ(c.counters().cycles_held, 1u);
  EXPECT_DOUBLE_EQ(c.lastCycleStamp(), t + 0.09);
}

TEST(ControlSafety, AnEnableThatNeverSeesThePoleExpires) {
  ServoCycle c;  // enable_timeout_s 5
  c.enable(true, 100.0);
  // Estimates flow but the EKF fuses no lines (the update count stays): no fix.
  double t = 100.0;
  CycleResult r;
  bool expired = false;
  double expired_at = -1.0;
  for (int i = 1; i <= 600 && !expired; ++i) {
    t = 100.0 + 0.01 * i;
    c.onAltitude(altitude(t));
    r = c.cycle(c.onHorizontal(horizontal(t, 3), t + 0.02), t + 0.02);
    EXPECT_FALSE(r.command.valid);
    if (r.expired) {
      expired = true;
      expired_at = t + 0.02;
    }
  }
  ASSERT_TRUE(expired);
  EXPECT_NEAR(expired_at, 105.0, 0.011);
  EXPECT_TRUE(r.publish);  // the one release
  EXPECT_TRUE(r.mode.changed);
  EXPECT_EQ(r.mode.to, ServoMode::kIdle);
  EXPECT_FALSE(c.enabled());
  EXPECT_EQ(c.handBackReason(), HandBackReason::kEnableExpired);
  EXPECT_EQ(c.counters().enable_expiries, 1u);
  // A fix now does not take control: the operator enables again.
  r = c.cycle(c.onHorizontal(horizontal(t + 0.01, 4), t + 0.03), t + 0.03);
  EXPECT_FALSE(r.publish);
  EXPECT_EQ(c.mode(), ServoMode::kIdle);
}

TEST(ControlSafety, TheEnableExpiresOnTheWatchdogWhenNoEstimateArrivesAtAll) {
  ServoCycle c;
  c.enable(true, 10.0);
  EXPECT_FALSE(c.watchdog(14.9).run);
  const CycleTrigger w = c.watchdog(15.0);
  ASSERT_TRUE(w.run);
  EXPECT_TRUE(w.expire);
  const CycleResult r = c.cycle(w, 15.0);
  EXPECT_TRUE(r.expired);
  EXPECT_FALSE(r.command.valid);
  EXPECT_FALSE(c.enabled());
  EXPECT_FALSE(c.watchdog(16.0).run);
}

TEST(ControlSafety, AFixBeforeTheTimeoutKeepsTheEnable) {
  ServoCycle c;
  c.enable(true, 0.0);
  c.onAltitude(altitude(4.89));
  c.cycle(c.onHorizontal(horizontal(4.89, 1), 4.9), 4.9);
  c.onAltitude(altitude(4.9));
  CycleResult r = c.cycle(c.onHorizontal(horizontal(4.9, 2), 4.91), 4.91);  // the first fix
  EXPECT_EQ(r.mode.to, ServoMode::kServoing);
  c.onAltitude(altitude(6.0));
  r = c.cycle(c.onHorizontal(horizontal(6.0, 3), 6.01), 6.01);
  EXPECT_FALSE(r.expired);
  EXPECT_TRUE(r.command.valid);
  EXPECT_EQ(c.counters().enable_expiries, 0u);
}

TEST(KeepOutMonitor, TheEdgesGiveTheRangeWhateverTheAttitude) {
  const geo::CameraIntrinsics cam;
  for (double d : {0.5, 0.8, 1.2, 2.0, 3.0}) {
    for (const auto& att : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.15, 0, 0),
                            Eigen::Vector3d(0, -0.15, 0), Eigen::Vector3d(0.1, 0.1, 0.2)}) {
      const double x = -d * std::cos(0.3), y = -d * std::sin(0.3);
      const double yaw = 0.3 + att.z();  // facing the pole, or 0.2 rad off
      const auto l = edges(x, y, att.x(), att.y(), yaw);
      const double r = KeepOutMonitor::rangeFromEdges(cam, 0.15, l[0], l[1]);
      EXPECT_NEAR(r, d, 1e-6 * d) << "d " << d << " attitude " << att.transpose();
    }
  }
  // A wrong diameter scales the range exactly: 0.10 m configured, 0.15 m pole, 0.8 m away
  // reads 0.533 m (so a thinner configured pole reads closer; a thicker one reads farther).
  const auto l = edges(-0.8, 0.0);
  EXPECT_NEAR(KeepOutMonitor::rangeFromEdges(cam, 0.10, l[0], l[1]), 0.8 * 0.10 / 0.15, 1e-6);
  // No range from one line twice, a non-finite line or a non-positive diameter.
  EXPECT_TRUE(std::isnan(KeepOutMonitor::rangeFromEdges(cam, 0.15, l[0], l[0])));
  geo::ImageLine bad = l[1];
  bad.beta = std::nan("");
  EXPECT_TRUE(std::isnan(KeepOutMonitor::rangeFromEdges(cam, 0.15, l[0], bad)));
  EXPECT_TRUE(std::isnan(KeepOutMonitor::rangeFromEdges(cam, 0.0, l[0], l[1])));
  KeepOutMonitor m;
  EXPECT_FALSE(m.onEdges(1.0, {l[0], bad}));
  EXPECT_EQ(m.counters().edges_refused, 1u);
}

TEST(KeepOutMonitor, ClosingSpeedIsFittedOverTheWindow) {
  KeepOutMonitor m;  // window 0.2 s, limit 0.4 m/s inside 0.45 + 0.4 m
  for (int i = 0; i <= 30; ++i) {
    const double t = 0.01 * i;
    m.onEdges(t, edges(-0.95 + 0.3 * t, 0.0));  // 0.3 m/s towards the pole
  }
  EXPECT_NEAR(m.closingSpeed(), 0.3, 0.01);
  EXPECT_EQ(m.check(0.3, 0.95 - 0.09), KeepOutBreach::kNone);
  for (int i = 31; i <= 60; ++i) {
    const double t = 0.01 * i;
    m.onEdges(t, edges(-0.86 + 0.6 * (t - 0.3), 0.0));  // now 0.6 m/s, at 0.68 m
  }
  EXPECT_NEAR(m.closingSpeed(), 0.6, 0.01);
  EXPECT_EQ(m.check(0.6, 0.86 - 0.18), KeepOutBreach::kClosingSpeed);
  // Lost: no range, no speed; the filter's range is still checked.
  m.onLost(0.61);
  EXPECT_TRUE(std::isnan(m.edgesRange()));
  EXPECT_EQ(m.check(0.62, 0.44), KeepOutBreach::kFilterRange);
  EXPECT_EQ(m.counters().closing_speed, 1u);
  EXPECT_EQ(m.counters().filter_range, 1u);
  // The same 0.6 m/s at 1.2-1.0 m, outside the guard: not a breach.
  KeepOutMonitor far;
  for (int i = 0; i <= 30; ++i) far.onEdges(0.01 * i, edges(-1.2 + 0.6 * 0.01 * i, 0.0));
  EXPECT_NEAR(far.closingSpeed(), 0.6, 0.01);
  EXPECT_EQ(far.check(0.3, 1.02), KeepOutBreach::kNone);
}

TEST(KeepOutMonitor, ADisagreementCountsOnlyWhenItPersists) {
  KeepOutMonitor m;  // 0.15 m + 15%, for 0.1 s
  double t = 0.0;
  // The filter says 1.2 m; the edges say 0.8 m (0.4 m apart, limit 0.33 m).
  for (int i = 0; i < 10; ++i, t += 0.01) {
    m.onEdges(t, edges(-0.8, 0.0));
    EXPECT_EQ(m.check(t, 1.2), KeepOutBreach::kNone) << i;
  }
  m.onEdges(t, edges(-0.8, 0.0));
  EXPECT_EQ(m.check(t, 1.2), KeepOutBreach::kDisagreement);
  EXPECT_NEAR(m.lastDisagreement(), -0.4, 1e-6);
  // One frame in five apart (an edge captured for a frame): never a fault, no closing speed.
  KeepOutMonitor n;
  for (int i = 0; i < 30; ++i) {
    const double s = 0.01 * i;
    n.onEdges(s, edges(i % 5 == 0 ? -0.8 : -1.2, 0.0));
    EXPECT_EQ(n.check(s, 1.2), KeepOutBreach::kNone) << i;
  }
  // Edges older than lines_timeout_s are not compared.
  KeepOutMonitor o;
  o.onEdges(0.0, edges(-0.8, 0.0));
  for (int i = 0; i < 30; ++i) EXPECT_EQ(o.check(0.2 + 0.01 * i, 1.2), KeepOutBreach::kNone);
}

TEST(ControlSafety, AnEdgeJumpingTowardsThePoleTripsTheClosingSpeedWithinPointTwoSeconds) {
  ServoCycle c;
  std::uint64_t n = 0;
  double t = servoUntil(&c, 1.0, &n);
  const double onset = t + 0.01;
  double tripped = -1.0;
  for (int i = 1; i <= 30 && tripped < 0; ++i) {
    t += 0.01;
    c.onAltitude(altitude(t));
    c.onEdges(t, true, edges(-0.75, 0.0));  // the edges now say 0.75 m, the filter 1.2 m
    const CycleResult r = c.cycle(c.onHorizontal(horizontal(t, ++n), t + 0.02), t + 0.02);
    if (r.breach != KeepOutBreach::kNone) {
      tripped = t;
      EXPECT_EQ(r.breach, KeepOutBreach::kClosingSpeed);
      EXPECT_FALSE(r.command.valid);
    }
  }
  ASSERT_GE(tripped, 0.0);
  EXPECT_LE(tripped - onset, 0.2);
  EXPECT_GE(tripped - onset, 0.03);  // not on the first frame: the median needs a few
}

TEST(ControlSafety, AKeepOutBreachHandsBackAtTheCycleAndLatches) {
  // The tracker's edge captured by clutter: the edges read 0.4 m while the filter says 1.2 m.
  for (const bool edges_close : {true, false}) {
    ServoCycle c;
    std::uint64_t n = 0;
    double t = servoUntil(&c, 1.0, &n);
    t += 0.01;
    c.onAltitude(altitude(t));
    c.onEdges(t, true, edges(edges_close ? -0.4 : -1.2, 0.0));
    const double x = edges_close ? -1.2 : -0.44;  // or the filter inside 0.45 m
    const CycleResult r = c.cycle(c.onHorizontal(horizontal(t, ++n, x), t + 0.02), t + 0.02);
    EXPECT_EQ(r.breach, edges_close ? KeepOutBreach::kEdgesRange : KeepOutBreach::kFilterRange);
    EXPECT_FALSE(r.command.valid);
    EXPECT_TRUE(r.publish);
    EXPECT_EQ(r.mode.to, ServoMode::kHandedBack);
    EXPECT_TRUE(c.controller().handBackLatched());
    EXPECT_EQ(c.handBackReason(), HandBackReason::kKeepOut);
    EXPECT_EQ(c.counters().keep_out_hand_backs, 1u);
  }
}

TEST(ControlSafety, ADisagreementHandsBackWithinPointTwoSeconds) {
  ServoCycle c;
  std::uint64_t n = 0;
  double t = servoUntil(&c, 1.0, &n);
  const double onset = t + 0.01;
  double handed_back = -1.0;
  for (int i = 1; i <= 30 && handed_back < 0; ++i) {
    t += 0.01;
    c.onAltitude(altitude(t));
    c.onEdges(t, true, edges(-1.2, 0.0));
    // The filter's range off by 0.4 m (limit 0.15 m + 15% of 0.8 m) while the edges hold.
    const CycleResult r = c.cycle(c.onHorizontal(horizontal(t, ++n, -0.8), t + 0.02), t + 0.02);
    if (r.breach == KeepOutBreach::kDisagreement) handed_back = t;
    if (handed_back < 0) {
      EXPECT_TRUE(r.command.valid) << i;
    }
  }
  ASSERT_GE(handed_back, 0.0);
  EXPECT_LE(handed_back - onset, 0.2);
  EXPECT_GE(handed_back - onset, 0.1 - 1e-9);  // persisted disagreement_persist_s first
  EXPECT_EQ(c.lastBreach(), KeepOutBreach::kDisagreement);
}

TEST(ControlSafety, HoldLevelBrakesTheCoastedVelocityThenLevels) {
  ServoParams p;                  // hold after 0.1 s, brake for 1.5 s, velocity_kp 4
  p.lost_handback_after_s = 3.0;  // room to see the levelling after the braking
  PoleServoController ctl(p);
  ctl.enable(true);
  ServoInput in;
  in.altitude_valid = true;
  in.height_m = 0.6;
  in.position_m << -1.0, 0.0;
  in.velocity_mps << 0.1, 0.0;  // drifting towards the pole at 0.1 m/s
  in.horizontal_valid = true;
  in.stamp_s = 0.0;
  ctl.update(in);
  in.horizontal_valid = false;  // vision lost from here; the EKF coasts on the IMU
  ServoCommand cmd;
  for (int i = 1; i <= 20; ++i) {
    in.stamp_s = 0.01 * i;
    cmd = ctl.update(in);
  }
  ASSERT_EQ(cmd.mode, ServoMode::kHoldLevel);
  EXPECT_TRUE(ctl.braking());
  // a_x = -4 * 0.1 = -0.4 m/s^2 (away from the pole): pitch = -asin(a_x / g) = +0.0408 rad.
  EXPECT_NEAR(cmd.pitch_rad, std::asin(0.4 / 9.81), 1e-6);
  EXPECT_NEAR(cmd.roll_rad, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(cmd.velocity_setpoint_mps.norm(), 0.0);
  in.stamp_s = 1.61;  // lost 1.61 s: past 0.1 + 1.5 s of braking
  cmd = ctl.update(in);
  EXPECT_EQ(cmd.mode, ServoMode::kHoldLevel);
  EXPECT_FALSE(ctl.braking());
  EXPECT_DOUBLE_EQ(cmd.pitch_rad, 0.0);
  EXPECT_GE(ctl.brakingCycles(), 10u);
  // A stale estimate (NaN position: the EKF stopped) never brakes on its old velocity.
  PoleServoController stale(p);
  stale.enable(true);
  in.stamp_s = 0.0;
  in.horizontal_valid = true;
  stale.update(in);
  in.horizontal_valid = false;
  in.position_m.setConstant(std::nan(""));
  in.stamp_s = 0.2;
  cmd = stale.update(in);
  EXPECT_EQ(cmd.mode, ServoMode::kHoldLevel);
  EXPECT_FALSE(stale.braking());
  EXPECT_DOUBLE_EQ(cmd.pitch_rad, 0.0);
  // brake_on_loss_s 0: level at once, as before.
  p.brake_on_loss_s = 0.0;
  PoleServoController level(p);
  level.enable(true);
  in.position_m << -1.0, 0.0;
  in.stamp_s = 0.0;
  in.horizontal_valid = true;
  level.update(in);
  in.horizontal_valid = false;
  in.stamp_s = 0.2;
  EXPECT_DOUBLE_EQ(level.update(in).pitch_rad, 0.0);
}

TEST(ControlSafety, BlindNearTheKeepOutHandsBackAtOnce) {
  PoleServoController ctl;  // keep-out 0.45 m + 0.15 m margin
  ctl.enable(true);
  ServoInput in;
  in.altitude_valid = true;
  in.height_m = 0.6;
  in.position_m << -0.65, 0.0;
  in.horizontal_valid = true;
  in.stamp_s = 0.0;
  ASSERT_TRUE(ctl.update(in).valid);
  in.horizontal_valid = false;
  in.position_m << -0.62, 0.0;
  in.stamp_s = 0.2;
  EXPECT_EQ(ctl.update(in).mode, ServoMode::kHoldLevel);  // 0.62 m: outside 0.6 m
  in.position_m << -0.58, 0.0;                            // coasted inside it
  in.stamp_s = 0.3;
  const ServoCommand cmd = ctl.update(in);
  EXPECT_EQ(cmd.mode, ServoMode::kHandedBack);  // at 0.3 s, not after 3 s
  EXPECT_FALSE(cmd.valid);
  EXPECT_TRUE(ctl.handBackLatched());
  EXPECT_EQ(ctl.holdHandBacksNearKeepOut(), 1u);
}

TEST(ControlParams, TheStandOffMustClearThePoleAndTheAirframe) {
  ServoParams p;  // 0.6 m >= 0.075 + 0.2 + 0.3
  EXPECT_TRUE(validate(p).empty());
  EXPECT_TRUE(validateStandoff(p, 0.15).empty());
  // A 0.3 m airframe radius needs 0.675 m.
  p.envelope.airframe_radius_m = 0.3;
  std::vector<std::string> e = validateStandoff(p, 0.15);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("envelope/min_standoff_m = 0.6"), std::string::npos) << e[0];
  EXPECT_NE(e[0].find("= 0.675"), std::string::npos) << e[0];
  // A thick pole: the keep-out range must clear it too.
  p.envelope.airframe_radius_m = 0.2;
  e = validateStandoff(p, 0.6);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[1].find("keep_out/min_range_m"), std::string::npos) << e[1];
  EXPECT_EQ(validateStandoff(p, 0.0).size(), 1u);
  EXPECT_EQ(validateStandoff(p, std::nan("")).size(), 1u);
  // The keep-out range inside the stand-off by 0.1 m, beyond the airframe.
  p.keep_out.min_range_m = 0.55;
  e = validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("keep_out/min_range_m = 0.55"), std::string::npos) << e[0];
  p.keep_out.min_range_m = 0.15;
  e = validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("must exceed envelope/airframe_radius_m"), std::string::npos) << e[0];
}

TEST(ControlSafety, PreflightChecksRefuseTheEnableNamingTheCheck) {
  ServoCycle c;
  EnableResult r = c.enableChecked(true, 1.0);
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(r.refused.rfind("estimate_fresh:", 0), 0u) << r.refused;
  EXPECT_FALSE(c.enabled());
  // A horizontal estimate but no altitude.
  c.onHorizontal(horizontal(1.0, 1), 1.02);
  r = c.enableChecked(true, 1.03);
  EXPECT_NE(r.refused.find("no altitude estimate"), std::string::npos) << r.refused;
  c.onAltitude(altitude(1.0));
  // Fresh, but no tracked edges.
  r = c.enableChecked(true, 1.03);
  EXPECT_EQ(r.refused.rfind("tracking:", 0), 0u) << r.refused;
  // Edges that disagree with the filter.
  c.onEdges(1.0, true, edges(-0.8, 0.0));
  r = c.enableChecked(true, 1.03);
  EXPECT_EQ(r.refused.rfind("estimate_consistent:", 0), 0u) << r.refused;
  // Agreeing: enabled.
  c.onEdges(1.01, true, edges(-1.2, 0.0));
  c.onHorizontal(horizontal(1.01, 2), 1.03);
  r = c.enableChecked(true, 1.04);
  EXPECT_TRUE(r.refused.empty()) << r.refused;
  EXPECT_TRUE(r.applied);
  EXPECT_TRUE(c.enabled());
  EXPECT_EQ(c.counters().enables_refused, 4u);
  // Stale by the time of the call, or the range outside the envelope.
  ServoCycle d;
  d.onAltitude(altitude(1.0));
  d.onEdges(1.0, true, edges(-0.3, 0.0));
  d.onHorizontal(horizontal(1.0, 1, -0.3), 1.02);
  EXPECT_EQ(d.enableChecked(true, 1.03).refused.rfind("estimate_consistent: range 0.3", 0), 0u);
  EXPECT_EQ(d.enableChecked(true, 1.6).refused.rfind("estimate_fresh:", 0), 0u);
  // Disabling is never refused.
  EXPECT_TRUE(d.enableChecked(false, 1.6).applied);
  // Switched off: the plain enable.
  ServoCycleParams off;
  off.preflight_checks = false;
  ServoCycle e(off);
  EXPECT_TRUE(e.enableChecked(true, 1.0).applied);
}

namespace {
// The Cramer-Rao bound on the range's scale s = configured / true pole diameter from what the
// stack has in flight, per horizontal axis: the edges' range y = s x (relative noise
// range_sigma_rel, 0.2 px per edge at 270 px and 1.2 m: 0.84 %) and the FlightCtrl's
// accelerometer, a_m = a + g b + n (n: the EKF's 0.06 m/s^2/sqrt(Hz); b: its FlightCtrl attitude
// error, 0.017 rad stationary, 2 s correlation). A Kalman filter linearised on the true
// trajectory gives that bound; s starts with a 0.5 prior sigma. The trajectory: hover, an
// approach from range r0 to r1 at speed_mps (the velocity loop's first-order response at
// 4 /s), hover again.
double scaleSigmaAfterApproach(double r0, double r1, double speed_mps, double range_sigma_rel) {
  const double g = 9.81, dt = 0.01, qa = 0.06, sb = 0.017, tau = 2.0;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 1) = dt;
  F(1, 2) = -g * dt;
  const double phi = std::exp(-dt / tau);
  F(2, 2) = phi;
  const Eigen::Vector4d q(0.0, qa * qa * dt, sb * sb * (1.0 - phi * phi), 0.0);
  Eigen::Matrix4d P = Eigen::Vector4d(1.0, 0.01, sb * sb, 0.25).asDiagonal();
  auto observe = [&](double x) {
    P = F * P * F.transpose();
    P.diagonal() += q;
    const Eigen::RowVector4d H(1.0, 0.0, 0.0, x);
    const double r = range_sigma_rel * x;
    const double S = (H * P * H.transpose())(0, 0) + r * r;
    const Eigen::Vector4d K = P * H.transpose() / S;
    P = (Eigen::Matrix4d::Identity() - K * H) * P;
  };
  for (int k = 0; k < 500; ++k) observe(r0);
  double x = r0, v = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double e = r1 - x;
    v += 4.0 * (std::clamp(e, -speed_mps, speed_mps) - v) * dt;
    x += v * dt;
    observe(x);
    if (std::abs(e) < 1e-3 && std::abs(v) < 1e-3) break;
  }
  for (int k = 0; k < 1000; ++k) observe(x);
  return std::sqrt(P(3, 3));
}
}  // namespace

TEST(KeepOutMonitor, AWrongDiameterIsNotObservableFromTheDemosMotion) {
  // The campaign's wrong_diameter: configured 0.15 m, true 0.18 m (s = 0.833, a 17 % error).
  // The demo's approach from 2 m to the 1.2 m stand-off as the stack reads it is 2.4 -> 1.44 m
  // true, at the 0.1 m/s limit (0.12 m/s true).
  const double error = 1.0 - 0.15 / 0.18;
  const double demo = scaleSigmaAfterApproach(2.4, 1.44, 0.12, 0.0084);
  EXPECT_GT(demo, 0.25);         // 0.288: the error is 0.6 sigma
  EXPECT_LT(error / demo, 1.0);  // not detectable
  // Even exact edges do not help: the accelerometer's attitude error is the limit.
  EXPECT_GT(scaleSigmaAfterApproach(2.4, 1.44, 0.12, 0.002), 0.25);
  // Speed is what would make it observable: at 1 m/s (10 x the limit) the error is ~2 sigma,
  // still not a safe detection.
  const double fast = scaleSigmaAfterApproach(2.4, 1.44, 1.0, 0.0084);
  EXPECT_LT(fast, 0.1);
  EXPECT_LT(error / fast, 3.0);
}
