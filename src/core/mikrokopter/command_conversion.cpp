#include "pole_quad/mikrokopter/command_conversion.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace mikrokopter {

namespace {
int8_t toS8(double v, double limit) {
  const double lim = std::min(std::max(limit, 0.0), 127.0);
  return static_cast<int8_t>(std::lround(std::clamp(v, -lim, lim)));
}
}  // namespace

ExternControl releaseFrame() { return ExternControl(); }

ExternControl externControlFromCommand(const AttitudeThrust& c, const CommandScaling& s,
                                       uint8_t frame) {
  if (!c.valid || !std::isfinite(c.roll_rad) || !std::isfinite(c.pitch_rad) ||
      !std::isfinite(c.yaw_rate_radps) || !std::isfinite(c.thrust)) {
    ExternControl e = releaseFrame();
    e.frame = frame;
    return e;
  }
  ExternControl e;
  e.nick = toS8(s.nick_sign * s.nick_units_per_rad * c.pitch_rad, s.max_angle_units);
  e.roll = toS8(s.roll_sign * s.roll_units_per_rad * c.roll_rad, s.max_angle_units);
  e.yaw = toS8(s.yaw_sign * s.yaw_units_per_radps * c.yaw_rate_radps, s.max_angle_units);
  const double thrust = std::clamp(c.thrust, 0.0, 1.0);
  const double gas = std::clamp(s.gas_min + thrust * (s.gas_max - s.gas_min), 0.0, 255.0);
  e.gas = static_cast<uint8_t>(std::lround(gas));
  e.frame = frame;
  e.config = ExternControl::kConfigValid;
  return e;
}

AttitudeThrust commandFromExternControl(const ExternControl& e, const CommandScaling& s) {
  AttitudeThrust c;
  auto inv = [](double units, double per, double sign) {
    return (per != 0.0 && sign != 0.0) ? units / (per * sign) : 0.0;
  };
  c.pitch_rad = inv(e.nick, s.nick_units_per_rad, s.nick_sign);
  c.roll_rad = inv(e.roll, s.roll_units_per_rad, s.roll_sign);
  c.yaw_rate_radps = inv(e.yaw, s.yaw_units_per_radps, s.yaw_sign);
  const double span = s.gas_max - s.gas_min;
  c.thrust = span != 0.0 ? (e.gas - s.gas_min) / span : 0.0;
  c.valid = e.valid();
  return c;
}

}  // namespace mikrokopter
}  // namespace pole_quad
