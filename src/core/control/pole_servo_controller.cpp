#include "pole_quad/control/pole_servo_controller.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "pole_quad/control/hover_thrust_model.h"
#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace control {

const char* servoModeName(ServoMode m) {
  static constexpr std::array kNames = {"idle", "servoing", "hold_level", "handed_back"};
  static_assert(kNames.size() == util::enumCount(ServoMode::kHandedBack), "a name per enumerator");
  return util::enumName(m, kNames);
}

PoleServoController::PoleServoController(const ServoParams& params)
    : params_(params), from_(gainsOf(params)), active_(from_) {
  applyGains();
  setSetpoint(setpoint_);
  clipped_setpoints_ = 0;
}

PoleServoController::Gains PoleServoController::gainsOf(const ServoParams& p) {
  Gains g;
  g.position_kp = p.horizontal.position_kp;
  g.position_ki = p.horizontal.position_ki;
  g.velocity_kp = p.horizontal.velocity_kp;
  g.altitude_kp = p.altitude.kp;
  g.altitude_ki = p.altitude.ki;
  g.altitude_kd = p.altitude.kd;
  return g;
}

void PoleServoController::setParams(const ServoParams& params) {
  params_ = params;
  // A transition only matters while commands flow; idle, the new gains simply apply.
  const bool blend = enabled_ && have_time_ && std::isfinite(params.gain_transition_s) &&
                     params.gain_transition_s > 0.0;
  if (blend) {
    from_ = active_;
    blend_ = 0.0;
  } else {
    from_ = active_ = gainsOf(params_);
    blend_ = 1.0;
  }
  applyGains();
  setSetpoint(setpoint_);
}

void PoleServoController::applyGains() {
  const HorizontalControlParams& h = params_.horizontal;
  PiController::Gains pg;
  pg.kp = active_.position_kp;
  pg.ki = active_.position_ki;
  pg.output_limit = h.max_velocity_mps;
  pg.integral_limit = h.position_integral_limit_mps;
  for (auto& c : position_) c.setGains(pg);
  const AltitudeControlParams& a = params_.altitude;
  PiController::Gains ag;
  ag.kp = active_.altitude_kp;
  ag.ki = active_.altitude_ki;
  ag.kd = active_.altitude_kd;
  ag.output_limit = 1.0;
  ag.integral_limit = a.integral_limit;
  altitude_.setGains(ag);
}

void PoleServoController::enable(bool on) {
  if (on && (!enabled_ || mode_ == ServoMode::kHandedBack)) {
    from_ = active_ = gainsOf(params_);  // a fresh start: no transition pending
    blend_ = 1.0;
    applyGains();
    for (auto& c : position_) c.reset(0.0);
    altitude_.reset(0.0);
    have_time_ = false;
    last_vision_stamp_ = -1e9;
    have_height_ref_ = false;  // the reference starts from the height at the first cycle
    have_ref_ = false;         // ... and the horizontal one from the first servoing estimate
    mode_ = ServoMode::kIdle;
    commanded_ = false;
    latched_ = false;
    last_cmd_ = ServoCommand();
  }
  enabled_ = on;
  if (!on) mode_ = ServoMode::kIdle;
}

void PoleServoController::latchHandBack() {
  if (!enabled_) return;
  if (mode_ != ServoMode::kHandedBack && commanded_) ++hand_backs_;
  mode_ = ServoMode::kHandedBack;
  latched_ = true;
  braking_ = false;
  last_cmd_ = ServoCommand();
  last_cmd_.mode = mode_;
}

bool PoleServoController::setSetpoint(const Setpoint& sp_in) {
  Setpoint sp = sp_in;
  const SafetyEnvelopeParams& e = params_.envelope;
  bool clipped = false;
  if (!std::isfinite(sp.x_m) || !std::isfinite(sp.y_m) || !std::isfinite(sp.height_m)) {
    ++clipped_setpoints_;
    return true;  // refused: keep the previous set-point
  }
  const double r = std::hypot(sp.x_m, sp.y_m);
  if (r < e.min_standoff_m || r > e.max_standoff_m) {
    const double target = std::max(e.min_standoff_m, std::min(e.max_standoff_m, r));
    // On the axis itself the direction is undefined: back off along -x, facing the pole.
    const double ux = r > 1e-9 ? sp.x_m / r : -1.0, uy = r > 1e-9 ? sp.y_m / r : 0.0;
    sp.x_m = target * ux;
    sp.y_m = target * uy;
    clipped = true;
  }
  if (sp.height_m < e.min_height_m || sp.height_m > e.max_height_m) {
    sp.height_m = std::max(e.min_height_m, std::min(e.max_height_m, sp.height_m));
    clipped = true;
  }
  setpoint_ = sp;
  if (clipped) ++clipped_setpoints_;
  return clipped;
}

