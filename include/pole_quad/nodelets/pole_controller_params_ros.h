// The one place that fills control::ServoParams (section V, eq. 24) from the parameter
// server (config/pole_controller.yaml) and from a dynamic_reconfigure PoleControllerConfig
// (cfg/PoleController.cfg, the same names).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/PoleControllerConfig.h"
#include "pole_quad/control/control_params.h"
#include "pole_quad/control/pole_servo_controller.h"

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
  return p;
}

inline control::Setpoint loadInitialSetpoint(const ros::NodeHandle& pnh) {
  control::Setpoint s;
  pnh.param("setpoint/x_m", s.x_m, s.x_m);
  pnh.param("setpoint/y_m", s.y_m, s.y_m);
  pnh.param("setpoint/height_m", s.height_m, s.height_m);
  return s;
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
  p->lost_hold_after_s = c.lost_hold_after_s;
  p->lost_handback_after_s = c.lost_handback_after_s;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
