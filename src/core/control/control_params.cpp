// Start-up checks of the control parameters (control_params.h).
#include "pole_quad/control/control_params.h"

#include <cmath>
#include <sstream>

#include "pole_quad/control/control_param_table.h"
#include "pole_quad/control/hover_thrust_model.h"

namespace pole_quad {
namespace control {

namespace {

// Collects "name = value (must be ...)" messages; NaN fails every check.
class Checker {
 public:
  // Inside the table's [-1, 1] (so NaN is reported there once), but not +1 or -1.
  void sign(const std::string& name, double v) {
    if (v >= -1.0 && v <= 1.0 && v != 1.0 && v != -1.0) fail(name, v, "must be 1 or -1");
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

// Ranges: the tables (control_param_table.h); the pairs and the hover model are checked here.
std::vector<std::string> validate(const ServoParams& p) {
  Checker c;
  c.errors = params::validate(servoParamTable(), p);
  const AltitudeControlParams& a = p.altitude;
  if (a.min_thrust >= a.max_thrust) {
    c.fail("max_thrust", a.max_thrust, "must exceed min_thrust = " + Checker::num(a.min_thrust));
  }
  const HoverThrustParams& t = p.hover;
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
  if (!(e.min_standoff_m < e.max_standoff_m)) {
    c.fail("envelope/max_standoff_m", e.max_standoff_m,
           "must exceed envelope/min_standoff_m = " + Checker::num(e.min_standoff_m));
  }
  if (!(e.min_height_m < e.max_height_m)) {
    c.fail("envelope/max_height_m", e.max_height_m,
           "must exceed envelope/min_height_m = " + Checker::num(e.min_height_m));
  }
  const KeepOutParams& k = p.keep_out;
  if (!(k.min_range_m <= e.min_standoff_m - 0.1)) {
    c.fail("keep_out/min_range_m", k.min_range_m,
           "must be at most envelope/min_standoff_m - 0.1 = " +
               Checker::num(e.min_standoff_m - 0.1) + ", or the stand-off trips it");
  }
  if (!(k.min_range_m > e.airframe_radius_m)) {
    c.fail("keep_out/min_range_m", k.min_range_m,
           "must exceed envelope/airframe_radius_m = " + Checker::num(e.airframe_radius_m));
  }
  if (p.lost_handback_after_s < p.lost_hold_after_s) {
    c.fail("lost_handback_after_s", p.lost_handback_after_s,
           "must be at least lost_hold_after_s = " + Checker::num(p.lost_hold_after_s));
  }
  return c.errors;
}

std::vector<std::string> validateStandoff(const ServoParams& p, double pole_diameter_m) {
  Checker c;
  if (!(std::isfinite(pole_diameter_m) && pole_diameter_m > 0.0)) {
    c.fail("pole_diameter_m", pole_diameter_m, "the EKF's pole diameter must be positive");
    return c.errors;
  }
  const double radius = 0.5 * pole_diameter_m;
  const SafetyEnvelopeParams& e = p.envelope;
  const double least = radius + e.airframe_radius_m + kStandoffClearanceM;
  if (!(e.min_standoff_m >= least - 1e-9)) {
    c.fail("envelope/min_standoff_m", e.min_standoff_m,
           "must be at least the pole's radius " + Checker::num(radius) +
               " + envelope/airframe_radius_m " + Checker::num(e.airframe_radius_m) + " + " +
               Checker::num(kStandoffClearanceM) + " = " + Checker::num(least));
  }
  if (!(p.keep_out.min_range_m > radius + e.airframe_radius_m)) {
    c.fail("keep_out/min_range_m", p.keep_out.min_range_m,
           "must exceed the pole's radius + envelope/airframe_radius_m = " +
               Checker::num(radius + e.airframe_radius_m));
  }
  return c.errors;
}

std::vector<std::string> validate(const JoystickParams& p) {
  Checker c;
  c.errors = params::validate(joystickParamTable(), p);
  c.sign("joystick/height_sign", p.height_sign);
  c.sign("joystick/lateral_sign", p.lateral_sign);
  c.sign("joystick/standoff_sign", p.standoff_sign);
  return c.errors;
}

}  // namespace control
}  // namespace pole_quad
