#include "pole_quad/control/joystick_mapping.h"
#include "pole_quad/util/enum_name.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pole_quad {
namespace control {

const char* joystickRejectionName(JoystickRejection r) {
  static constexpr std::array kNames = {"none", "too_few_axes", "too_few_buttons", "non_finite",
                                        "out_of_order"};
  static_assert(kNames.size() == util::enumCount(JoystickRejection::kOutOfOrder),
                "a name per enumerator");
  return util::enumName(r, kNames);
}

JoystickMapping::JoystickMapping(const JoystickParams& params) : params_(params) {}

double JoystickMapping::shape(double axis, double deadband) {
  if (!std::isfinite(axis)) return 0.0;
  const double a = std::max(-1.0, std::min(1.0, axis));
  const double db = std::max(0.0, std::min(0.99, deadband));
  const double m = std::fabs(a);
  if (m <= db) return 0.0;
  return std::copysign((m - db) / (1.0 - db), a);
}

double JoystickMapping::axisValue(const std::vector<float>& axes, int index, double sign) const {
  if (index < 0) return 0.0;
  return (sign >= 0.0 ? 1.0 : -1.0) *
         shape(axes[static_cast<std::size_t>(index)], params_.deadband);
}

JoystickMapping::Result JoystickMapping::onJoy(const std::vector<float>& axes,
                                               const std::vector<int>& buttons, double t_s) {
  Result r;
  const int need_axes =
      std::max({params_.axis_height, params_.axis_lateral, params_.axis_standoff});
  const int need_buttons =
      std::max({params_.button_deadman, params_.button_enable, params_.button_disable});
  if (need_axes >= static_cast<int>(axes.size())) {
    r.rejection = JoystickRejection::kTooFewAxes;
    ++counters_.too_few_axes;
  } else if (need_buttons >= static_cast<int>(buttons.size())) {
    r.rejection = JoystickRejection::kTooFewButtons;
    ++counters_.too_few_buttons;
  } else if (!std::isfinite(t_s) || (have_msg_ && t_s < last_msg_t_)) {
    r.rejection = JoystickRejection::kOutOfOrder;
    ++counters_.out_of_order;
  } else {
    for (float a : axes) {
      if (!std::isfinite(a)) {
        r.rejection = JoystickRejection::kNonFinite;
        ++counters_.non_finite;
        break;
      }
    }
  }
  if (r.rejection != JoystickRejection::kNone) return r;
  ++counters_.accepted;

  auto pressed = [&](int index) { return index >= 0 && buttons[index] != 0; };
  auto rising = [&](int index) {
    if (index < 0 || !pressed(index)) return false;
    return static_cast<std::size_t>(index) >= last_buttons_.size() ||
           last_buttons_[static_cast<std::size_t>(index)] == 0;
  };
  deadman_ = params_.button_deadman < 0 || pressed(params_.button_deadman);
  // Disable wins over enable; enabling needs the dead-man (one hand on the pad).
  if (rising(params_.button_disable)) {
    r.request = JoystickRequest::kDisable;
  } else if (deadman_ && rising(params_.button_enable)) {
    r.request = JoystickRequest::kEnable;
  }
  last_buttons_ = buttons;

  target_[0] =
      params_.max_standoff_rate_mps * axisValue(axes, params_.axis_standoff, params_.standoff_sign);
  target_[1] =
      params_.max_lateral_rate_mps * axisValue(axes, params_.axis_lateral, params_.lateral_sign);
  target_[2] =
      params_.max_height_rate_mps * axisValue(axes, params_.axis_height, params_.height_sign);
  have_msg_ = true;
  last_msg_t_ = t_s;
  return r;
}

bool JoystickMapping::active(double t_s) const {
  return have_msg_ && deadman_ && t_s - last_msg_t_ <= params_.timeout_s;
}

Setpoint JoystickMapping::step(const Setpoint& current, double t_s) {
  if (!std::isfinite(t_s)) return current;
  double dt = have_step_ ? t_s - last_step_t_ : 0.0;
  if (have_step_ && dt < 0.0) return current;  // time went backwards: no motion
  have_step_ = true;
  last_step_t_ = t_s;
  dt = std::min(dt, std::max(0.0, params_.max_dt_s));

  const bool on = active(t_s);
  if (was_active_ && !on && have_msg_ && t_s - last_msg_t_ > params_.timeout_s) {
    ++counters_.timeouts;
  }
  was_active_ = on;
  if (!on) {
    // Released or silent: stop at once (no coasting on a slew) and freeze the set-point.
    for (double& r : rate_) r = 0.0;
    return current;
  }
  const double max_change = std::max(0.0, params_.max_rate_change_mps2) * dt;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max(-max_change, std::min(max_change, target_[i] - rate_[i]));
    rate_[i] += d;
  }
  Setpoint sp = current;
  // Stand-off: "towards the pole" shrinks the distance along the current bearing, so the
  // controller's envelope (min_standoff_m) clips it rather than the sign of x.
  const double r = std::hypot(sp.x_m, sp.y_m);
  if (r > 1e-9 && rate_[0] != 0.0) {
    const double scale = std::max(0.0, r - rate_[0] * dt) / r;
    sp.x_m *= scale;
    sp.y_m *= scale;
  }
  sp.y_m += rate_[1] * dt;
  sp.height_m += rate_[2] * dt;
  return sp;
}

}  // namespace control
}  // namespace pole_quad