double PoleServoController::altitudeThrust(const ServoInput& in, double dt) {
  const double hover = hoverThrust(params_.hover, in.battery_voltage_v);
  const double max_rate = params_.altitude.max_climb_rate_mps;
  double ref_accel = 0.0;
  const double max_accel = params_.altitude.max_climb_accel_mps2;
  if (max_rate <= 0.0) {
    height_ref_m_ = setpoint_.height_m;
    height_ref_rate_ = 0.0;
  } else {
    if (!have_height_ref_) {  // bumpless: from where it is, at rest
      height_ref_m_ = in.height_m;
      height_ref_rate_ = 0.0;
    }
    // A trapezoidal profile: the reference's rate changes by at most max_accel, is at most
    // max_rate, and is slow enough to stop at the set-point with max_accel.
    const double h = std::max(0.0, dt);
    const double to_go = setpoint_.height_m - height_ref_m_;
    const double target =
        std::copysign(std::min(max_rate, std::sqrt(2.0 * max_accel * std::abs(to_go))), to_go);
    const double dv = max_accel * h;
    const double rate_before = height_ref_rate_;
    height_ref_rate_ += std::max(-dv, std::min(dv, target - height_ref_rate_));
    ref_accel = h > 0.0 ? (height_ref_rate_ - rate_before) / h : 0.0;
    const double move = height_ref_rate_ * h;
    // Arrived when this step would reach or pass the set-point in its direction; moving away
    // (the set-point changed behind a moving reference), it brakes at max_accel and returns.
    const bool toward = (move > 0.0) == (to_go > 0.0);
    if (toward && std::abs(move) >= std::abs(to_go)) {
      height_ref_m_ = setpoint_.height_m;
      height_ref_rate_ = 0.0;
    } else {
      height_ref_m_ += move;
    }
  }
  have_height_ref_ = true;
  const double ref_rate = height_ref_rate_;
  // The derivative acts on (reference rate - climb rate): climbing at the ramp's rate is
  // not damped as if it were an error.
  const double u = altitude_.update(height_ref_m_ - in.height_m, in.climb_rate_mps - ref_rate, dt);
  // The reference's acceleration fed forward: hover thrust balances g, so a fraction a / g
  // more of it accelerates the vehicle at a.
  const double feedforward = hover * ref_accel / params_.horizontal.gravity_mps2;
  return std::max(params_.altitude.min_thrust,
                  std::min(params_.altitude.max_thrust, hover + feedforward + u));
}

ServoCommand PoleServoController::update(const ServoInput& in) {
  ServoCommand cmd;
  if (!enabled_) {
    mode_ = ServoMode::kIdle;
    cmd.mode = mode_;
    return cmd;
  }
  const double dt = have_time_ ? in.stamp_s - last_stamp_ : 0.0;
  if (!std::isfinite(in.stamp_s) || (have_time_ && dt < 0.0)) {
    // Out of order: the previous command again. An invalid one here would be a one-cycle
    // hand-back without a mode change (the bridge's Config = 0 blip).
    ++out_of_order_;
    ServoCommand again = last_cmd_;
    again.mode = mode_;
    return again;
  }
  have_time_ = true;
  last_stamp_ = in.stamp_s;
  if (blend_ < 1.0 && dt > 0.0) {
    blend_ = std::min(1.0, blend_ + dt / params_.gain_transition_s);
    const Gains to = gainsOf(params_);
    const auto mix = [this](double a, double b) { return a + blend_ * (b - a); };
    active_.position_kp = mix(from_.position_kp, to.position_kp);
    active_.position_ki = mix(from_.position_ki, to.position_ki);
    active_.velocity_kp = mix(from_.velocity_kp, to.velocity_kp);
    active_.altitude_kp = mix(from_.altitude_kp, to.altitude_kp);
    active_.altitude_ki = mix(from_.altitude_ki, to.altitude_ki);
    active_.altitude_kd = mix(from_.altitude_kd, to.altitude_kd);
    if (blend_ >= 1.0) active_ = to;  // exactly the new gains, no rounding left
    applyGains();
  }

  // A fresh vision fix renews the horizontal estimate; between fixes the EKF's IMU-driven
  // prediction is used for up to lost_hold_after_s, never a non-finite one.
  const bool estimate_finite = in.position_m.allFinite() && in.velocity_mps.allFinite();
  const bool altitude_ok =
      in.altitude_valid && std::isfinite(in.height_m) && std::isfinite(in.climb_rate_mps);
  if (in.horizontal_valid && estimate_finite) last_vision_stamp_ = in.stamp_s;
  const double lost_for = in.stamp_s - last_vision_stamp_;

  braking_ = false;
  if (latched_) {
    cmd.mode = mode_;  // the pilot keeps the vehicle until enable(true)
    last_cmd_ = cmd;
    return cmd;
  }
  const double range = estimate_finite ? in.position_m.norm() : std::nan("");
  const KeepOutParams& k = params_.keep_out;
  // Blind near the keep-out the pilot flies, not a controller on a coasted estimate.
  const bool blind = !estimate_finite || lost_for > params_.lost_hold_after_s;
  const bool near_keep_out = k.enabled && blind && commanded_ && std::isfinite(range) &&
                             range < k.min_range_m + k.hold_handback_margin_m;
  if (near_keep_out && mode_ != ServoMode::kHandedBack) {
    ++hold_near_keep_out_;
    ++hand_backs_;
    latched_ = true;
    mode_ = ServoMode::kHandedBack;
  } else if (!altitude_ok || lost_for > params_.lost_handback_after_s) {
    if (mode_ != ServoMode::kHandedBack && commanded_) {
      ++hand_backs_;
      latched_ = !params_.resume_after_hand_back;
    }
    mode_ = ServoMode::kHandedBack;
  } else if (!estimate_finite || lost_for > params_.lost_hold_after_s) {
    mode_ = ServoMode::kHoldLevel;
  } else {
    if (mode_ != ServoMode::kServoing) {
      for (auto& c : position_) c.reset(0.0);  // fresh start on the new estimate
      have_ref_ = false;
    }
    mode_ = ServoMode::kServoing;
  }
  cmd.mode = mode_;
  if (mode_ == ServoMode::kHandedBack) {
    last_cmd_ = cmd;
    return cmd;
  }

  cmd.valid = true;
  commanded_ = true;
  cmd.thrust = altitudeThrust(in, dt);
  if (mode_ == ServoMode::kHoldLevel) {
    // Brake first: the inner loop on the EKF's IMU-coasted velocity with a zero set-point, for
    // a bounded time (the coasted velocity drifts), and only on a fresh estimate. Then level.
    const double braking_for = lost_for - params_.lost_hold_after_s;
    if (estimate_finite && braking_for <= params_.brake_on_loss_s && params_.brake_on_loss_s > 0) {
      braking_ = true;
      ++braking_cycles_;
      tilt(Eigen::Vector2d::Zero(), in.velocity_mps, &cmd);
    }
    last_cmd_ = cmd;
    return cmd;  // level attitude (after braking), altitude held
  }

  moveReference(in.position_m, dt);
  Eigen::Vector2d v_sp;
  for (int i = 0; i < 2; ++i) {
    // Outer PI: position error -> velocity set-point, the reference's rate fed forward; inner
    // P: velocity error -> accel.
    v_sp[i] = dt > 0.0
                  ? position_[i].update(ref_m_[i] - in.position_m[i], 0.0, dt, ref_rate_mps_[i])
                  : position_[i].lastOutput();
  }
  tilt(v_sp, in.velocity_mps, &cmd);
  last_cmd_ = cmd;
  return cmd;
}

