// The one place that reads the MikroKopter parameter structs (pole_quad/mikrokopter/
// mikrokopter_params.h) from the parameter server, shared by the bridge nodelet and the
// simulated FlightCtrl node so that both read the same config/mikrokopter.yaml the same way.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "pole_quad/mikrokopter/mikrokopter_params.h"
#include "ros_adapters/param_validation.h"

namespace pole_quad {
namespace mikrokopter_ros {

inline void loadChannel(const ros::NodeHandle& nh, const std::string& name,
                        mikrokopter::AnalogChannel& ch) {
  nh.param("analog/" + name + "/index", ch.index, ch.index);
  nh.param("analog/" + name + "/scale", ch.scale, ch.scale);
}

inline mikrokopter::AnalogMap loadAnalogMap(const ros::NodeHandle& nh) {
  mikrokopter::AnalogMap m;
  loadChannel(nh, "angle_nick", m.angle_nick);
  loadChannel(nh, "angle_roll", m.angle_roll);
  loadChannel(nh, "acc_nick", m.acc_nick);
  loadChannel(nh, "acc_roll", m.acc_roll);
  loadChannel(nh, "gyro_yaw", m.gyro_yaw);
  loadChannel(nh, "altitude", m.altitude);
  loadChannel(nh, "acc_z", m.acc_z);
  loadChannel(nh, "gas", m.gas);
  loadChannel(nh, "compass", m.compass);
  loadChannel(nh, "voltage", m.voltage);
  loadChannel(nh, "gyro_nick", m.gyro_nick);
  loadChannel(nh, "gyro_roll", m.gyro_roll);
  return m;
}

inline mikrokopter::CommandScaling loadCommandScaling(const ros::NodeHandle& nh) {
  mikrokopter::CommandScaling s;
  nh.param("nick_units_per_rad", s.nick_units_per_rad, s.nick_units_per_rad);
  nh.param("roll_units_per_rad", s.roll_units_per_rad, s.roll_units_per_rad);
  nh.param("yaw_units_per_radps", s.yaw_units_per_radps, s.yaw_units_per_radps);
  nh.param("nick_sign", s.nick_sign, s.nick_sign);
  nh.param("roll_sign", s.roll_sign, s.roll_sign);
  nh.param("yaw_sign", s.yaw_sign, s.yaw_sign);
  nh.param("gas_min", s.gas_min, s.gas_min);
  nh.param("gas_max", s.gas_max, s.gas_max);
  nh.param("max_angle_units", s.max_angle_units, s.max_angle_units);
  return s;
}

inline mikrokopter::LinkParams loadLinkParams(const ros::NodeHandle& nh) {
  mikrokopter::LinkParams p;
  nh.param("baud", p.baud, p.baud);
  int address = p.fc_address;
  nh.param("fc_address", address, address);
  p.fc_address = static_cast<uint8_t>(address < 0 ? 0 : (address > 25 ? 25 : address));
  nh.param("min_frame_gap_s", p.min_frame_gap_s, p.min_frame_gap_s);
  nh.param("debug_interval_s", p.debug_interval_s, p.debug_interval_s);
  nh.param("debug_renew_s", p.debug_renew_s, p.debug_renew_s);
  nh.param("watchdog_timeout_s", p.watchdog_timeout_s, p.watchdog_timeout_s);
  nh.param("release_repeat_s", p.release_repeat_s, p.release_repeat_s);
  nh.param("release_repeats", p.release_repeats, p.release_repeats);
  nh.param("stale_timeout_s", p.stale_timeout_s, p.stale_timeout_s);
  nh.param("query_version", p.query_version, p.query_version);
  nh.param("query_labels", p.query_labels, p.query_labels);
  return p;
}

// Everything wrong with the bridge's link and scaling parameters (empty: it may start).
inline std::vector<std::string> bridgeConfigErrors(const ros::NodeHandle& nh) {
  std::vector<std::string> e = param_validation::validate(loadLinkParams(nh));
  const std::vector<std::string> s = param_validation::validate(loadCommandScaling(nh));
  e.insert(e.end(), s.begin(), s.end());
  double v = 0.0;
  nh.param("sonar_rate_hz", v, v);
  param_validation::range(&e, "sonar_rate_hz", v, 0.0, 100.0);
  v = 1.4;
  nh.param("max_plausible_angle_rad", v, v);
  param_validation::positive(&e, "max_plausible_angle_rad", v, 1.5708);
  v = 4.0 * 9.81;
  nh.param("max_plausible_acc_mps2", v, v);
  param_validation::range(&e, "max_plausible_acc_mps2", v, 9.81, 200.0);
  int address = 1;
  nh.param("fc_address", address, address);
  if (address < 1 || address > 25) {
    e.push_back("fc_address = " + std::to_string(address) +
                " (must be in [1, 25]; 1 = FlightCtrl)");
  }
  return e;
}

}  // namespace mikrokopter_ros
}  // namespace pole_quad
