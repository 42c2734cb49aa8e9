// The bridge's safety decisions (bridge_safety.h): each pre-flight check refuses the enable
// with a message naming it, scaling changes are refused in flight and checked always, and the
// battery failsafe warns, then hands back (latched), only after a level has held.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "pole_quad/mikrokopter/bridge_safety.h"
#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/mikrokopter_param_table.h"

using namespace pole_quad::mikrokopter;

namespace {
// Everything a good enable sees: link streaming, a charged 3S pack, no switch reported.
PreflightInputs ready() {
  PreflightInputs in;
  in.port = PortState::kStreaming;
  in.has_voltage = true;
  in.voltage_v = 12.4;
  return in;
}

bool mentions(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}
}  // namespace

TEST(MikroKopterPreflight, PassesWhenEverythingIsReady) {
  const PreflightResult r = preflightCheck(ready(), BridgeSafetyParams());
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.failed_check.empty());
}

TEST(MikroKopterPreflight, EachFailedCheckIsNamed) {
  const BridgeSafetyParams p;
  struct Case {
    const char* what;
    PreflightInputs in;
    const char* check;
    const char* text;
  };
  std::vector<Case> cases;
  PreflightInputs in = ready();
  in.port = PortState::kClosed;  // device missing
  cases.push_back({"port closed", in, "port", "not open"});
  in = ready();
  in.port = PortState::kWaitingForData;  // open, the FC silent
  cases.push_back({"no data yet", in, "link", "waiting for data"});
  in = ready();
  in.port = PortState::kStale;
  cases.push_back({"stale link", in, "link", "stale"});
  in = ready();
  in.has_voltage = false;  // no voltage channel / no sample yet
  cases.push_back({"no voltage", in, "battery", "no battery voltage"});
  in = ready();
  in.voltage_v = 11.0;  // below 11.1 V (3.7 V/cell)
  cases.push_back(
      {"battery low", in, "battery", "11.00 V is below preflight_min_battery_v 11.10 V"});
  in = ready();
  in.has_rc_switch = true;  // the FC reports the pilot's switch, and it is off
  in.rc_switch_on = false;
  cases.push_back({"rc switch off", in, "rc_switch", "switch is off"});
  in = ready();
  in.port = PortState::kClosed;  // several wrong: the first in order is named
  in.voltage_v = 9.0;
  cases.push_back({"port and battery", in, "port", "not open"});
  for (const Case& c : cases) {
    const PreflightResult r = preflightCheck(c.in, p);
    EXPECT_FALSE(r.ok) << c.what;
    EXPECT_EQ(r.failed_check, c.check) << c.what;
    EXPECT_TRUE(mentions(r.message, c.text)) << c.what << ": " << r.message;
    EXPECT_TRUE(mentions(r.message, std::string("'") + c.check + "'")) << r.message;
  }
}

TEST(MikroKopterPreflight, SwitchOnOrNotRequiredAndBatteryChecksOff) {
  BridgeSafetyParams p;
  PreflightInputs in = ready();
  in.has_rc_switch = true;
  in.rc_switch_on = true;
  EXPECT_TRUE(preflightCheck(in, p).ok);
  in.rc_switch_on = false;
  p.require_rc_switch = false;
  EXPECT_TRUE(preflightCheck(in, p).ok);
  // Exactly at the limit passes; just below refuses.
  in = ready();
  in.voltage_v = 11.1;
  EXPECT_TRUE(preflightCheck(in, BridgeSafetyParams()).ok);
  in.voltage_v = 11.09;
  EXPECT_FALSE(preflightCheck(in, BridgeSafetyParams()).ok);
  // With the voltage check off, a latched failsafe still refuses; a missing voltage does not.
  p.preflight_min_battery_v = 0.0;
  in.has_voltage = false;
  EXPECT_TRUE(preflightCheck(in, p).ok);
  in.battery_critical = true;
  const PreflightResult r = preflightCheck(in, p);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_check, "battery");
  // With it on, a pack above the pre-flight limit is enough (the caller resets the failsafe).
  in = ready();
  in.battery_critical = true;
  EXPECT_TRUE(preflightCheck(in, BridgeSafetyParams()).ok);
}