void PoleServoController::moveReference(const Eigen::Vector2d& position_m, double dt) {
  const HorizontalControlParams& hp = params_.horizontal;
  const Eigen::Vector2d target(setpoint_.x_m, setpoint_.y_m);
  const double max_rate = hp.reference_speed_ratio * hp.max_velocity_mps;
  if (!(max_rate > 0.0)) {
    ref_m_ = target;
    ref_rate_mps_.setZero();
    have_ref_ = true;
    return;
  }
  if (!have_ref_) {  // bumpless: from where it is, at rest
    ref_m_ = position_m;
    ref_rate_mps_.setZero();
    have_ref_ = true;
  }
  // Each axis as the velocity set-point's limit, per axis: towards the set-point at max_rate at
  // once, as the set-point step did at the full limit (the inner loop takes that step), and
  // braking at reference_decel_mps2 to stop on it. A set-point moved behind the reference turns
  // it at once: the velocity set-point stays within the limit.
  const double h = std::max(0.0, dt);
  for (int i = 0; i < 2; ++i) {
    const double to_go = target[i] - ref_m_[i];
    const double speed =
        std::min(max_rate, std::sqrt(2.0 * hp.reference_decel_mps2 * std::abs(to_go)));
    if (speed * h >= std::abs(to_go)) {
      ref_m_[i] = target[i];
      ref_rate_mps_[i] = 0.0;
    } else {
      ref_rate_mps_[i] = std::copysign(speed, to_go);
      ref_m_[i] += ref_rate_mps_[i] * h;
    }
  }
}

void PoleServoController::tilt(const Eigen::Vector2d& v_sp, const Eigen::Vector2d& v,
                               ServoCommand* out) const {
  ServoCommand& cmd = *out;
  const HorizontalControlParams& h = params_.horizontal;
  cmd.velocity_setpoint_mps = v_sp;
  Eigen::Vector2d accel = active_.velocity_kp * (v_sp - v);
  const double norm = accel.norm();
  if (norm > h.max_accel_mps2) accel *= h.max_accel_mps2 / norm;
  // Small-angle thrust tilt in the paper's frames (WRB = Rx(roll) Ry(pitch) Rz(yaw)):
  // a_x = -g sin(pitch), a_y = g sin(roll) cos(pitch).
  const double g = h.gravity_mps2;
  cmd.pitch_rad = std::max(-h.max_tilt_rad, std::min(h.max_tilt_rad, -std::asin(accel.x() / g)));
  cmd.roll_rad = std::max(
      -h.max_tilt_rad,
      std::min(
          h.max_tilt_rad,
          std::asin(std::max(-1.0, std::min(1.0, accel.y() / (g * std::cos(cmd.pitch_rad)))))));
}

}  // namespace control
}  // namespace pole_quad
