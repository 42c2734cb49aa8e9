#include "pole_quad/control/servo_cycle.h"

#include <array>
#include <cmath>
#include <sstream>

#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace control {

const char* estimateRefusalName(EstimateRefusal r) {
  static constexpr std::array kNames = {"none", "non_finite", "out_of_order", "stale"};
  static_assert(kNames.size() == util::enumCount(EstimateRefusal::kStale), "a name per enumerator");
  return util::enumName(r, kNames);
}

const char* handBackReasonName(HandBackReason r) {
  static constexpr std::array kNames = {"none", "lost_vision", "keep_out", "refused_estimates",
                                        "enable_expired"};
  static_assert(kNames.size() == util::enumCount(HandBackReason::kEnableExpired),
                "a name per enumerator");
  return util::enumName(r, kNames);
}

ServoCycle::ServoCycle(const ServoCycleParams& cycle, const ServoParams& servo,
                       const JoystickParams& joystick)
    : params_(cycle), controller_(servo), joystick_(joystick), keep_out_(servo.keep_out) {}

void ServoCycle::setServoParams(const ServoParams& p) {
  controller_.setParams(p);
  keep_out_.setParams(p.keep_out);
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
    res.enable = enable(true, now_s);  // the pad's Start: the enable timeout, no pre-flight
  } else if (r.request == JoystickRequest::kDisable && controller_.enabled()) {
    res.enable = enable(false, now_s);
  }
  return res;
}

std::string ServoCycle::preflightRefusal(double now_s) const {
  std::ostringstream o;
  o.precision(3);
  if (!have_horizontal_ || !(now_s - horizontal_rx_s_ <= params_.preflight_max_age_s)) {
    o << "estimate_fresh: no horizontal estimate within preflight_max_age_s = "
      << params_.preflight_max_age_s << " s";
    return o.str();
  }
  if (!have_altitude_ ||
      !(std::fabs(horizontal_.stamp_s - altitude_.stamp_s) <= params_.altitude_timeout_s)) {
    o << "estimate_fresh: no altitude estimate within altitude_timeout_s = "
      << params_.altitude_timeout_s << " s of the horizontal one";
    return o.str();
  }
  const ServoParams& p = controller_.params();
  const double range = horizontal_.position_m.norm();
  if (!(horizontal_.position_m.allFinite() && horizontal_.velocity_mps.allFinite()) ||
      !(range >= p.envelope.min_standoff_m - 0.1 && range <= p.envelope.max_standoff_m + 0.5)) {
    o << "estimate_consistent: range " << range << " m outside the envelope "
      << p.envelope.min_standoff_m << ".." << p.envelope.max_standoff_m << " m";
    return o.str();
  }
  if (!have_edges_ || !keep_out_.edgesFresh(horizontal_.stamp_s)) {
    o << "tracking: no tracked pole edges within keep_out/lines_timeout_s = "
      << p.keep_out.lines_timeout_s << " s of the horizontal estimate";
    return o.str();
  }
  const double d = keep_out_.edgesRange() - range;
  const double limit = p.keep_out.max_disagreement_m + p.keep_out.max_disagreement_ratio * range;
  if (p.keep_out.enabled && !(std::fabs(d) <= limit)) {
    o << "estimate_consistent: the edges' range " << keep_out_.edgesRange()
      << " m and the filter's " << range << " m differ by more than " << limit << " m";
    return o.str();
  }
  return "";
}

EnableResult ServoCycle::enableChecked(bool on, double now_s) {
  if (on && params_.preflight_checks) {
    const std::string why = preflightRefusal(now_s);
    if (!why.empty()) {
      ++counters_.enables_refused;
      EnableResult res;
      res.on = controller_.enabled();
      res.refused = why;
      return res;
    }
  }
  return enable(on, now_s);
}

void ServoCycle::onEdges(double stamp_s, bool valid,
                         const std::array<geometry::ImageLine, 2>& lines) {
  if (!valid) {
    keep_out_.onLost(stamp_s);
    return;
  }
  if (keep_out_.onEdges(stamp_s, lines)) have_edges_ = true;
}

