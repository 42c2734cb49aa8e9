#include "pole_quad/control/servo_cycle.h"

#include <cmath>

namespace pole_quad {
namespace control {

ServoCycle::ServoCycle(const ServoCycleParams& cycle, const ServoParams& servo,
                       const JoystickParams& joystick)
    : params_(cycle), controller_(servo), joystick_(joystick) {}

void ServoCycle::setServoParams(const ServoParams& p) {
  controller_.setParams(p);
  params_pending_ = false;
}

void ServoCycle::setServoParamsAtNextCycle(const ServoParams& p) {
  pending_params_ = p;
  params_pending_ = true;
}

SetpointOutcome ServoCycle::onSetpoint(const Setpoint& sp) {
  if (joystick_mode_) {
    ++counters_.setpoints_ignored_joystick;
    return SetpointOutcome::kIgnoredJoystick;
  }
  return controller_.setSetpoint(sp) ? SetpointOutcome::kClipped : SetpointOutcome::kAccepted;
}

ServoCycle::JoyResult ServoCycle::onJoy(const std::vector<float>& axes,
                                        const std::vector<int>& buttons, double now_s) {
  JoyResult res;
  const JoystickMapping::Result r = joystick_.onJoy(axes, buttons, now_s);
  res.rejection = r.rejection;
  if (r.rejection != JoystickRejection::kNone) return res;
  if (!joystick_mode_ || !joystick_buttons_enable_) return res;
  // Start also takes the vehicle back after a latched hand-back.
  if (r.request == JoystickRequest::kEnable &&
      (!controller_.enabled() || controller_.handBackLatched())) {
    res.enable = enable(true);
  } else if (r.request == JoystickRequest::kDisable && controller_.enabled()) {
    res.enable = enable(false);
  }
  return res;
}

EnableResult ServoCycle::enable(bool on) {
  EnableResult res;
  res.applied = true;
  res.on = on;
  controller_.enable(on);
  if (!on) {
    // Hand back at once rather than waiting for the bridge's command watchdog.
    res.send_release = true;
    res.release_stamp_s = last_cycle_stamp_s_;
    res.mode = noteMode(ServoMode::kIdle);
  }
  return res;
}

CycleTrigger ServoCycle::onHorizontal(const HorizontalEstimate& h, double now_s) {
  CycleTrigger t;
  t.run = true;
  t.stamp_s = h.stamp_s;
  t.vision_fix = have_horizontal_ && h.updates > horizontal_.updates;
  horizontal_ = h;
  have_horizontal_ = true;
  horizontal_rx_s_ = now_s;
  return t;
}

void ServoCycle::onAltitude(const AltitudeEstimate& a) {
  altitude_ = a;
  have_altitude_ = true;
}

bool ServoCycle::onBattery(double voltage_v) {
  if (!(std::isfinite(voltage_v) && voltage_v > 0.0)) {
    ++counters_.batteries_refused;
    return false;
  }
  battery_v_ = voltage_v;
  return true;
}

CycleTrigger ServoCycle::watchdog(double now_s) {
  CycleTrigger t;
  if (!controller_.enabled() || !have_altitude_) return t;
  if (have_horizontal_ && now_s - horizontal_rx_s_ < params_.horizontal_timeout_s) return t;
  if (altitude_.stamp_s <= last_cycle_stamp_s_) return t;  // nothing new to act on
  t.run = true;
  t.stamp_s = altitude_.stamp_s;
  t.vision_fix = false;
  t.watchdog = true;
  return t;
}

ServoInput ServoCycle::input(double stamp_s, bool vision_fix) const {
  ServoInput in;
  in.stamp_s = stamp_s;
  in.horizontal_valid = vision_fix;
  if (have_horizontal_) {
    in.position_m = horizontal_.position_m;
    in.velocity_mps = horizontal_.velocity_mps;
    // A horizontal estimate older than the timeout is not used even between fixes.
    if (std::fabs(stamp_s - horizontal_.stamp_s) > params_.horizontal_timeout_s) {
      in.position_m.setConstant(std::nan(""));
    }
  } else {
    in.position_m.setConstant(std::nan(""));
  }
  if (have_altitude_ && std::fabs(stamp_s - altitude_.stamp_s) <= params_.altitude_timeout_s) {
    in.altitude_valid = true;
    in.height_m = -altitude_.z_m;
    in.climb_rate_mps = -altitude_.vz_mps;
  }
  in.battery_voltage_v = battery_v_;
  return in;
}

CycleResult ServoCycle::cycle(const CycleTrigger& trigger, double now_s) {
  CycleResult res;
  if (!trigger.run) return res;
  if (params_pending_) setServoParams(pending_params_);
  {
    // The pad moves the set-point; the controller clips it into the envelope (and the mapping
    // integrates from the clipped value, so nothing winds up behind the clip). The mapping's
    // clock runs every cycle; its motion applies only in joystick mode, enabled.
    const Setpoint sp = joystick_.step(controller_.setpoint(), now_s);
    if (joystick_mode_ && controller_.enabled()) controller_.setSetpoint(sp);
  }
  ++counters_.cycles;
  if (trigger.watchdog) ++counters_.watchdog_cycles;
  res.command = controller_.update(input(trigger.stamp_s, trigger.vision_fix));
  last_cycle_stamp_s_ = trigger.stamp_s;
  res.mode = noteMode(res.command.mode);
  res.publish = controller_.enabled();
  if (res.publish) ++counters_.commands;
  return res;
}

ModeChange ServoCycle::noteMode(ServoMode m) {
  ModeChange c;
  c.from = mode_;
  c.to = m;
  if (m == mode_) return c;
  c.changed = true;
  ++counters_.transitions;
  mode_ = m;
  return c;
}

}  // namespace control
}  // namespace pole_quad
