// A gain change (dynamic_reconfigure) takes effect at the next cycle WITHOUT A JUMP in
// the command. PoleServoController::setParams blends the new gains in over gain_transition_s;
// these tests hold the estimate still so that any change in the command is the gains' doing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pole_quad/control/pole_servo_controller.h"

using namespace pole_quad::control;

namespace {

constexpr double kDt = 0.01;  // 100 Hz, the camera rate

ServoParams noIntegrators() {
  ServoParams p;
  p.horizontal.position_ki = 0.0;  // a constant error then gives a constant command
  p.altitude.ki = 0.0;
  // The height reference on the set-point at once (no climb profile), so that the 10 cm
  // height error below is constant too.
  p.altitude.max_climb_rate_mps = 0.0;
  // ... and the horizontal reference on the set-point at once (no moving reference), so that
  // the 5 cm position error is constant.
  p.horizontal.reference_speed_ratio = 0.0;
  return p;
}

// 5 cm short of x = -1.2 m, 10 cm below 0.6 m, climbing at 2 cm/s.
ServoInput still(double t) {
  ServoInput in;
  in.stamp_s = t;
  in.horizontal_valid = true;
  in.position_m << -1.15, 0.0;
  in.altitude_valid = true;
  in.height_m = 0.5;
  in.climb_rate_mps = 0.02;
  return in;
}

struct Flight {
  std::vector<ServoCommand> cmds;
  double t = 100.0;
  void cycles(PoleServoController& c, int n) {
    for (int i = 0; i < n; ++i, t += kDt) cmds.push_back(c.update(still(t)));
  }
};

PoleServoController enabled(const ServoParams& p) {
  PoleServoController c(p);
  Setpoint sp;
  sp.x_m = -1.2;
  sp.height_m = 0.6;
  c.setSetpoint(sp);
  c.enable(true);
  return c;
}

ServoParams retuned(ServoParams p) {
  p.horizontal.position_kp = 0.5;  // 1.0 -> 0.5: the onboard_reconfigure change
  p.horizontal.velocity_kp = 3.0;  // 4.0 -> 3.0
  p.altitude.kp = 0.2;             // 0.12 -> 0.2
  p.altitude.kd = 0.05;            // 0.10 -> 0.05
  return p;
}

double maxStep(const std::vector<ServoCommand>& c, size_t from, double ServoCommand::*field) {
  double m = 0.0;
  for (size_t i = from + 1; i < c.size(); ++i)
    m = std::max(m, std::fabs(c[i].*field - c[i - 1].*field));
  return m;
}

}  // namespace

TEST(ControlBumpless, WithoutTransitionTheGainChangeIsAStep) {
  // The reference: gain_transition_s 0 applies the new gains in full at the next cycle, which
  // is the jump forbidden by default (pitch halves from 0.0204 to ~0.0077 rad at once).
  ServoParams p = noIntegrators();
  p.gain_transition_s = 0.0;
  PoleServoController c = enabled(p);
  Flight r;
  r.cycles(c, 50);
  const double before = r.cmds.back().pitch_rad;
  c.setParams(retuned(p));
  r.cycles(c, 1);
  EXPECT_NEAR(before, -std::asin(4.0 * 1.0 * -0.05 / 9.81), 1e-9);
  EXPECT_NEAR(r.cmds.back().pitch_rad, -std::asin(3.0 * 0.5 * -0.05 / 9.81), 1e-9);
  EXPECT_DOUBLE_EQ(c.gainTransitionProgress(), 1.0);
}

TEST(ControlBumpless, GainChangeIsBlendedInWithoutAJumpAndThenFullyInForce) {
  const ServoParams p = noIntegrators();  // gain_transition_s 0.5 s: 50 cycles
  PoleServoController c = enabled(p);
  ServoParams p0 = p;
  p0.gain_transition_s = 0.0;
  PoleServoController reference = enabled(retuned(p0));  // the new gains from the start
  Flight r, ref;
  r.cycles(c, 50);
  ref.cycles(reference, 50);
  const size_t change = r.cmds.size() - 1;
  // Steady before the change: constant error, no integrators.
  EXPECT_LT(maxStep(r.cmds, 5, &ServoCommand::pitch_rad), 1e-12);
  const double pitch_old = r.cmds.back().pitch_rad, thrust_old = r.cmds.back().thrust;
  const double pitch_new = ref.cmds.back().pitch_rad, thrust_new = ref.cmds.back().thrust;
  ASSERT_GT(std::fabs(pitch_old - pitch_new), 0.01);     // the jump there would be: 0.0127 rad
  ASSERT_GT(std::fabs(thrust_old - thrust_new), 0.005);  // 0.009

  c.setParams(retuned(p));
  EXPECT_DOUBLE_EQ(c.gainTransitionProgress(), 0.0);
  r.cycles(c, 49);
  EXPECT_LT(c.gainTransitionProgress(), 1.0);
  r.cycles(c, 1);  // 50 cycles = 0.5 s after the change
  EXPECT_DOUBLE_EQ(c.gainTransitionProgress(), 1.0);
  r.cycles(c, 20);

  // Takes effect at the next cycle...
  EXPECT_LT(r.cmds[change + 1].pitch_rad, pitch_old - 1e-5);
  // ... without a jump: each cycle moves by about 1/50 of the old-to-new difference (the
  // product velocity_kp x position_kp of two linear blends is steepest at the start: x1.2).
  const double pitch_step = maxStep(r.cmds, change, &ServoCommand::pitch_rad);
  const double thrust_step = maxStep(r.cmds, change, &ServoCommand::thrust);
  EXPECT_LE(pitch_step, 1.25 * std::fabs(pitch_old - pitch_new) * kDt / 0.5);
  EXPECT_LE(thrust_step, 1.25 * std::fabs(thrust_old - thrust_new) * kDt / 0.5);
  EXPECT_LT(pitch_step, 0.03 * std::fabs(pitch_old - pitch_new));
  // Monotonic from the old command to the new one.
  for (size_t i = change + 1; i < r.cmds.size(); ++i) {
    EXPECT_LE(r.cmds[i].pitch_rad, r.cmds[i - 1].pitch_rad + 1e-15) << "cycle " << i - change;
    EXPECT_TRUE(r.cmds[i].valid);
  }
  // After the transition, exactly the new gains.
  for (size_t i = change + 50; i < r.cmds.size(); ++i) {
    EXPECT_NEAR(r.cmds[i].pitch_rad, pitch_new, 1e-12) << "cycle " << i - change;
    EXPECT_NEAR(r.cmds[i].thrust, thrust_new, 1e-12) << "cycle " << i - change;
  }
  EXPECT_DOUBLE_EQ(c.gainsInForce().position_kp, 0.5);
  EXPECT_DOUBLE_EQ(c.gainsInForce().altitude_kd, 0.05);
}

