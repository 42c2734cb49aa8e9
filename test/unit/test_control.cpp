// Controllers of section V: the PI element's discipline (dt, limits, anti-windup, NaN),
// the battery hover model, and the pole servo's envelope and lost-vision policy.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/control/hover_thrust_model.h"
#include "pole_quad/control/pi_controller.h"
#include "pole_quad/control/pole_servo_controller.h"

using namespace pole_quad::control;

namespace {
PiGains piGains(double kp, double ki, double output_limit = PiGains().output_limit) {
  PiGains g;
  g.kp = kp;
  g.ki = ki;
  g.output_limit = output_limit;
  return g;
}
}  // namespace

TEST(PiController, IntegratesWithDtAndClampsItsOutput) {
  PiController pi(piGains(2.0, 1.0, 5.0));
  EXPECT_DOUBLE_EQ(pi.update(1.0, 0.0, 0.1), 2.0 + 0.1);
  // The same error over a step twice as long integrates twice as much.
  EXPECT_DOUBLE_EQ(pi.update(1.0, 0.0, 0.2), 2.0 + 0.3);
  EXPECT_DOUBLE_EQ(pi.update(100.0, 0.0, 0.01), 5.0);  // output limit
}

TEST(PiController, DoesNotWindUpBehindTheLimit) {
  const PiGains g = piGains(1.0, 1.0, 1.0);
  PiController pi(g);
  for (int i = 0; i < 1000; ++i) pi.update(10.0, 0.0, 0.01);  // 10 s saturated
  EXPECT_LT(pi.integralTerm(), 1.0);
  // When the error reverses, the output leaves the limit at once.
  EXPECT_LT(pi.update(-0.5, 0.0, 0.01), 0.6);
  // And a large step that saturates leaves no opposite windup behind (the old
  // back-calculation bug): with the error gone the output returns to the integral's share.
  PiController step(g);
  for (int i = 0; i < 100; ++i) step.update(5.0, 0.0, 0.01);
  EXPECT_GE(step.integralTerm(), 0.0);
}

TEST(PiController, NonFiniteInputKeepsStateAndLastOutput) {
  PiController pi(piGains(1.0, 1.0));
  const double out = pi.update(0.5, 0.0, 0.1);
  const double integral = pi.integralTerm();
  EXPECT_DOUBLE_EQ(pi.update(NAN, 0.0, 0.1), out);       // a NaN estimate
  EXPECT_DOUBLE_EQ(pi.update(0.5, 0.0, -0.1), out);      // time going backwards
  EXPECT_DOUBLE_EQ(pi.update(0.5, INFINITY, 0.1), out);  // an absurd rate
  EXPECT_DOUBLE_EQ(pi.integralTerm(), integral);
}

TEST(PiController, ResetIsBumpless) {
  PiController pi(piGains(3.0, 0.5));
  pi.reset(0.42);
  EXPECT_NEAR(pi.update(0.0, 0.0, 0.01), 0.42, 1e-12);
}

TEST(HoverThrust, DefaultModelMatchesThePlantAndAFitRecoversIt) {
  const HoverThrustParams p;
  // The simulator's plant hovers at 0.5 at 11.1 V and thrust goes with V^2.
  EXPECT_NEAR(hoverThrust(p, 11.1), 0.5, 1e-4);
  EXPECT_NEAR(hoverThrust(p, 12.6), 0.5 * std::pow(11.1 / 12.6, 2), 1e-4);
  EXPECT_NEAR(hoverThrust(p, 9.0), hoverThrust(p, p.min_voltage_v), 1e-12);  // clamped
  EXPECT_NEAR(hoverThrust(p, NAN), hoverThrust(p, p.min_voltage_v), 1e-12);  // lost reading
  std::vector<double> v, u;
  for (double x = 10.4; x <= 12.6; x += 0.1) {
    v.push_back(x);
    u.push_back(0.5 * std::pow(11.1 / x, 2));
  }
  HoverThrustParams fitted;
  ASSERT_TRUE(fitHoverThrust(v, u, &fitted));
  EXPECT_NEAR(hoverThrust(fitted, 11.7), hoverThrust(p, 11.7), 1e-4);
  EXPECT_FALSE(fitHoverThrust({11, 11, 11, 11}, {0.5, 0.5, 0.5, 0.5}, &fitted));  // one voltage
}

namespace {

ServoInput hovering(double t, double x = -1.2, double y = 0.0, double h = 0.6) {
  ServoInput in;
  in.stamp_s = t;
  in.horizontal_valid = true;
  in.position_m = Eigen::Vector2d(x, y);
  in.altitude_valid = true;
  in.height_m = h;
  in.battery_voltage_v = 11.1;
  return in;
}

}  // namespace

