#include "pole_quad/control/control_param_table.h"

namespace pole_quad {
namespace control {

using params::closed;
using params::positive;
constexpr params::Change kS = params::Change::kStartup;
constexpr params::Change kR = params::Change::kReconfigurable;

const params::Table<ServoParams>& servoParamTable() {
  static const params::Table<ServoParams> t = [] {
    params::Table<ServoParams> t;
    using P = ServoParams;
    t.add("position_kp", POLE_QUAD_MEMBER(P, horizontal.position_kp), closed(0.0, 10.0), "1/s", kR,
          "Position error -> velocity set-point");
    t.add("position_ki", POLE_QUAD_MEMBER(P, horizontal.position_ki), closed(0.0, 5.0), "1/s^2", kR,
          "Position integral -> velocity");
    t.add("position_integral_limit_mps",
          POLE_QUAD_MEMBER(P, horizontal.position_integral_limit_mps), closed(0.0, 2.0), "m/s", kR,
          "Velocity authority of the integral");
    t.add("velocity_kp", POLE_QUAD_MEMBER(P, horizontal.velocity_kp), closed(0.0, 20.0), "1/s", kR,
          "Velocity error -> acceleration");
    t.add("max_velocity_mps", POLE_QUAD_MEMBER(P, horizontal.max_velocity_mps), positive(2.0),
          "m/s", kR, "Velocity set-point limit");
    t.add("reference_speed_ratio", POLE_QUAD_MEMBER(P, horizontal.reference_speed_ratio),
          closed(0.0, 1.0), "-", kR,
          "Position reference moves to a new set-point at this fraction of max_velocity_mps, fed "
          "forward (0: a step)");
    t.add("reference_decel_mps2", POLE_QUAD_MEMBER(P, horizontal.reference_decel_mps2),
          closed(0.01, 5.0), "m/s^2", kR,
          "... braking at this deceleration to stop on the set-point");
    t.add("max_accel_mps2", POLE_QUAD_MEMBER(P, horizontal.max_accel_mps2), positive(5.0), "m/s^2",
          kR, "Acceleration command limit");
    t.add("max_tilt_rad", POLE_QUAD_MEMBER(P, horizontal.max_tilt_rad), positive(0.5), "rad", kR,
          "Attitude command limit");
    t.add("gravity_mps2", POLE_QUAD_MEMBER(P, horizontal.gravity_mps2), closed(9.7, 9.9), "m/s^2",
          kS, "Gravity");
    t.add("altitude_kp", POLE_QUAD_MEMBER(P, altitude.kp), closed(0.0, 2.0), "thrust/m", kR,
          "Eq. 24 proportional gain");
    t.add("altitude_ki", POLE_QUAD_MEMBER(P, altitude.ki), closed(0.0, 2.0), "thrust/(m s)", kR,
          "Eq. 24 integral gain");
    t.add("altitude_kd", POLE_QUAD_MEMBER(P, altitude.kd), closed(0.0, 2.0), "thrust/(m/s)", kR,
          "Eq. 24 derivative gain");
    t.add("altitude_integral_limit", POLE_QUAD_MEMBER(P, altitude.integral_limit), closed(0.0, 0.5),
          "-", kR, "Thrust authority of the integral");
    t.add("max_climb_rate_mps", POLE_QUAD_MEMBER(P, altitude.max_climb_rate_mps), closed(0.0, 2.0),
          "m/s", kR, "Height reference moves to a new set-point at this rate (0: a step)");
    t.add("max_climb_accel_mps2", POLE_QUAD_MEMBER(P, altitude.max_climb_accel_mps2),
          closed(0.01, 5.0), "m/s^2", kR, "... its rate changing at most this fast");
    t.add("min_thrust", POLE_QUAD_MEMBER(P, altitude.min_thrust), closed(0.0, 1.0), "-", kS,
          "Thrust floor in flight");
    t.add("max_thrust", POLE_QUAD_MEMBER(P, altitude.max_thrust), closed(0.0, 1.0), "-", kS,
          "Thrust ceiling (must exceed min_thrust)");
    t.add("hover/c0", POLE_QUAD_MEMBER(P, hover.c0), closed(-1000.0, 1000.0), "-", kS,
          "Hover thrust u_off = c0 + c1 V + c2 V^2 + c3 V^3 (ref. [20])");
    t.add("hover/c1", POLE_QUAD_MEMBER(P, hover.c1), closed(-1000.0, 1000.0), "1/V", kS,
          "Hover thrust cubic, c1");
    t.add("hover/c2", POLE_QUAD_MEMBER(P, hover.c2), closed(-1000.0, 1000.0), "1/V^2", kS,
          "Hover thrust cubic, c2");
    t.add("hover/c3", POLE_QUAD_MEMBER(P, hover.c3), closed(-1000.0, 1000.0), "1/V^3", kS,
          "Hover thrust cubic, c3");
    t.add("hover/min_voltage_v", POLE_QUAD_MEMBER(P, hover.min_voltage_v), positive(60.0), "V", kS,
          "Voltage clamped below this");
    t.add("hover/max_voltage_v", POLE_QUAD_MEMBER(P, hover.max_voltage_v), positive(60.0), "V", kS,
          "Voltage clamped above this");
    t.add("envelope/min_standoff_m", POLE_QUAD_MEMBER(P, envelope.min_standoff_m), positive(10.0),
          "m", kS, "Closest horizontal distance to the pole axis");
    t.add("envelope/max_standoff_m", POLE_QUAD_MEMBER(P, envelope.max_standoff_m), positive(10.0),
          "m", kS, "Farthest horizontal distance to the pole axis");
    t.add("envelope/min_height_m", POLE_QUAD_MEMBER(P, envelope.min_height_m), closed(0.0, 10.0),
          "m", kS, "Lowest set-point height");
    t.add("envelope/max_height_m", POLE_QUAD_MEMBER(P, envelope.max_height_m), closed(0.0, 10.0),
          "m", kS, "Highest set-point height (the sonar works to 2 m)");
    t.add("envelope/airframe_radius_m", POLE_QUAD_MEMBER(P, envelope.airframe_radius_m),
          closed(0.0, 5.0), "m", kS,
          "Airframe's reach from its centre (min_standoff_m >= pole radius + this + 0.3 m)");
    t.add("keep_out/enabled", POLE_QUAD_MEMBER(P, keep_out.enabled), {}, "", kS,
          "Keep-out monitor on (the edges' range against limits and the filter)");
    t.add("keep_out/min_range_m", POLE_QUAD_MEMBER(P, keep_out.min_range_m), positive(10.0), "m",
          kS, "Range to the pole axis (edges or filter) below which the monitor hands back");
    t.add("keep_out/max_closing_speed_mps", POLE_QUAD_MEMBER(P, keep_out.max_closing_speed_mps),
          positive(5.0), "m/s", kS, "Closing speed (the edges' range) above which it hands back");
    t.add("keep_out/closing_window_s", POLE_QUAD_MEMBER(P, keep_out.closing_window_s),
          closed(0.05, 2.0), "s", kS, "The closing speed is fitted over this window");
    t.add("keep_out/closing_guard_m", POLE_QUAD_MEMBER(P, keep_out.closing_guard_m),
          closed(0.0, 10.0), "m", kS, "The closing-speed limit applies inside min_range_m + this");
    t.add("keep_out/max_disagreement_m", POLE_QUAD_MEMBER(P, keep_out.max_disagreement_m),
          positive(5.0), "m", kS, "Edges' and filter's range differ by more: a fault");
    t.add("keep_out/max_disagreement_ratio", POLE_QUAD_MEMBER(P, keep_out.max_disagreement_ratio),
          closed(0.0, 1.0), "-", kS, "... plus this fraction of the range");
    t.add("keep_out/disagreement_persist_s", POLE_QUAD_MEMBER(P, keep_out.disagreement_persist_s),
          closed(0.0, 2.0), "s", kS, "... for this long");
    t.add("keep_out/lines_timeout_s", POLE_QUAD_MEMBER(P, keep_out.lines_timeout_s), positive(1.0),
          "s", kS, "Edges older than this are not compared");
    t.add("keep_out/hold_handback_margin_m", POLE_QUAD_MEMBER(P, keep_out.hold_handback_margin_m),
          closed(0.0, 5.0), "m", kS, "Hold-level hands back at once inside min_range_m + this");
    t.add("lost_hold_after_s", POLE_QUAD_MEMBER(P, lost_hold_after_s), closed(0.0, 5.0), "s", kR,
          "Vision lost this long: hold level attitude and altitude");
    t.add("lost_handback_after_s", POLE_QUAD_MEMBER(P, lost_handback_after_s), closed(0.0, 30.0),
          "s", kR, "Vision lost this long: hand back to the pilot");
    t.add("resume_after_hand_back", POLE_QUAD_MEMBER(P, resume_after_hand_back), {}, "", kS,
          "After a hand-back take control again at the next fix (false: wait for ~enable)");
    t.add("brake_on_loss_s", POLE_QUAD_MEMBER(P, brake_on_loss_s), closed(0.0, 5.0), "s", kR,
          "Hold-level brakes the coasted velocity to zero this long, then levels (0: level)");
    t.add("gain_transition_s", POLE_QUAD_MEMBER(P, gain_transition_s), closed(0.0, 10.0), "s", kR,
          "New gains blended in over this time (0: at once)");
    return t;
  }();
  return t;
}

const params::Table<ServoCycleParams>& servoCycleParamTable() {
  static const params::Table<ServoCycleParams> t = [] {
    params::Table<ServoCycleParams> t;
    using C = ServoCycleParams;
    t.add("horizontal_timeout_s", POLE_QUAD_MEMBER(C, horizontal_timeout_s), positive(5.0), "s", kS,
          "Horizontal estimate older than this: no fix");
    t.add("altitude_timeout_s", POLE_QUAD_MEMBER(C, altitude_timeout_s), positive(5.0), "s", kS,
          "Altitude estimate older than this at a cycle: stale");
    t.add("watchdog_period_s", POLE_QUAD_MEMBER(C, watchdog_period_s), positive(0.1), "s", kS,
          "Check for a missing estimate this often");
    t.add("max_estimate_age_s", POLE_QUAD_MEMBER(C, max_estimate_age_s), positive(5.0), "s", kS,
          "Horizontal estimate older than this at arrival: refused (the last command holds)");
    t.add("max_refused_estimates", POLE_QUAD_MEMBER(C, max_refused_estimates), closed(1, 1000), "-",
          kS, "This many refused in a row while enabled: hand back, latched");
    t.add("enable_timeout_s", POLE_QUAD_MEMBER(C, enable_timeout_s), positive(600.0), "s", kS,
          "Enabled without a vision fix this long: the enable expires (hand back)");
    t.add("preflight_checks", POLE_QUAD_MEMBER(C, preflight_checks), {}, "", kS,
          "~enable refused unless estimates are fresh, consistent and the pole tracked");
    t.add("preflight_max_age_s", POLE_QUAD_MEMBER(C, preflight_max_age_s), positive(10.0), "s", kS,
          "Pre-flight: estimates received within this");
    return t;
  }();
  return t;
}

const params::Table<JoystickParams>& joystickParamTable() {
  static const params::Table<JoystickParams> t = [] {
    params::Table<JoystickParams> t;
    using J = JoystickParams;
    const params::Range index = closed(-1, 63), sign = closed(-1.0, 1.0);
    t.add("joystick/axis_height", POLE_QUAD_MEMBER(J, axis_height), index, "axis index", kS,
          "Stick axis that climbs along the pole (-1: off)");
    t.add("joystick/height_sign", POLE_QUAD_MEMBER(J, height_sign), sign, "-", kS,
          "+1: axis positive = up (1 or -1)");
    t.add("joystick/axis_lateral", POLE_QUAD_MEMBER(J, axis_lateral), index, "axis index", kS,
          "Stick axis that moves sideways around the pole (-1: off)");
    t.add("joystick/lateral_sign", POLE_QUAD_MEMBER(J, lateral_sign), sign, "-", kS,
          "Sign of the lateral axis (1 or -1)");
    t.add("joystick/axis_standoff", POLE_QUAD_MEMBER(J, axis_standoff), index, "axis index", kS,
          "Stick axis that moves towards the pole (-1: off)");
    t.add("joystick/standoff_sign", POLE_QUAD_MEMBER(J, standoff_sign), sign, "-", kS,
          "+1: stick up = towards the pole (1 or -1)");
    t.add("joystick/button_deadman", POLE_QUAD_MEMBER(J, button_deadman), closed(0, 63),
          "button index", kS, "Held: the stick moves the set-point (required)");
    t.add("joystick/button_enable", POLE_QUAD_MEMBER(J, button_enable), index, "button index", kS,
          "With the dead-man held: enable the controller (-1: off)");
    t.add("joystick/button_disable", POLE_QUAD_MEMBER(J, button_disable), index, "button index", kS,
          "Disable (hand back) (-1: off)");
    t.add("joystick/deadband", POLE_QUAD_MEMBER(J, deadband), closed(0.0, 0.9), "-", kS,
          "Stick travel ignored around centre, fraction of full");
    t.add("joystick/max_height_rate_mps", POLE_QUAD_MEMBER(J, max_height_rate_mps),
          closed(0.0, 1.0), "m/s", kS, "Set-point climb rate at full stick");
    t.add("joystick/max_lateral_rate_mps", POLE_QUAD_MEMBER(J, max_lateral_rate_mps),
          closed(0.0, 1.0), "m/s", kS, "Sideways rate at full stick");
    t.add("joystick/max_standoff_rate_mps", POLE_QUAD_MEMBER(J, max_standoff_rate_mps),
          closed(0.0, 1.0), "m/s", kS, "Towards/away from the pole at full stick");
    t.add("joystick/max_rate_change_mps2", POLE_QUAD_MEMBER(J, max_rate_change_mps2),
          positive(10.0), "m/s^2", kS, "Slew of the set-point rate");
    t.add("joystick/timeout_s", POLE_QUAD_MEMBER(J, timeout_s), positive(5.0), "s", kS,
          "No Joy message this long: the set-point freezes");
    t.add("joystick/max_dt_s", POLE_QUAD_MEMBER(J, max_dt_s), positive(1.0), "s", kS,
          "A longer step between updates integrates only this much");
    return t;
  }();
  return t;
}

const params::Table<Setpoint>& setpointParamTable() {
  static const params::Table<Setpoint> t = [] {
    params::Table<Setpoint> t;
    const params::Range r = closed(-100.0, 100.0);
    t.add("setpoint/x_m", POLE_QUAD_MEMBER(Setpoint, x_m), r, "m", kS,
          "Initial set-point, x in the pole frame (clipped into the envelope)");
    t.add("setpoint/y_m", POLE_QUAD_MEMBER(Setpoint, y_m), r, "m", kS, "Initial set-point, y");
    t.add("setpoint/height_m", POLE_QUAD_MEMBER(Setpoint, height_m), r, "m", kS,
          "Initial set-point height above the ground");
    return t;
  }();
  return t;
}

std::vector<std::string> validate(const ServoCycleParams& p) {
  return params::validate(servoCycleParamTable(), p);
}

}  // namespace control
}  // namespace pole_quad
