// Start-up checks of the control parameters (control_params.h).
#include "pole_quad/control/control_params.h"

#include <cmath>
#include <sstream>

#include "pole_quad/control/hover_thrust_model.h"

namespace pole_quad {
namespace control {

namespace {

// Collects "name = value (must be ...)" messages; NaN fails every check.
class Checker {
 public:
  void range(const std::string& name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) fail(name, v, "must be in [" + num(lo) + ", " + num(hi) + "]");
  }
  void positive(const std::string& name, double v, double hi) {
    if (!(v > 0.0 && v <= hi)) fail(name, v, "must be in (0, " + num(hi) + "]");
  }
  void index(const std::string& name, int v) {
    if (v < -1 || v > 63) fail(name, v, "must be -1 (off) or an index in [0, 63]");
  }
  void sign(const std::string& name, double v) {
    if (v != 1.0 && v != -1.0) fail(name, v, "must be 1 or -1");
  }
  void fail(const std::string& name, double v, const std::string& why) {
    errors.push_back(name + " = " + num(v) + " (" + why + ")");
  }
  static std::string num(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
  std::vector<std::string> errors;
};

}  // namespace

std::vector<std::string> validate(const ServoParams& p) {
  Checker c;
  const HorizontalControlParams& h = p.horizontal;
  c.range("position_kp", h.position_kp, 0.0, 10.0);
  c.range("position_ki", h.position_ki, 0.0, 5.0);
  c.range("position_integral_limit_mps", h.position_integral_limit_mps, 0.0, 2.0);
  c.range("velocity_kp", h.velocity_kp, 0.0, 20.0);
  c.positive("max_velocity_mps", h.max_velocity_mps, 2.0);
  c.positive("max_accel_mps2", h.max_accel_mps2, 5.0);
  c.positive("max_tilt_rad", h.max_tilt_rad, 0.5);
  c.range("gravity_mps2", h.gravity_mps2, 9.7, 9.9);
  const AltitudeControlParams& a = p.altitude;
  c.range("altitude_kp", a.kp, 0.0, 2.0);
  c.range("altitude_ki", a.ki, 0.0, 2.0);
  c.range("altitude_kd", a.kd, 0.0, 2.0);
  c.range("altitude_integral_limit", a.integral_limit, 0.0, 0.5);
  c.range("max_climb_rate_mps", a.max_climb_rate_mps, 0.0, 2.0);
  c.positive("max_climb_accel_mps2", a.max_climb_accel_mps2, 5.0);
  c.range("min_thrust", a.min_thrust, 0.0, 1.0);
  c.range("max_thrust", a.max_thrust, 0.0, 1.0);
  if (a.min_thrust >= a.max_thrust) {
    c.fail("max_thrust", a.max_thrust, "must exceed min_thrust = " + Checker::num(a.min_thrust));
  }
  const HoverThrustParams& t = p.hover;
  for (const auto& k : {std::make_pair("hover/c0", t.c0), std::make_pair("hover/c1", t.c1),
                        std::make_pair("hover/c2", t.c2), std::make_pair("hover/c3", t.c3)}) {
    if (!std::isfinite(k.second)) c.fail(k.first, k.second, "must be finite");
  }
  c.positive("hover/min_voltage_v", t.min_voltage_v, 60.0);
  c.positive("hover/max_voltage_v", t.max_voltage_v, 60.0);
  if (!(t.min_voltage_v < t.max_voltage_v)) {
    c.fail("hover/max_voltage_v", t.max_voltage_v,
           "must exceed hover/min_voltage_v = " + Checker::num(t.min_voltage_v));
  } else {
    // The fitted cubic must give a thrust the vehicle can hover with over its whole range.
    for (double v : {t.min_voltage_v, 0.5 * (t.min_voltage_v + t.max_voltage_v), t.max_voltage_v}) {
      const double u = hoverThrust(t, v);
      if (!(u > 0.0 && u < 1.0)) {
        c.fail("hover/c0..c3", u, "hover thrust at " + Checker::num(v) + " V must be in (0, 1)");
        break;
      }
    }
  }
  const SafetyEnvelopeParams& e = p.envelope;
  c.positive("envelope/min_standoff_m", e.min_standoff_m, 10.0);
  c.positive("envelope/max_standoff_m", e.max_standoff_m, 10.0);
  if (!(e.min_standoff_m < e.max_standoff_m)) {
    c.fail("envelope/max_standoff_m", e.max_standoff_m,
           "must exceed envelope/min_standoff_m = " + Checker::num(e.min_standoff_m));
  }
  c.range("envelope/min_height_m", e.min_height_m, 0.0, 10.0);
  c.range("envelope/max_height_m", e.max_height_m, 0.0, 10.0);
  if (!(e.min_height_m < e.max_height_m)) {
    c.fail("envelope/max_height_m", e.max_height_m,
           "must exceed envelope/min_height_m = " + Checker::num(e.min_height_m));
  }
  c.range("lost_hold_after_s", p.lost_hold_after_s, 0.0, 5.0);
  c.range("lost_handback_after_s", p.lost_handback_after_s, 0.0, 30.0);
  c.range("gain_transition_s", p.gain_transition_s, 0.0, 10.0);
  if (p.lost_handback_after_s < p.lost_hold_after_s) {
    c.fail("lost_handback_after_s", p.lost_handback_after_s,
           "must be at least lost_hold_after_s = " + Checker::num(p.lost_hold_after_s));
  }
  return c.errors;
}

std::vector<std::string> validate(const JoystickParams& p) {
  Checker c;
  c.index("joystick/axis_height", p.axis_height);
  c.index("joystick/axis_lateral", p.axis_lateral);
  c.index("joystick/axis_standoff", p.axis_standoff);
  c.index("joystick/button_enable", p.button_enable);
  c.index("joystick/button_disable", p.button_disable);
  if (p.button_deadman < 0 || p.button_deadman > 63) {
    c.fail("joystick/button_deadman", p.button_deadman, "a dead-man button in [0, 63] is required");
  }
  c.sign("joystick/height_sign", p.height_sign);
  c.sign("joystick/lateral_sign", p.lateral_sign);
  c.sign("joystick/standoff_sign", p.standoff_sign);
  c.range("joystick/deadband", p.deadband, 0.0, 0.9);
  c.range("joystick/max_height_rate_mps", p.max_height_rate_mps, 0.0, 1.0);
  c.range("joystick/max_lateral_rate_mps", p.max_lateral_rate_mps, 0.0, 1.0);
  c.range("joystick/max_standoff_rate_mps", p.max_standoff_rate_mps, 0.0, 1.0);
  c.positive("joystick/max_rate_change_mps2", p.max_rate_change_mps2, 10.0);
  c.positive("joystick/timeout_s", p.timeout_s, 5.0);
  c.positive("joystick/max_dt_s", p.max_dt_s, 1.0);
  return c.errors;
}

}  // namespace control
}  // namespace pole_quad
