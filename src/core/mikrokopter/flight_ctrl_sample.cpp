#include "pole_quad/mikrokopter/flight_ctrl_sample.h"

#include <cmath>
#include <limits>

namespace pole_quad {
namespace mikrokopter {

namespace {
bool read(const DebugOut& d, const AnalogChannel& ch, double& v) {
  if (!ch.available()) return false;
  v = d.analog[static_cast<std::size_t>(ch.index)] * ch.scale;
  return true;
}

void write(DebugOut& d, const AnalogChannel& ch, double v) {
  if (!ch.available() || ch.scale == 0.0 || !std::isfinite(v)) return;
  const double counts = std::round(v / ch.scale);
  const double lo = std::numeric_limits<int16_t>::min();
  const double hi = std::numeric_limits<int16_t>::max();
  d.analog[static_cast<std::size_t>(ch.index)] =
      static_cast<int16_t>(counts < lo ? lo : (counts > hi ? hi : counts));
}
}  // namespace

FlightCtrlSample sampleFromDebug(const DebugOut& d, const AnalogMap& m) {
  FlightCtrlSample s;
  read(d, m.angle_roll, s.roll_rad);
  read(d, m.angle_nick, s.pitch_rad);
  s.has_yaw = read(d, m.compass, s.yaw_rad);
  s.has_roll_rate = read(d, m.gyro_roll, s.roll_rate_radps);
  s.has_pitch_rate = read(d, m.gyro_nick, s.pitch_rate_radps);
  s.has_yaw_rate = read(d, m.gyro_yaw, s.yaw_rate_radps);
  const bool ax = read(d, m.acc_nick, s.acc_x_mps2);
  const bool ay = read(d, m.acc_roll, s.acc_y_mps2);
  const bool az = read(d, m.acc_z, s.acc_z_mps2);
  s.has_acc = ax && ay && az;
  s.has_altitude = read(d, m.altitude, s.altitude_m);
  s.has_voltage = read(d, m.voltage, s.voltage_v);
  s.has_gas = read(d, m.gas, s.gas);
  s.has_rc_switch = read(d, m.rc_switch, s.rc_switch);
  return s;
}

DebugOut debugFromSample(const FlightCtrlSample& s, const AnalogMap& m) {
  DebugOut d;
  write(d, m.angle_roll, s.roll_rad);
  write(d, m.angle_nick, s.pitch_rad);
  write(d, m.compass, s.yaw_rad);
  write(d, m.gyro_roll, s.roll_rate_radps);
  write(d, m.gyro_nick, s.pitch_rate_radps);
  write(d, m.gyro_yaw, s.yaw_rate_radps);
  write(d, m.acc_nick, s.acc_x_mps2);
  write(d, m.acc_roll, s.acc_y_mps2);
  write(d, m.acc_z, s.acc_z_mps2);
  write(d, m.altitude, s.altitude_m);
  write(d, m.voltage, s.voltage_v);
  write(d, m.gas, s.gas);
  write(d, m.rc_switch, s.rc_switch);
  return d;
}

}  // namespace mikrokopter
}  // namespace pole_quad
