// control::validate: the controller's and the joystick's configuration checked at start
//. Each bad value is named with its value; the shipped defaults pass.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pole_quad/control/control_params.h"

using namespace pole_quad::control;

namespace {

// The one message, which must name the parameter and show its value.
void expectOneError(const std::vector<std::string>& errors, const std::string& name,
                    const std::string& value) {
  ASSERT_EQ(errors.size(), 1u) << (errors.empty() ? "no error" : errors[0]);
  EXPECT_EQ(errors[0].rfind(name + " = " + value + " (", 0), 0u) << errors[0];
}

}  // namespace

TEST(ControlParamsValidation, DefaultsPass) {
  EXPECT_TRUE(validate(ServoParams()).empty());
  EXPECT_TRUE(validate(JoystickParams()).empty());
}

TEST(ControlParamsValidation, GainsOutsideTheReconfigureRangesAreNamed) {
  ServoParams p;
  p.horizontal.position_kp = -1.0;  // a negative gain drives away from the set-point
  expectOneError(validate(p), "position_kp", "-1");
  p = ServoParams();
  p.horizontal.velocity_kp = 25.0;  // above cfg/PoleController.cfg's 20
  expectOneError(validate(p), "velocity_kp", "25");
  p = ServoParams();
  p.altitude.kd = std::nan("");
  expectOneError(validate(p), "altitude_kd", "nan");
  p = ServoParams();
  p.horizontal.max_tilt_rad = 0.0;  // no authority at all
  expectOneError(validate(p), "max_tilt_rad", "0");
}

TEST(ControlParamsValidation, InconsistentPairsNameTheSecondValue) {
  ServoParams p;
  p.altitude.min_thrust = 0.6;
  p.altitude.max_thrust = 0.5;
  expectOneError(validate(p), "max_thrust", "0.5");
  p = ServoParams();
  p.envelope.min_standoff_m = 2.0;
  p.envelope.max_standoff_m = 1.0;
  expectOneError(validate(p), "envelope/max_standoff_m", "1");
  p = ServoParams();
  p.envelope.min_standoff_m = -0.2;  // "never closer than" a negative distance
  const auto e = validate(p);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].rfind("envelope/min_standoff_m = -0.2", 0), 0u) << e[0];
  p = ServoParams();
  p.lost_hold_after_s = 2.0;
  p.lost_handback_after_s = 1.0;  // hand back before holding: the hold never happens
  expectOneError(validate(p), "lost_handback_after_s", "1");
}

TEST(ControlParamsValidation, AHoverModelOutsideZeroToOneIsRefused) {
  ServoParams p;
  p.hover.c0 = 5.4;  // +0.69 on every voltage: u_off > 1 at the low end of the range
  const auto e = validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("hover thrust at"), std::string::npos) << e[0];
  p = ServoParams();
  p.hover.min_voltage_v = 12.6;
  p.hover.max_voltage_v = 10.4;
  expectOneError(validate(p), "hover/max_voltage_v", "10.4");
}

TEST(ControlParamsValidation, JoystickNeedsADeadmanAndSaneRates) {
  JoystickParams j;
  j.button_deadman = -1;
  expectOneError(validate(j), "joystick/button_deadman", "-1");
  j = JoystickParams();
  j.deadband = 1.0;  // the whole travel ignored
  expectOneError(validate(j), "joystick/deadband", "1");
  j = JoystickParams();
  j.max_height_rate_mps = -0.2;
  expectOneError(validate(j), "joystick/max_height_rate_mps", "-0.2");
  j = JoystickParams();
  j.lateral_sign = 0.0;
  expectOneError(validate(j), "joystick/lateral_sign", "0");
  j = JoystickParams();
  j.timeout_s = 0.0;  // would freeze at every message
  expectOneError(validate(j), "joystick/timeout_s", "0");
  j = JoystickParams();
  j.axis_height = 99;
  expectOneError(validate(j), "joystick/axis_height", "99");
}