TEST(PoleServo, SetpointsOutsideTheEnvelopeAreClippedAndCounted) {
  PoleServoController servo;
  // 0.3 m from the pole axis: pulled back to the 0.6 m stand-off on the same bearing.
  EXPECT_TRUE(servo.setSetpoint({-0.3, 0.0, 0.6}));
  EXPECT_NEAR(servo.setpoint().x_m, -0.6, 1e-12);
  EXPECT_TRUE(servo.setSetpoint({-1.2, 0.0, 5.0}));  // above the sonar's 2 m ceiling
  EXPECT_NEAR(servo.setpoint().height_m, 1.8, 1e-12);
  EXPECT_TRUE(servo.setSetpoint({NAN, 0.0, 0.6}));  // refused: previous set-point kept
  EXPECT_NEAR(servo.setpoint().x_m, -1.2, 1e-12);
  EXPECT_FALSE(servo.setSetpoint({-1.2, 0.3, 0.8}));
  EXPECT_EQ(servo.clippedSetpoints(), 3u);
}

TEST(PoleServo, IdleUntilEnabledThenBumplessAtHoverThrust) {
  PoleServoController servo;
  EXPECT_FALSE(servo.update(hovering(0.0)).valid);
  EXPECT_EQ(servo.mode(), ServoMode::kIdle);
  servo.enable(true);
  const ServoCommand first = servo.update(hovering(0.0));
  EXPECT_TRUE(first.valid);
  EXPECT_NEAR(first.thrust, 0.5, 1e-3);  // hover at 11.1 V, no error
  EXPECT_NEAR(first.pitch_rad, 0.0, 1e-12);
}

TEST(PoleServo, HeightReferenceFollowsATrapezoidToANewSetpoint) {
  // max_climb_rate_mps 0.2, max_climb_accel_mps2 0.3: a 0.4 m step is a profile of 0.67 s
  // accelerating, 1.33 s at 0.2 m/s, 0.67 s braking (2.67 s); thrust fed forward while the
  // reference accelerates, and the reference never passes the set-point.
  PoleServoController servo;
  servo.enable(true);
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.update(hovering(0.0, -1.2, 0.0, 0.6));
  EXPECT_DOUBLE_EQ(servo.heightReference(), 0.6);
  servo.setSetpoint({-1.2, 0.0, 1.0});
  double max_step = 0.0, prev = servo.heightReference(), t = 0.0, first_thrust = 0.0;
  for (int i = 1; i <= 400; ++i) {
    t = 0.01 * i;
    // The vehicle on the reference (the feedforward and the rate term alone act).
    const ServoCommand c = servo.update(hovering(t, -1.2, 0.0, prev));
    if (i == 1) first_thrust = c.thrust;
    max_step = std::max(max_step, servo.heightReference() - prev);
    EXPECT_LE(servo.heightReference(), 1.0 + 1e-12) << t;
    prev = servo.heightReference();
    if (i == 100) {
      EXPECT_NEAR(prev, 0.6 + 0.5 * 0.3 * 0.667 * 0.667 + 0.2 * 0.333, 0.01);
    }
  }
  EXPECT_DOUBLE_EQ(servo.heightReference(), 1.0);
  EXPECT_NEAR(max_step, 0.002, 1e-9);  // 0.2 m/s x 10 ms
  // Hover 0.5 at 11.1 V; accelerating at 0.3 m/s^2 adds 0.5 x 0.3 / 9.81 = 0.0153.
  EXPECT_NEAR(first_thrust - 0.5, 0.0153, 0.002);
}

TEST(PoleServo, HeightSetpointChangedBehindAMovingReferenceBrakesAndReturns) {
  // Climbing at 0.2 m/s past 0.73 m, the set-point drops to 0.7 m: the reference may not stop
  // at once (at most 0.3 m/s^2), goes on a little, comes back and ends on 0.7 m, never jumping.
  PoleServoController servo;
  servo.enable(true);
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.update(hovering(0.0, -1.2, 0.0, 0.6));
  servo.setSetpoint({-1.2, 0.0, 1.0});
  double t = 0.0;
  for (int i = 1; i <= 100; ++i) servo.update(hovering(t = 0.01 * i, -1.2, 0.0, 0.7));
  servo.setSetpoint({-1.2, 0.0, 0.7});
  double prev = servo.heightReference(), peak = prev, max_step = 0.0;
  for (int i = 1; i <= 400; ++i) {
    servo.update(hovering(t += 0.01, -1.2, 0.0, 0.7));
    max_step = std::max(max_step, std::abs(servo.heightReference() - prev));
    peak = std::max(peak, servo.heightReference());
    prev = servo.heightReference();
  }
  EXPECT_GT(peak, 0.74);  // braking from 0.2 m/s at 0.3 m/s^2 takes 6.7 cm
  EXPECT_LT(peak, 0.81);
  EXPECT_LE(max_step, 0.002 + 1e-12);
  EXPECT_DOUBLE_EQ(servo.heightReference(), 0.7);
}

TEST(PoleServo, HeightSetpointStepsWithoutAProfileWhenTheRateIsZero) {
  ServoParams p;
  p.altitude.max_climb_rate_mps = 0.0;  // eq. 24 on the step itself
  PoleServoController servo(p);
  servo.enable(true);
  servo.update(hovering(0.0));
  servo.setSetpoint({-1.2, 0.0, 1.0});
  servo.update(hovering(0.01));
  EXPECT_DOUBLE_EQ(servo.heightReference(), 1.0);
}

