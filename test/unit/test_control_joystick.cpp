// control::JoystickMapping: the gamepad shared-autonomy mapping (dead-man, deadband, rate
// limits, dt integration, timeout freeze, enable/disable buttons, bad messages counted).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pole_quad/control/joystick_mapping.h"
#include "pole_quad/control/pole_servo_controller.h"

using namespace pole_quad::control;

namespace {

// An F710 / Xbox message: 8 axes, 11 buttons, LB (4) = dead-man.
struct Pad {
  std::vector<float> axes = std::vector<float>(8, 0.0f);
  std::vector<int> buttons = std::vector<int>(11, 0);
  Pad& deadman(bool on = true) {
    buttons[4] = on ? 1 : 0;
    return *this;
  }
  Pad& leftUp(float v) {
    axes[1] = v;
    return *this;
  }
  Pad& rightLeft(float v) {
    axes[3] = v;
    return *this;
  }
};

// Runs the mapping at 100 Hz with one Joy message per step for duration_s.
Setpoint run(JoystickMapping& m, Setpoint sp, const Pad& pad, double t0, double duration_s) {
  for (int i = 0; i <= static_cast<int>(std::lround(duration_s * 100)); ++i) {
    const double t = t0 + 0.01 * i;
    m.onJoy(pad.axes, pad.buttons, t);
    sp = m.step(sp, t);
  }
  return sp;
}

}  // namespace

TEST(JoystickMapping, DeadbandRescalesWithoutAJump) {
  EXPECT_EQ(JoystickMapping::shape(0.05, 0.1), 0.0);
  EXPECT_EQ(JoystickMapping::shape(-0.1, 0.1), 0.0);
  EXPECT_NEAR(JoystickMapping::shape(0.1001, 0.1), 0.0, 1e-3);  // continuous at the edge
  EXPECT_NEAR(JoystickMapping::shape(0.55, 0.1), 0.5, 1e-12);
  EXPECT_NEAR(JoystickMapping::shape(-1.0, 0.1), -1.0, 1e-12);
  EXPECT_NEAR(JoystickMapping::shape(3.0, 0.1), 1.0, 1e-12);  // beyond full travel: clamped
  EXPECT_EQ(JoystickMapping::shape(std::nan(""), 0.1), 0.0);
}

TEST(JoystickMapping, FullStickClimbsAtTheMaximumRateAfterTheSlew) {
  JoystickParams p;  // 0.2 m/s at full stick, 0.5 m/s^2 slew: full rate after 0.4 s
  JoystickMapping m(p);
  Setpoint sp;
  sp.height_m = 0.6;
  Pad pad;
  pad.deadman().leftUp(1.0f);
  const Setpoint out = run(m, sp, pad, 0.0, 2.0);
  // 2 s: 0.4 s ramp (0.04 m) + 1.6 s at 0.2 m/s (0.32 m) = 0.36 m, within one 10 ms step.
  EXPECT_NEAR(out.height_m - 0.6, 0.36, 0.003);
  EXPECT_NEAR(m.rateHeight(), 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(out.x_m, sp.x_m);  // the stand-off is untouched
  EXPECT_DOUBLE_EQ(out.y_m, sp.y_m);
}

TEST(JoystickMapping, IntegratesWithDtNotPerMessage) {
  JoystickParams p;
  p.max_rate_change_mps2 = 1e9;  // no slew: isolate the integration
  JoystickMapping a(p), b(p);
  Pad pad;
  pad.deadman().rightLeft(-1.0f);  // right stick to the right: +y of W
  Setpoint sa, sb;
  // a: 100 Hz for 1 s; b: 20 Hz steps with messages at 5 Hz for 1 s. Same motion.
  sa = run(a, sa, pad, 0.0, 1.0);
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.05 * i;
    if (i % 4 == 0) b.onJoy(pad.axes, pad.buttons, t);
    sb = b.step(sb, t);
  }
  EXPECT_NEAR(sa.y_m, 0.2, 1e-9);
  EXPECT_NEAR(sb.y_m, 0.2, 1e-9);
}

TEST(JoystickMapping, ReleasingTheDeadmanFreezesTheSetpointAtOnce) {
  JoystickMapping m;
  Pad pad;
  pad.deadman().leftUp(1.0f);
  Setpoint sp = run(m, Setpoint(), pad, 0.0, 1.0);
  const double h = sp.height_m;
  pad.deadman(false);  // stick still pushed
  sp = run(m, sp, pad, 1.01, 1.0);
  EXPECT_DOUBLE_EQ(sp.height_m, h);
  EXPECT_EQ(m.rateHeight(), 0.0);
  EXPECT_FALSE(m.active(2.0));
}

TEST(JoystickMapping, SilentStreamFreezesAfterTheTimeoutAndIsCounted) {
  JoystickParams p;  // timeout 0.5 s
  JoystickMapping m(p);
  Pad pad;
  pad.deadman().leftUp(1.0f);
  Setpoint sp = run(m, Setpoint(), pad, 0.0, 1.0);  // last message at t = 1.0
  const double h1 = sp.height_m;
  for (int i = 1; i <= 200; ++i) sp = m.step(sp, 1.0 + 0.01 * i);  // 2 s without messages
  // It moved for the 0.5 s of the timeout at 0.2 m/s, then froze.
  EXPECT_NEAR(sp.height_m - h1, 0.1, 0.003);
  EXPECT_EQ(m.counters().timeouts, 1u);
  EXPECT_FALSE(m.active(3.0));
}

