// The one place that fills control::ServoParams (section V, eq. 24) from the parameter
// server (config/pole_controller.yaml) and from a dynamic_reconfigure PoleControllerConfig
// (cfg/PoleController.cfg, the same names).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/PoleControllerConfig.h"
#include "pole_quad/control/control_params.h"
#include "pole_quad/control/joystick_mapping.h"
#include "pole_quad/control/pole_servo_controller.h"
#include "ros_adapters/config_check_ros.h"

namespace pole_quad {
namespace nodelets_ros {

inline control::ServoParams loadServoParams(const ros::NodeHandle& pnh) {
  control::ServoParams p;
  control::HorizontalControlParams& h = p.horizontal;
  pnh.param("position_kp", h.position_kp, h.position_kp);
  pnh.param("position_ki", h.position_ki, h.position_ki);
  pnh.param("position_integral_limit_mps", h.position_integral_limit_mps,
            h.position_integral_limit_mps);
  pnh.param("velocity_kp", h.velocity_kp, h.velocity_kp);
  pnh.param("max_velocity_mps", h.max_velocity_mps, h.max_velocity_mps);
  pnh.param("max_accel_mps2", h.max_accel_mps2, h.max_accel_mps2);
  pnh.param("max_tilt_rad", h.max_tilt_rad, h.max_tilt_rad);
  pnh.param("gravity_mps2", h.gravity_mps2, h.gravity_mps2);
  control::AltitudeControlParams& a = p.altitude;
  pnh.param("altitude_kp", a.kp, a.kp);
  pnh.param("altitude_ki", a.ki, a.ki);
  pnh.param("altitude_kd", a.kd, a.kd);
  pnh.param("altitude_integral_limit", a.integral_limit, a.integral_limit);
  pnh.param("max_climb_rate_mps", a.max_climb_rate_mps, a.max_climb_rate_mps);
  pnh.param("max_climb_accel_mps2", a.max_climb_accel_mps2, a.max_climb_accel_mps2);
  pnh.param("min_thrust", a.min_thrust, a.min_thrust);
  pnh.param("max_thrust", a.max_thrust, a.max_thrust);
  control::HoverThrustParams& t = p.hover;
  pnh.param("hover/c0", t.c0, t.c0);
  pnh.param("hover/c1", t.c1, t.c1);
  pnh.param("hover/c2", t.c2, t.c2);
  pnh.param("hover/c3", t.c3, t.c3);
  pnh.param("hover/min_voltage_v", t.min_voltage_v, t.min_voltage_v);
  pnh.param("hover/max_voltage_v", t.max_voltage_v, t.max_voltage_v);
  control::SafetyEnvelopeParams& e = p.envelope;
  pnh.param("envelope/min_standoff_m", e.min_standoff_m, e.min_standoff_m);
  pnh.param("envelope/max_standoff_m", e.max_standoff_m, e.max_standoff_m);
  pnh.param("envelope/min_height_m", e.min_height_m, e.min_height_m);
  pnh.param("envelope/max_height_m", e.max_height_m, e.max_height_m);
  pnh.param("lost_hold_after_s", p.lost_hold_after_s, p.lost_hold_after_s);
  pnh.param("lost_handback_after_s", p.lost_handback_after_s, p.lost_handback_after_s);
  pnh.param("resume_after_hand_back", p.resume_after_hand_back, p.resume_after_hand_back);
  pnh.param("gain_transition_s", p.gain_transition_s, p.gain_transition_s);
  return p;
}

inline control::Setpoint loadInitialSetpoint(const ros::NodeHandle& pnh) {
  control::Setpoint s;
  pnh.param("setpoint/x_m", s.x_m, s.x_m);
  pnh.param("setpoint/y_m", s.y_m, s.y_m);
  pnh.param("setpoint/height_m", s.height_m, s.height_m);
  return s;
}

// joystick/* of config/pole_controller.yaml (the F710 / Xbox layout is documented there).
inline control::JoystickParams loadJoystickParams(const ros::NodeHandle& pnh) {
  control::JoystickParams j;
  pnh.param("joystick/axis_height", j.axis_height, j.axis_height);
  pnh.param("joystick/height_sign", j.height_sign, j.height_sign);
  pnh.param("joystick/axis_lateral", j.axis_lateral, j.axis_lateral);
  pnh.param("joystick/lateral_sign", j.lateral_sign, j.lateral_sign);
  pnh.param("joystick/axis_standoff", j.axis_standoff, j.axis_standoff);
  pnh.param("joystick/standoff_sign", j.standoff_sign, j.standoff_sign);
  pnh.param("joystick/button_deadman", j.button_deadman, j.button_deadman);
  pnh.param("joystick/button_enable", j.button_enable, j.button_enable);
  pnh.param("joystick/button_disable", j.button_disable, j.button_disable);
  pnh.param("joystick/deadband", j.deadband, j.deadband);
  pnh.param("joystick/max_height_rate_mps", j.max_height_rate_mps, j.max_height_rate_mps);
  pnh.param("joystick/max_lateral_rate_mps", j.max_lateral_rate_mps, j.max_lateral_rate_mps);
  pnh.param("joystick/max_standoff_rate_mps", j.max_standoff_rate_mps, j.max_standoff_rate_mps);
  pnh.param("joystick/max_rate_change_mps2", j.max_rate_change_mps2, j.max_rate_change_mps2);
  pnh.param("joystick/timeout_s", j.timeout_s, j.timeout_s);
  pnh.param("joystick/max_dt_s", j.max_dt_s, j.max_dt_s);
  return j;
}

inline void applyConfig(const PoleControllerConfig& c, control::ServoParams* p) {
  p->horizontal.position_kp = c.position_kp;
  p->horizontal.position_ki = c.position_ki;
  p->horizontal.position_integral_limit_mps = c.position_integral_limit_mps;
  p->horizontal.velocity_kp = c.velocity_kp;
  p->horizontal.max_velocity_mps = c.max_velocity_mps;
  p->horizontal.max_accel_mps2 = c.max_accel_mps2;
  p->horizontal.max_tilt_rad = c.max_tilt_rad;
  p->altitude.kp = c.altitude_kp;
  p->altitude.ki = c.altitude_ki;
  p->altitude.kd = c.altitude_kd;
  p->altitude.integral_limit = c.altitude_integral_limit;
  p->altitude.max_climb_rate_mps = c.max_climb_rate_mps;
  p->altitude.max_climb_accel_mps2 = c.max_climb_accel_mps2;
  p->lost_hold_after_s = c.lost_hold_after_s;
  p->lost_handback_after_s = c.lost_handback_after_s;
  p->gain_transition_s = c.gain_transition_s;
}

// Everything wrong with the controller's configuration (empty: it may start).
inline std::vector<std::string> controllerConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e = control::validate(loadServoParams(pnh));
  const std::vector<std::string> j = control::validate(loadJoystickParams(pnh));
  e.insert(e.end(), j.begin(), j.end());
  std::string source = "topic";
  pnh.param<std::string>("setpoint_source", source, source);
  if (source != "topic" && source != "joystick") {
    e.push_back("setpoint_source = " + source + " (must be topic or joystick)");
  }
  double t = 0.05;
  pnh.param("horizontal_timeout_s", t, t);
  if (!(t > 0.0 && t <= 5.0))
    e.push_back("horizontal_timeout_s = " + std::to_string(t) + " (must be in (0, 5])");
  t = 0.2;
  pnh.param("altitude_timeout_s", t, t);
  if (!(t > 0.0 && t <= 5.0))
    e.push_back("altitude_timeout_s = " + std::to_string(t) + " (must be in (0, 5])");
  t = 0.01;
  pnh.param("watchdog_period_s", t, t);
  if (!(t > 0.0 && t <= 0.1))
    e.push_back("watchdog_period_s = " + std::to_string(t) + " (must be in (0, 0.1])");
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