TEST(PoleServo, CommandsTiltTowardsTheSetpoint) {
  PoleServoController servo;
  servo.enable(true);
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.update(hovering(0.0, -1.5, 0.1));
  const ServoCommand c = servo.update(hovering(0.01, -1.5, 0.1));
  // Behind the set-point in x: accelerate +x, which is a negative pitch (a_x = -g sin).
  EXPECT_LT(c.pitch_rad, -0.01);
  // Right of it in y: accelerate -y, a negative roll (a_y = g sin(roll)).
  EXPECT_LT(c.roll_rad, -0.01);
  EXPECT_LE(std::abs(c.pitch_rad), servo.params().horizontal.max_tilt_rad);
}

TEST(PoleServo, LostVisionHoldsLevelThenHandsBack) {
  PoleServoController servo;
  servo.enable(true);
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.update(hovering(0.0, -1.4));
  ServoInput lost = hovering(0.05, -1.4);
  lost.horizontal_valid = false;  // no fresh fix; the EKF's IMU prediction is still finite
  EXPECT_EQ(servo.update(lost).mode, ServoMode::kServoing);  // within the 0.1 s grace
  ServoInput nan = lost;
  nan.stamp_s = 0.06;
  nan.position_m = Eigen::Vector2d(NAN, NAN);  // a broken estimate: never acted on
  EXPECT_EQ(servo.update(nan).mode, ServoMode::kHoldLevel);
  lost.stamp_s = 0.2;
  lost.height_m = 0.5;  // sinking: the altitude loop still acts
  const ServoCommand hold = servo.update(lost);
  EXPECT_EQ(hold.mode, ServoMode::kHoldLevel);
  EXPECT_TRUE(hold.valid);
  EXPECT_DOUBLE_EQ(hold.roll_rad, 0.0);
  EXPECT_DOUBLE_EQ(hold.pitch_rad, 0.0);
  EXPECT_GT(hold.thrust, 0.5);
  lost.stamp_s = 3.2;
  const ServoCommand back = servo.update(lost);
  EXPECT_EQ(back.mode, ServoMode::kHandedBack);
  EXPECT_FALSE(back.valid);
  EXPECT_EQ(servo.handBacks(), 1u);
  // Vision returns: the pilot keeps the vehicle (latched) until the operator enables again.
  EXPECT_TRUE(servo.handBackLatched());
  for (double t = 3.3; t < 5.0; t += 0.01) {
    const ServoCommand c = servo.update(hovering(t));
    ASSERT_EQ(c.mode, ServoMode::kHandedBack) << t;
    ASSERT_FALSE(c.valid) << t;
  }
  servo.enable(true);  // already enabled: re-enabling takes the vehicle back
  EXPECT_FALSE(servo.handBackLatched());
  EXPECT_EQ(servo.update(hovering(5.0)).mode, ServoMode::kServoing);
  // Altitude lost: the controller cannot hold height, so the pilot takes over at once.
  ServoInput no_alt = hovering(5.1);
  no_alt.altitude_valid = false;
  EXPECT_EQ(servo.update(no_alt).mode, ServoMode::kHandedBack);
  EXPECT_EQ(servo.handBacks(), 2u);
  EXPECT_EQ(servo.update(hovering(5.2)).mode, ServoMode::kHandedBack) << "latched";
}

TEST(PoleServo, ResumeAfterHandBackTakesControlAgainAtTheNextFix) {
  ServoParams p;
  p.resume_after_hand_back = true;  // the behaviour before the latch, for who wants it
  PoleServoController servo(p);
  servo.enable(true);
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.update(hovering(0.0, -1.4));
  ServoInput lost = hovering(3.2, -1.4);
  lost.horizontal_valid = false;
  EXPECT_EQ(servo.update(lost).mode, ServoMode::kHandedBack);
  EXPECT_FALSE(servo.handBackLatched());
  EXPECT_EQ(servo.update(hovering(3.3)).mode, ServoMode::kServoing);
}

TEST(PoleServo, EnablingWithoutVisionArmsItAndDoesNotLatch) {
  // Enabled before the tracker has the pole: invalid commands (the pilot flies) until the
  // first fix, then servoing; this is not a hand-back, as nothing was commanded yet.
  PoleServoController servo;
  servo.enable(true);
  ServoInput blind = hovering(0.0);
  blind.horizontal_valid = false;
  for (double t = 0.0; t < 4.0; t += 0.01) {
    blind.stamp_s = t;
    EXPECT_FALSE(servo.update(blind).valid);
  }
  EXPECT_FALSE(servo.handBackLatched());
  EXPECT_EQ(servo.handBacks(), 0u);
  EXPECT_EQ(servo.update(hovering(4.0)).mode, ServoMode::kServoing);
}
