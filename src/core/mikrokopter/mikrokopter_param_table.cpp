#include "pole_quad/mikrokopter/mikrokopter_param_table.h"

namespace pole_quad {
namespace mikrokopter {

using params::closed;
using params::positive;
constexpr params::Change kS = params::Change::kStartup;
constexpr params::Change kR = params::Change::kReconfigurable;

namespace {
template <class F>
void channel(params::Table<AnalogMap>* t, const std::string& name, F member,
             const std::string& what, const std::string& unit) {
  params::Table<AnalogChannel> c;
  c.add("index", POLE_QUAD_MEMBER(AnalogChannel, index), closed(-1, 31), "-", kS,
        "Analog[] index of " + what + " in the debug frame (-1: not available)");
  c.add("scale", POLE_QUAD_MEMBER(AnalogChannel, scale), closed(-1000.0, 1000.0),
        unit + " per count", kS, "Raw count -> SI factor of " + what);
  t->include(c, member, "analog/" + name + "/");
}
}  // namespace

const params::Table<AnalogMap>& analogMapParamTable() {
  static const params::Table<AnalogMap> t = [] {
    params::Table<AnalogMap> t;
    using M = AnalogMap;
    channel(&t, "angle_nick", POLE_QUAD_MEMBER(M, angle_nick), "the nick (pitch) angle", "rad");
    channel(&t, "angle_roll", POLE_QUAD_MEMBER(M, angle_roll), "the roll angle", "rad");
    channel(&t, "acc_nick", POLE_QUAD_MEMBER(M, acc_nick), "the x acceleration", "m/s^2");
    channel(&t, "acc_roll", POLE_QUAD_MEMBER(M, acc_roll), "the y acceleration", "m/s^2");
    channel(&t, "gyro_yaw", POLE_QUAD_MEMBER(M, gyro_yaw), "the yaw rate", "rad/s");
    channel(&t, "altitude", POLE_QUAD_MEMBER(M, altitude), "the altitude (sonar) channel", "m");
    channel(&t, "acc_z", POLE_QUAD_MEMBER(M, acc_z), "the z acceleration", "m/s^2");
    channel(&t, "gas", POLE_QUAD_MEMBER(M, gas), "the applied throttle", "gas units");
    channel(&t, "compass", POLE_QUAD_MEMBER(M, compass), "the compass heading", "rad");
    channel(&t, "voltage", POLE_QUAD_MEMBER(M, voltage), "the battery voltage", "V");
    channel(&t, "gyro_nick", POLE_QUAD_MEMBER(M, gyro_nick), "the nick rate", "rad/s");
    channel(&t, "gyro_roll", POLE_QUAD_MEMBER(M, gyro_roll), "the roll rate", "rad/s");
    channel(&t, "rc_switch", POLE_QUAD_MEMBER(M, rc_switch),
            "the pilot's external-control switch (> 0.5 on)", "-");
    return t;
  }();
  return t;
}

const params::Table<CommandScaling>& commandScalingParamTable() {
  static const params::Table<CommandScaling> t = [] {
    params::Table<CommandScaling> t;
    using C = CommandScaling;
    t.add("nick_units_per_rad", POLE_QUAD_MEMBER(C, nick_units_per_rad), positive(1000.0),
          "units/rad", kR, "Pitch -> ExternControl Nick");
    t.add("roll_units_per_rad", POLE_QUAD_MEMBER(C, roll_units_per_rad), positive(1000.0),
          "units/rad", kR, "Roll -> ExternControl Roll");
    t.add("yaw_units_per_radps", POLE_QUAD_MEMBER(C, yaw_units_per_radps), positive(1000.0),
          "units/(rad/s)", kR, "Yaw rate -> ExternControl Yaw");
    t.add("nick_sign", POLE_QUAD_MEMBER(C, nick_sign), closed(-1.0, 1.0), "-", kR,
          "Sign of Nick (1 or -1)");
    t.add("roll_sign", POLE_QUAD_MEMBER(C, roll_sign), closed(-1.0, 1.0), "-", kR,
          "Sign of Roll (1 or -1)");
    t.add("yaw_sign", POLE_QUAD_MEMBER(C, yaw_sign), closed(-1.0, 1.0), "-", kR,
          "Sign of Yaw (1 or -1)");
    t.add("gas_min", POLE_QUAD_MEMBER(C, gas_min), closed(0.0, 255.0), "gas units", kR,
          "Gas sent for thrust 0");
    t.add("gas_max", POLE_QUAD_MEMBER(C, gas_max), closed(0.0, 255.0), "gas units", kR,
          "Gas sent for thrust 1 (must exceed gas_min)");
    t.add("max_angle_units", POLE_QUAD_MEMBER(C, max_angle_units), positive(127.0), "units", kR,
          "Clamp of |Nick|, |Roll|, |Yaw|");
    return t;
  }();
  return t;
}

const params::Table<LinkParams>& linkParamTable() {
  static const params::Table<LinkParams> t = [] {
    params::Table<LinkParams> t;
    using L = LinkParams;
    t.add("baud", POLE_QUAD_MEMBER(L, baud), closed(1200, 4000000), "bit/s", kS,
          "Serial rate, 8N1 (a rate the port accepts)");
    t.add("fc_address", POLE_QUAD_MEMBER(L, fc_address), closed(1, 25), "-", kS,
          "1 FlightCtrl, 2 NaviCtrl, 3 MK3MAG");
    t.add("min_frame_gap_s", POLE_QUAD_MEMBER(L, min_frame_gap_s), closed(0.0, 0.1), "s", kS,
          "Idle gap after each outgoing frame (the FC's single receive buffer)");
    // The 'd' request carries the interval in 10 ms units in one byte.
    t.add("debug_interval_s", POLE_QUAD_MEMBER(L, debug_interval_s), closed(0.01, 2.55), "s", kS,
          "Requested debug (D) frame interval");
    // The FlightCtrl drops the subscription after 4 s without a renewal.
    t.add("debug_renew_s", POLE_QUAD_MEMBER(L, debug_renew_s), positive(3.9), "s", kS,
          "Resend the debug request this often");
    t.add("watchdog_timeout_s", POLE_QUAD_MEMBER(L, watchdog_timeout_s), positive(1.0), "s", kS,
          "No fresh command this long: ExternControl Config = 0");
    t.add("release_repeat_s", POLE_QUAD_MEMBER(L, release_repeat_s), positive(1.0), "s", kS,
          "Spacing of repeated Config = 0 frames");
    t.add("release_repeats", POLE_QUAD_MEMBER(L, release_repeats), closed(1, 20), "-", kS,
          "Config = 0 frames per hand-back");
    t.add("stale_timeout_s", POLE_QUAD_MEMBER(L, stale_timeout_s), positive(10.0), "s", kS,
          "No valid frame this long: the link is stale");
    t.add("query_version", POLE_QUAD_MEMBER(L, query_version), {}, "", kS,
          "Send 'v' after each (re)connection");
    t.add("query_labels", POLE_QUAD_MEMBER(L, query_labels), {}, "", kS,
          "Read the 32 analog labels after connecting (to check the map)");
    return t;
  }();
  return t;
}

const params::Table<BridgeSafetyParams>& bridgeSafetyParamTable() {
  static const params::Table<BridgeSafetyParams> t = [] {
    params::Table<BridgeSafetyParams> t;
    using B = BridgeSafetyParams;
    t.add("preflight_min_battery_v", POLE_QUAD_MEMBER(B, preflight_min_battery_v),
          closed(0.0, 60.0), "V", kS,
          "Enabling external control is refused below this battery voltage (0: no check)");
    t.add("battery_warn_v", POLE_QUAD_MEMBER(B, battery_warn_v), closed(0.0, 60.0), "V", kS,
          "Battery warning (diagnostics WARN, logged) below this voltage");
    t.add("battery_hand_back_v", POLE_QUAD_MEMBER(B, battery_hand_back_v), closed(0.0, 60.0), "V",
          kS, "Latched hand-back to the RC pilot below this voltage (0: never)");
    t.add("battery_hold_s", POLE_QUAD_MEMBER(B, battery_hold_s), closed(0.0, 10.0), "s", kS,
          "A battery level counts when the voltage stays beyond it this long");
    t.add("require_rc_switch", POLE_QUAD_MEMBER(B, require_rc_switch), {}, "", kS,
          "Refuse the enable while the reported RC switch (analog/rc_switch) is off");
    return t;
  }();
  return t;
}

std::vector<std::string> validate(const BridgeSafetyParams& p) {
  std::vector<std::string> e = params::validate(bridgeSafetyParamTable(), p);
  if (p.battery_hand_back_v > 0.0 && !(p.battery_hand_back_v < p.battery_warn_v)) {
    e.push_back("battery_hand_back_v = " + params::formatNumber(p.battery_hand_back_v) +
                " (must be below battery_warn_v = " + params::formatNumber(p.battery_warn_v) + ")");
  }
  if (p.preflight_min_battery_v > 0.0 && !(p.preflight_min_battery_v > p.battery_warn_v)) {
    e.push_back("preflight_min_battery_v = " + params::formatNumber(p.preflight_min_battery_v) +
                " (must exceed battery_warn_v = " + params::formatNumber(p.battery_warn_v) + ")");
  }
  return e;
}

const params::Table<SampleConditionerParams>& sampleConditionerParamTable() {
  static const params::Table<SampleConditionerParams> t = [] {
    params::Table<SampleConditionerParams> t;
    using C = SampleConditionerParams;
    t.add("sonar_rate_hz", POLE_QUAD_MEMBER(C, sonar_rate_hz), closed(0.0, 100.0), "Hz", kS,
          "Sonar republished when it changes or at most this often; 0 = every D frame");
    t.add("max_plausible_angle_rad", POLE_QUAD_MEMBER(C, max_plausible_angle_rad), positive(1.5708),
          "rad", kS, "|nick|, |roll| beyond this: the sample is refused");
    t.add("max_plausible_acc_mps2", POLE_QUAD_MEMBER(C, max_plausible_acc_mps2),
          closed(9.81, 200.0), "m/s^2", kS, "Any acceleration beyond this: the sample is refused");
    return t;
  }();
  return t;
}

bool isStandardBaud(int baud) {
  static const int kRates[] = {1200,    2400,    4800,    9600,    19200,   38400,   57600,
                               115200,  230400,  460800,  500000,  576000,  921600,  1000000,
                               1152000, 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};
  for (int r : kRates) {
    if (baud == r) return true;
  }
  return false;
}

std::vector<std::string> validate(const LinkParams& p) {
  std::vector<std::string> e;
  if (!isStandardBaud(p.baud)) {
    e.push_back("baud = " + std::to_string(p.baud) +
                " (not a serial rate the port accepts: 9600, 19200, 38400, 57600, 115200, ...)");
  }
  for (const std::string& m : params::validate(linkParamTable(), p)) {
    if (m.rfind("baud = ", 0) != 0) e.push_back(m);  // one message for a wrong rate
  }
  return e;
}

std::vector<std::string> validate(const CommandScaling& s) {
  std::vector<std::string> e = params::validate(commandScalingParamTable(), s);
  for (const auto& k :
       {std::make_pair("nick_sign", s.nick_sign), std::make_pair("roll_sign", s.roll_sign),
        std::make_pair("yaw_sign", s.yaw_sign)}) {
    if (k.second >= -1.0 && k.second <= 1.0 && k.second != 1.0 && k.second != -1.0) {
      e.push_back(std::string(k.first) + " = " + params::formatNumber(k.second) +
                  " (must be 1 or -1)");
    }
  }
  if (!(s.gas_min < s.gas_max)) {
    e.push_back("gas_max = " + params::formatNumber(s.gas_max) +
                " (must exceed gas_min = " + params::formatNumber(s.gas_min) + ")");
  }
  return e;
}

std::vector<std::string> validate(const AnalogMap& m) {
  return params::validate(analogMapParamTable(), m);
}

std::vector<std::string> validate(const SampleConditionerParams& p) {
  return params::validate(sampleConditionerParamTable(), p);
}

}  // namespace mikrokopter
}  // namespace pole_quad