TEST(ControlBumpless, WithIntegratorsTheChangeIsNoBiggerThanTheRamp) {
  // Default integrators: the command drifts anyway; across the change no cycle moves more
  // than that drift plus the ramp's share.
  ServoParams p;                             // position_ki 0.05, altitude ki 0.03
  p.horizontal.reference_speed_ratio = 0.0;  // the integrators' drift only, no moving reference
  PoleServoController c = enabled(p);
  ServoParams p0 = p;
  p0.gain_transition_s = 0.0;
  PoleServoController jump = enabled(p0);
  Flight r, j;
  r.cycles(c, 100);
  j.cycles(jump, 100);
  const double drift = maxStep(r.cmds, 5, &ServoCommand::pitch_rad);
  c.setParams(retuned(p));
  jump.setParams(retuned(p0));
  const size_t change = r.cmds.size() - 1;
  r.cycles(c, 80);
  j.cycles(jump, 1);
  const double step_jump = std::fabs(j.cmds.back().pitch_rad - j.cmds[j.cmds.size() - 2].pitch_rad);
  EXPECT_GT(step_jump, 0.01);
  EXPECT_LE(maxStep(r.cmds, change, &ServoCommand::pitch_rad),
            drift + 1.25 * step_jump * kDt / 0.5);
}

TEST(ControlBumpless, ChangeDuringATransitionStartsFromWhereItIs) {
  const ServoParams p = noIntegrators();
  PoleServoController c = enabled(p);
  Flight r;
  r.cycles(c, 30);
  ServoParams half = p;
  half.horizontal.position_kp = 0.5;
  c.setParams(half);
  r.cycles(c, 20);  // 40% of the way to 0.5
  EXPECT_NEAR(c.gainsInForce().position_kp, 0.8, 1e-9);
  ServoParams twice = p;
  twice.horizontal.position_kp = 2.0;
  c.setParams(twice);
  const size_t change = r.cmds.size() - 1;
  r.cycles(c, 60);
  // 0.8 -> 2.0 over 50 cycles: the biggest step is 1/50 of that difference.
  const double p08 = -std::asin(4.0 * 0.8 * -0.05 / 9.81),
               p2 = -std::asin(4.0 * 2.0 * -0.05 / 9.81);
  EXPECT_LE(maxStep(r.cmds, change, &ServoCommand::pitch_rad), 1.05 * std::fabs(p2 - p08) / 50.0);
  EXPECT_NEAR(r.cmds.back().pitch_rad, p2, 1e-12);
}

TEST(ControlBumpless, IdleOrReEnabledTheNewGainsApplyAtOnce) {
  // No command flows while idle: nothing to keep continuous.
  const ServoParams p = noIntegrators();
  PoleServoController c(p);
  c.setParams(retuned(p));
  EXPECT_DOUBLE_EQ(c.gainTransitionProgress(), 1.0);
  EXPECT_DOUBLE_EQ(c.gainsInForce().position_kp, 0.5);
  // A transition pending at disable is finished by the next enable (a fresh start).
  PoleServoController d = enabled(p);
  Flight r;
  r.cycles(d, 10);
  d.setParams(retuned(p));
  r.cycles(d, 5);
  d.enable(false);
  d.enable(true);
  EXPECT_DOUBLE_EQ(d.gainTransitionProgress(), 1.0);
  EXPECT_DOUBLE_EQ(d.gainsInForce().velocity_kp, 3.0);
}

TEST(ControlBumpless, BadTransitionTimesAreRefusedByValidateAndNeverGiveNaN) {
  // validate(): a negative, non-finite or absurd gain_transition_s is named.
  for (double bad : {-0.1, 11.0, std::numeric_limits<double>::quiet_NaN()}) {
    ServoParams p;
    p.gain_transition_s = bad;
    const std::vector<std::string> e = validate(p);
    ASSERT_EQ(e.size(), 1u) << bad;
    EXPECT_NE(e[0].find("gain_transition_s"), std::string::npos) << e[0];
  }
  // Handed to setParams anyway (no validation): no transition, the new gains apply at once;
  // commands stay finite.
  for (double bad :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    ServoParams p = noIntegrators();
    PoleServoController c = enabled(p);
    Flight r;
    r.cycles(c, 5);
    ServoParams q = retuned(p);
    q.gain_transition_s = bad;
    c.setParams(q);
    r.cycles(c, 5);
    for (const ServoCommand& cmd : r.cmds) {
      EXPECT_TRUE(std::isfinite(cmd.pitch_rad) && std::isfinite(cmd.thrust)) << bad;
    }
    EXPECT_DOUBLE_EQ(c.gainsInForce().position_kp, 0.5) << bad;
  }
}
