#include "pole_quad/mikrokopter/bridge_safety.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "pole_quad/mikrokopter/mikrokopter_param_table.h"
#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace mikrokopter {

namespace {
std::string volts(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.2f V", v);
  return b;
}

PreflightResult fail(const char* check, const std::string& message) {
  PreflightResult r;
  r.ok = false;
  r.failed_check = check;
  r.message = std::string("pre-flight check '") + check + "' failed: " + message;
  return r;
}
}  // namespace

PreflightResult preflightCheck(const PreflightInputs& in, const BridgeSafetyParams& p) {
  if (in.port == PortState::kClosed) return fail("port", "the serial port is not open");
  if (in.port != PortState::kStreaming) {
    return fail("link",
                std::string("the FlightCtrl is not streaming (") + portStateName(in.port) + ")");
  }
  if (p.preflight_min_battery_v > 0.0) {
    if (!in.has_voltage) {
      return fail("battery",
                  "no battery voltage from the FlightCtrl (analog/voltage); "
                  "preflight_min_battery_v 0 disables the check");
    }
    if (!(in.voltage_v >= p.preflight_min_battery_v)) {
      return fail("battery", volts(in.voltage_v) + " is below preflight_min_battery_v " +
                                 volts(p.preflight_min_battery_v));
    }
  } else if (in.battery_critical) {
    // Without the voltage check the failsafe's latch is the only word on the battery. With
    // it, a voltage back above preflight_min_battery_v (above the warning, by validate) is a
    // recovered or new pack: the caller resets the failsafe on enabling.
    return fail("battery", "the battery failsafe handed back (below battery_hand_back_v " +
                               volts(p.battery_hand_back_v) + ")");
  }
  if (p.require_rc_switch && in.has_rc_switch && !in.rc_switch_on) {
    return fail("rc_switch", "the pilot's external-control switch is off");
  }
  PreflightResult r;
  r.ok = true;
  r.message = "pre-flight checks passed";
  return r;
}

ScalingDecision decideScalingChange(const CommandScaling& cur, const CommandScaling& req,
                                    bool enabled) {
  ScalingDecision d;
  const std::vector<std::string> errors = validate(req);
  std::string changed;
  const std::pair<const char*, std::pair<double, double>> fields[] = {
      {"nick_units_per_rad", {cur.nick_units_per_rad, req.nick_units_per_rad}},
      {"roll_units_per_rad", {cur.roll_units_per_rad, req.roll_units_per_rad}},
      {"yaw_units_per_radps", {cur.yaw_units_per_radps, req.yaw_units_per_radps}},
      {"nick_sign", {cur.nick_sign, req.nick_sign}},
      {"roll_sign", {cur.roll_sign, req.roll_sign}},
      {"yaw_sign", {cur.yaw_sign, req.yaw_sign}},
      {"gas_min", {cur.gas_min, req.gas_min}},
      {"gas_max", {cur.gas_max, req.gas_max}},
      {"max_angle_units", {cur.max_angle_units, req.max_angle_units}}};
  for (const auto& f : fields) {
    if (f.second.first == f.second.second) continue;
    if (!changed.empty()) changed += ", ";
    changed += std::string(f.first) + " " + params::formatNumber(f.second.first) + " -> " +
               params::formatNumber(f.second.second);
  }
  if (!errors.empty()) {
    d.reason = "invalid:";
    for (const std::string& e : errors) d.reason += " " + e + ";";
    d.reason.pop_back();
    return d;
  }
  if (enabled && !changed.empty()) {
    d.reason = "external control is enabled (disable it first): " + changed;
    return d;
  }
  d.allowed = true;
  return d;
}

const char* batteryLevelName(BatteryLevel l) {
  static constexpr std::array kNames = {"unknown", "ok", "low (warning)", "critical (handed back)"};
  static_assert(kNames.size() == util::enumCount(BatteryLevel::kCritical), "a name per enumerator");
  return util::enumName(l, kNames);
}

bool BatteryMonitor::update(double v, double t) {
  if (!std::isfinite(v)) return false;
  ++counters_.samples;
  auto held = [&](double& since, bool cond) {
    if (!cond) {
      since = -1.0;
      return false;
    }
    if (since < 0.0) since = t;
    return t - since >= params_.battery_hold_s;
  };
  const bool crit = held(below_critical_since_, v < params_.battery_hand_back_v);
  const bool warn = held(below_warn_since_, v < params_.battery_warn_v);
  const bool fine = held(above_warn_since_, v >= params_.battery_warn_v);
  if (level_ == BatteryLevel::kCritical) return false;  // latched until reset()
  if (crit) {
    level_ = BatteryLevel::kCritical;
    ++counters_.criticals;
    return true;
  }
  if (warn) {
    if (level_ != BatteryLevel::kWarn) ++counters_.warnings;
    level_ = BatteryLevel::kWarn;
  } else if (level_ == BatteryLevel::kUnknown || (level_ == BatteryLevel::kWarn && fine)) {
    level_ = v >= params_.battery_warn_v ? BatteryLevel::kOk : level_;
  }
  return false;
}

void BatteryMonitor::reset() {
  level_ = BatteryLevel::kUnknown;
  below_warn_since_ = below_critical_since_ = above_warn_since_ = -1.0;
}

}  // namespace mikrokopter
}  // namespace pole_quad