TEST(MikroKopterSafetyParams, DefaultsValidAndLevelsOrdered) {
  EXPECT_TRUE(validate(BridgeSafetyParams()).empty());
  BridgeSafetyParams p;
  p.battery_hand_back_v = 10.6;  // above the warning
  ASSERT_EQ(validate(p).size(), 1u);
  EXPECT_TRUE(mentions(validate(p)[0], "battery_hand_back_v = 10.6"));
  p = BridgeSafetyParams();
  p.preflight_min_battery_v = 10.0;  // below the warning
  ASSERT_EQ(validate(p).size(), 1u);
  EXPECT_TRUE(mentions(validate(p)[0], "preflight_min_battery_v = 10"));
}

TEST(MikroKopterScalingChange, AllowedWhileDisabledRefusedWhileEnabled) {
  const CommandScaling cur;
  CommandScaling req = cur;
  req.nick_units_per_rad = 80.0;
  EXPECT_TRUE(decideScalingChange(cur, req, false).allowed);
  const ScalingDecision d = decideScalingChange(cur, req, true);
  EXPECT_FALSE(d.allowed);
  EXPECT_TRUE(mentions(d.reason, "external control is enabled")) << d.reason;
  EXPECT_TRUE(mentions(d.reason, "nick_units_per_rad 57.14 -> 80")) << d.reason;
  // Each field of the scaling is refused in flight: signs, gains, gas limits, the clamp.
  for (int i = 0; i < 9; ++i) {
    CommandScaling r = cur;
    double* f[] = {&r.nick_units_per_rad,
                   &r.roll_units_per_rad,
                   &r.yaw_units_per_radps,
                   &r.nick_sign,
                   &r.roll_sign,
                   &r.yaw_sign,
                   &r.gas_min,
                   &r.gas_max,
                   &r.max_angle_units};
    *f[i] = i >= 3 && i <= 5 ? -1.0 : (i == 8 ? 100.0 : (i == 7 ? 200.0 : 20.0));
    EXPECT_FALSE(decideScalingChange(cur, r, true).allowed) << "field " << i;
    EXPECT_TRUE(decideScalingChange(cur, r, false).allowed) << "field " << i;
  }
  // Nothing changed (dynamic_reconfigure re-sends the whole config): allowed in flight.
  EXPECT_TRUE(decideScalingChange(cur, cur, true).allowed);
}

TEST(MikroKopterScalingChange, EveryCheckRunsOnEveryChange) {
  const CommandScaling cur;
  struct Case {
    const char* what;
    CommandScaling req;
    const char* text;
  };
  std::vector<Case> cases;
  CommandScaling r = cur;
  r.gas_min = 200.0;  // above gas_max: thrust would run backwards
  r.gas_max = 100.0;
  cases.push_back({"gas_min > gas_max", r, "must exceed gas_min"});
  r = cur;
  r.roll_sign = 0.0;  // the old code mapped 0 to +1
  cases.push_back({"sign 0", r, "roll_sign = 0 (must be 1 or -1)"});
  r = cur;
  r.nick_units_per_rad = 0.0;  // no authority
  cases.push_back({"0 units/rad", r, "nick_units_per_rad"});
  r = cur;
  r.yaw_sign = 0.5;
  cases.push_back({"sign 0.5", r, "yaw_sign = 0.5"});
  for (const Case& c : cases) {
    for (bool enabled : {false, true}) {
      const ScalingDecision d = decideScalingChange(cur, c.req, enabled);
      EXPECT_FALSE(d.allowed) << c.what;
      EXPECT_TRUE(mentions(d.reason, "invalid")) << c.what << ": " << d.reason;
      EXPECT_TRUE(mentions(d.reason, c.text)) << c.what << ": " << d.reason;
    }
  }
}

