// The bridge's safety decisions, ROS-free and clock-free: the pre-flight checks behind the
// enable service, the refusal of command-scaling changes while external control is enabled,
// and the battery failsafe (warn below one voltage, latched hand-back below another).
#pragma once

#include <cstdint>
#include <string>

#include "pole_quad/mikrokopter/link_state.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"

namespace pole_quad {
namespace mikrokopter {

// What the bridge knows when the operator asks to enable external control.
struct PreflightInputs {
  PortState port = PortState::kClosed;
  bool has_voltage = false;       // a voltage sample has arrived (the map has a voltage channel)
  double voltage_v = 0.0;         // the latest one
  bool battery_critical = false;  // the failsafe's level (BatteryMonitor::critical())
  bool has_rc_switch = false;     // the FlightCtrl reports the switch (analog/rc_switch)
  bool rc_switch_on = false;
};

struct PreflightResult {
  bool ok = false;
  std::string failed_check;  // "port", "link", "battery", "rc_switch"; empty when ok
  std::string message;       // names the failed check and the values
};

// The checks in order (the first failure is reported): port open, link streaming, battery at
// or above preflight_min_battery_v (with that check off: the failsafe not critical), the RC
// switch on where it is reported and require_rc_switch. On success the caller enables and
// resets the BatteryMonitor.
PreflightResult preflightCheck(const PreflightInputs& in, const BridgeSafetyParams& p);

struct ScalingDecision {
  bool allowed = false;
  std::string reason;  // why refused: the failed checks, or the fields changed in flight
};

// A reconfigure of the command scaling: every check of validate(CommandScaling) (ranges, signs
// of 1 or -1, gas_min below gas_max) always; while external control is enabled any change at
// all is refused (a sign flip or a new gain mid-flight changes the loop the controller closes).
ScalingDecision decideScalingChange(const CommandScaling& current, const CommandScaling& requested,
                                    bool external_control_enabled);

enum class BatteryLevel { kUnknown, kOk, kWarn, kCritical };
const char* batteryLevelName(BatteryLevel l);

struct BatteryCounters {
  uint64_t samples = 0;
  uint64_t warnings = 0;   // entries into kWarn
  uint64_t criticals = 0;  // entries into kCritical (each a hand-back request)
};

// The battery failsafe. A level is entered when the voltage stays below it battery_hold_s;
// kWarn leaves when the voltage stays above battery_warn_v as long; kCritical is latched until
// reset() (the operator's enable, after the pre-flight battery check).
class BatteryMonitor {
 public:
  explicit BatteryMonitor(const BridgeSafetyParams& p = BridgeSafetyParams()) : params_(p) {}
  void setParams(const BridgeSafetyParams& p) { params_ = p; }
  // A voltage sample; returns true once, when kCritical is entered (hand back now).
  bool update(double voltage_v, double t_s);
  void reset();
  BatteryLevel level() const { return level_; }
  bool critical() const { return level_ == BatteryLevel::kCritical; }
  const BatteryCounters& counters() const { return counters_; }

 private:
  BridgeSafetyParams params_;
  BatteryLevel level_ = BatteryLevel::kUnknown;
  double below_warn_since_ = -1.0, below_critical_since_ = -1.0, above_warn_since_ = -1.0;
  BatteryCounters counters_;
};

}  // namespace mikrokopter
}  // namespace pole_quad
