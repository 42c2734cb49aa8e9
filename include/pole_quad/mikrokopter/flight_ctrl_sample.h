// The FlightCtrl's debug frame in SI units, through the configurable Analog index map: the
// attitude, rates and acceleration the horizontal EKF (eq. 10-20) and the altitude KF
// (eq. 21-22) consume, and the battery voltage of the hover-thrust model (eq. 24).
#pragma once

#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"

namespace pole_quad {
namespace mikrokopter {

struct FlightCtrlSample {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  // yaw from the compass
  bool has_yaw = false;
  // Body rates [rad/s]; has_* false when the map has no gyro for the axis.
  double roll_rate_radps = 0.0, pitch_rate_radps = 0.0, yaw_rate_radps = 0.0;
  bool has_roll_rate = false, has_pitch_rate = false, has_yaw_rate = false;
  // Body acceleration (paper's B, z down) [m/s^2]; has_acc false without nick/roll/z channels.
  double acc_x_mps2 = 0.0, acc_y_mps2 = 0.0, acc_z_mps2 = 0.0;
  bool has_acc = false;
  double altitude_m = 0.0;
  bool has_altitude = false;
  double voltage_v = 0.0;
  bool has_voltage = false;
  double gas = 0.0;
  bool has_gas = false;
  double rc_switch = 0.0;  // > 0.5: the pilot's external-control switch is on
  bool has_rc_switch = false;
};

// Raw debug frame -> SI. acc nick is taken as body x, acc roll as body y.
FlightCtrlSample sampleFromDebug(const DebugOut& debug, const AnalogMap& map);

// SI -> raw debug frame (rounded, saturated to int16), for the simulated FlightCtrl: the
// same map on both sides makes the simulation consistent with the bridge.
DebugOut debugFromSample(const FlightCtrlSample& sample, const AnalogMap& map);

}  // namespace mikrokopter
}  // namespace pole_quad