EnableResult ServoCycle::enable(bool on, double now_s) {
  EnableResult res;
  res.applied = true;
  res.on = on;
  const bool fresh_start = on && (!controller_.enabled() || controller_.handBackLatched());
  controller_.enable(on);
  if (fresh_start) {
    enable_rx_s_ = now_s;
    fix_since_enable_ = false;
    refused_in_row_ = 0;
    hand_back_reason_ = HandBackReason::kNone;
    last_breach_ = KeepOutBreach::kNone;
  }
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
  EstimateRefusal why = EstimateRefusal::kNone;
  if (!std::isfinite(h.stamp_s)) {
    why = EstimateRefusal::kNonFinite;
    ++counters_.estimates_refused_non_finite;
  } else if (have_horizontal_ && h.stamp_s <= horizontal_.stamp_s) {
    why = EstimateRefusal::kOutOfOrder;
    ++counters_.estimates_refused_order;
  } else if (!(std::fabs(now_s - h.stamp_s) <= params_.max_estimate_age_s)) {
    why = EstimateRefusal::kStale;
    ++counters_.estimates_refused_stale;
  }
  if (why != EstimateRefusal::kNone) {
    last_refusal_ = why;
    ++refused_in_row_;
    if (controller_.enabled() && !controller_.handBackLatched() &&
        refused_in_row_ >= params_.max_refused_estimates) {
      t.run = true;
      t.refused_latch = true;
      t.stamp_s = last_cycle_stamp_s_;
    }
    return t;
  }
  refused_in_row_ = 0;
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

bool ServoCycle::expiredAt(double now_s) const {
  return controller_.enabled() && !fix_since_enable_ && std::isfinite(enable_rx_s_) &&
         !controller_.handBackLatched() && now_s - enable_rx_s_ >= params_.enable_timeout_s;
}

CycleTrigger ServoCycle::watchdog(double now_s) {
  CycleTrigger t;
  if (expiredAt(now_s)) {
    t.run = true;
    t.expire = true;
    t.stamp_s = last_cycle_stamp_s_;
    return t;
  }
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
  if (controller_.enabled() && !std::isfinite(enable_rx_s_)) enable_rx_s_ = now_s;
  if (trigger.vision_fix && controller_.enabled()) fix_since_enable_ = true;
  if (trigger.expire || expiredAt(now_s)) {
    // Enabled long ago and never saw the pole: taking control at a fix minutes later would
    // surprise the pilot. One invalid command (the release), then disabled.
    ++counters_.enable_expiries;
    const EnableResult off = enable(false, now_s);
    hand_back_reason_ = HandBackReason::kEnableExpired;
    res.expired = true;
    res.publish = true;
    res.command.valid = false;
    res.command.mode = ServoMode::kIdle;
    res.mode = off.mode;
    return res;
  }
  if (trigger.refused_latch) {
    if (!controller_.enabled()) return res;
    ++counters_.refused_hand_backs;
    controller_.latchHandBack();
    hand_back_reason_ = HandBackReason::kRefusedEstimates;
    res.command.valid = false;
    res.command.mode = ServoMode::kHandedBack;
    res.mode = noteMode(ServoMode::kHandedBack);
    res.publish = true;
    return res;
  }
  if (have_cycle_ && trigger.stamp_s < last_cycle_stamp_s_) {
    // A horizontal estimate older than the watchdog's last altitude-stamped cycle: running it
    // would step the control law backwards. Nothing is sent; the last command holds.
    ++counters_.cycles_held;
    res.held = true;
    return res;
  }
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
  const ServoInput in = input(trigger.stamp_s, trigger.vision_fix);
  if (controller_.enabled() && !controller_.handBackLatched()) {
    const double filter_range = in.position_m.allFinite() ? in.position_m.norm() : std::nan("");
    res.breach = keep_out_.check(trigger.stamp_s, filter_range);
    if (res.breach != KeepOutBreach::kNone) {
      ++counters_.keep_out_hand_backs;
      last_breach_ = res.breach;
      hand_back_reason_ = HandBackReason::kKeepOut;
      controller_.latchHandBack();
    }
  }
  const std::uint64_t hand_backs = controller_.handBacks();
  const std::uint64_t near_keep_out = controller_.holdHandBacksNearKeepOut();
  res.command = controller_.update(in);
  if (controller_.holdHandBacksNearKeepOut() > near_keep_out) {
    hand_back_reason_ = HandBackReason::kKeepOut;  // blind inside min_range_m + the margin
    ++counters_.keep_out_hand_backs;
  } else if (controller_.handBacks() > hand_backs) {
    hand_back_reason_ = HandBackReason::kLostVision;
  }
  have_cycle_ = true;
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