TEST(MikroKopterBatteryMonitor, WarnsThenHandsBackOnlyAfterTheHold) {
  BatteryMonitor m;  // warn 10.5 V, hand back 10.2 V, hold 1 s
  double t = 0.0;
  for (; t < 2.0; t += 0.01) EXPECT_FALSE(m.update(12.0, t));
  EXPECT_EQ(m.level(), BatteryLevel::kOk);
  // One sagging sample, and 0.9 s below the warning: no level change.
  EXPECT_FALSE(m.update(9.0, t));
  t += 0.01;
  for (const double t0 = t; t < t0 + 0.9; t += 0.01) m.update(10.4, t);
  EXPECT_EQ(m.level(), BatteryLevel::kOk);
  m.update(12.0, t);
  t += 0.01;
  // 1.2 s below the warning: a warning, counted once.
  for (const double t0 = t; t < t0 + 1.2; t += 0.01) EXPECT_FALSE(m.update(10.4, t));
  EXPECT_EQ(m.level(), BatteryLevel::kWarn);
  EXPECT_EQ(m.counters().warnings, 1u);
  // Below the hand-back level: true exactly once, about 1 s after the voltage got there.
  int hand_backs = 0;
  double t_hand_back = -1.0;
  const double t_low = t;
  for (; t < t_low + 3.0; t += 0.01) {
    if (m.update(10.1, t)) {
      ++hand_backs;
      t_hand_back = t;
    }
  }
  EXPECT_EQ(hand_backs, 1);
  EXPECT_NEAR(t_hand_back - t_low, 1.0, 0.011);
  EXPECT_TRUE(m.critical());
  EXPECT_EQ(m.counters().criticals, 1u);
  // Latched: the voltage recovering (load off) does not clear it; reset() does.
  for (const double t0 = t; t < t0 + 2.0; t += 0.01) EXPECT_FALSE(m.update(11.8, t));
  EXPECT_TRUE(m.critical());
  m.reset();
  for (const double t0 = t; t < t0 + 0.1; t += 0.01) m.update(11.8, t);
  EXPECT_EQ(m.level(), BatteryLevel::kOk);
  EXPECT_EQ(m.counters().criticals, 1u);
  EXPECT_EQ(std::string(batteryLevelName(BatteryLevel::kCritical)), "critical (handed back)");
}

TEST(MikroKopterBatteryMonitor, WarningClearsAfterTheHoldAboveAndNaNIsIgnored) {
  BatteryMonitor m;
  double t = 0.0;
  for (; t < 1.5; t += 0.01) m.update(10.4, t);
  EXPECT_EQ(m.level(), BatteryLevel::kWarn);
  for (const double t0 = t; t < t0 + 0.5; t += 0.01) m.update(10.8, t);
  EXPECT_EQ(m.level(), BatteryLevel::kWarn);  // not yet held above
  for (const double t0 = t; t < t0 + 0.6; t += 0.01) m.update(10.8, t);
  EXPECT_EQ(m.level(), BatteryLevel::kOk);
  const uint64_t n = m.counters().samples;
  EXPECT_FALSE(m.update(std::numeric_limits<double>::quiet_NaN(), t));
  EXPECT_EQ(m.counters().samples, n);
}

TEST(MikroKopterRcSwitch, ReadFromTheMappedChannelOnly) {
  AnalogMap map;
  DebugOut d;
  d.analog[20] = 1;
  EXPECT_FALSE(sampleFromDebug(d, map).has_rc_switch);  // stock FC 0.8x: not reported
  map.rc_switch.index = 20;
  FlightCtrlSample s = sampleFromDebug(d, map);
  EXPECT_TRUE(s.has_rc_switch);
  EXPECT_DOUBLE_EQ(s.rc_switch, 1.0);
  s.rc_switch = 0.0;
  EXPECT_EQ(debugFromSample(s, map).analog[20], 0);
}