TEST(JoystickMapping, ALongGapBetweenStepsIntegratesAtMostMaxDt) {
  JoystickParams p;
  p.max_rate_change_mps2 = 1e9;
  p.timeout_s = 10.0;
  JoystickMapping m(p);
  Pad pad;
  pad.deadman().leftUp(1.0f);
  Setpoint sp;
  m.onJoy(pad.axes, pad.buttons, 0.0);
  sp = m.step(sp, 0.0);
  const double h0 = sp.height_m;
  m.onJoy(pad.axes, pad.buttons, 5.0);
  sp = m.step(sp, 5.0);  // the controller stalled for 5 s
  EXPECT_NEAR(sp.height_m - h0, 0.2 * p.max_dt_s, 1e-12);
}

TEST(JoystickMapping, TheControllersEnvelopeBoundsWhatTheStickAsks) {
  // Stand-off axis on (left stick horizontal here), full towards the pole for 20 s.
  JoystickParams p;
  p.axis_standoff = 0;
  PoleServoController c;
  JoystickMapping m(p);
  Pad pad;
  pad.deadman();
  pad.axes[0] = 1.0f;
  pad.leftUp(1.0f);  // and climb
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.01 * i;
    m.onJoy(pad.axes, pad.buttons, t);
    c.setSetpoint(m.step(c.setpoint(), t));
  }
  const SafetyEnvelopeParams e;
  EXPECT_NEAR(std::hypot(c.setpoint().x_m, c.setpoint().y_m), e.min_standoff_m, 1e-9);
  EXPECT_LT(c.setpoint().x_m, 0.0);  // still on its own side of the pole
  EXPECT_NEAR(c.setpoint().height_m, e.max_height_m, 1e-9);
  // No windup behind the clip: pulling back moves away at once.
  pad.axes[0] = -1.0f;
  pad.leftUp(0.0f);
  for (int i = 0; i < 200; ++i) {
    const double t = 20.0 + 0.01 * i;
    m.onJoy(pad.axes, pad.buttons, t);
    c.setSetpoint(m.step(c.setpoint(), t));
  }
  // 2 s: 0.4 s slewing from +0.1 to -0.1 m/s (the towards half clipped at the envelope, the
  // away half 0.01 m), then 1.6 s at 0.1 m/s away: 0.17 m.
  EXPECT_NEAR(std::hypot(c.setpoint().x_m, c.setpoint().y_m), e.min_standoff_m + 0.17, 0.002);
}

TEST(JoystickMapping, EnableNeedsTheDeadmanAndDisableAlwaysWorks) {
  JoystickMapping m;
  Pad pad;
  pad.buttons[7] = 1;  // Start without LB
  EXPECT_EQ(m.onJoy(pad.axes, pad.buttons, 0.0).request, JoystickRequest::kNone);
  pad.buttons[7] = 0;
  m.onJoy(pad.axes, pad.buttons, 0.01);
  pad.deadman();
  pad.buttons[7] = 1;
  EXPECT_EQ(m.onJoy(pad.axes, pad.buttons, 0.02).request, JoystickRequest::kEnable);
  // Held: one request per press (rising edge), not one per message.
  EXPECT_EQ(m.onJoy(pad.axes, pad.buttons, 0.03).request, JoystickRequest::kNone);
  pad.deadman(false);
  pad.buttons[7] = 0;
  pad.buttons[6] = 1;  // Back
  EXPECT_EQ(m.onJoy(pad.axes, pad.buttons, 0.04).request, JoystickRequest::kDisable);
}

TEST(JoystickMapping, BadMessagesAreCountedAndIgnored) {
  JoystickMapping m;
  Pad pad;
  pad.deadman().leftUp(1.0f);
  m.onJoy(pad.axes, pad.buttons, 0.0);
  // Too few axes (a 2-axis pad for the F710 mapping), too few buttons, NaN axis, old stamp.
  EXPECT_EQ(m.onJoy({0.5f, 0.5f}, pad.buttons, 0.1).rejection, JoystickRejection::kTooFewAxes);
  EXPECT_EQ(m.onJoy(pad.axes, {1}, 0.1).rejection, JoystickRejection::kTooFewButtons);
  Pad nan = pad;
  nan.axes[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(m.onJoy(nan.axes, nan.buttons, 0.1).rejection, JoystickRejection::kNonFinite);
  EXPECT_EQ(m.onJoy(pad.axes, pad.buttons, -1.0).rejection, JoystickRejection::kOutOfOrder);
  const JoystickCounters& c = m.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.too_few_axes, 1u);
  EXPECT_EQ(c.too_few_buttons, 1u);
  EXPECT_EQ(c.non_finite, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  // Rejected messages do not keep the stream alive: frozen after the timeout of the good one.
  Setpoint sp;
  sp = m.step(sp, 0.0);
  for (int i = 0; i < 10; ++i) m.onJoy({0.5f}, pad.buttons, 0.6 + 0.01 * i);
  const Setpoint frozen = m.step(sp, 0.7);
  EXPECT_FALSE(m.active(0.7));
  EXPECT_DOUBLE_EQ(frozen.height_m, sp.height_m);
  EXPECT_FALSE(std::isnan(frozen.height_m));
}

TEST(JoystickMapping, NonFiniteOrBackwardsStepTimeLeavesTheSetpoint) {
  JoystickMapping m;
  Pad pad;
  pad.deadman().leftUp(1.0f);
  Setpoint sp = run(m, Setpoint(), pad, 0.0, 0.5);
  const Setpoint a = m.step(sp, std::nan(""));
  EXPECT_DOUBLE_EQ(a.height_m, sp.height_m);
  const Setpoint b = m.step(sp, 0.2);  // before the last step at 0.5
  EXPECT_DOUBLE_EQ(b.height_m, sp.height_m);
}
