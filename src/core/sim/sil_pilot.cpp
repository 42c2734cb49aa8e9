#include "pole_quad/sim/sil_pilot.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace sim {

SilPilot::SilPilot(const SilPilotParams& params, const PlantParams& plant)
    : p_(params), plant_(plant) {}

double SilPilot::hoverThrottle(double battery_v) const {
  // The throttle that balances gravity at this voltage (a pilot knows his vehicle's hover
  // stick position and feels it drift as the battery sags).
  const double k = plant_.thrust_coefficient_n_per_v2 * battery_v * battery_v;
  return k > 0.0 ? plant_.mass_kg * plant_.gravity_mps2 / k : 0.5;
}

void SilPilot::takeOver(double t_s) {
  active_from_s_ = t_s + p_.reaction_time_s;
  roll_rad_ = pitch_rad_ = 0.0;
  // The throttle stays where his hand rested while the computer flew (handsOff).
}

StickCommand SilPilot::handsOff(const PlantState& s) {
  roll_rad_ = pitch_rad_ = 0.0;
  throttle_offset_ = p_.extern_throttle_margin;
  sticks_.roll_stick = sticks_.pitch_stick = 0.0;
  sticks_.thrust = std::max(0.0, std::min(1.0, hoverThrottle(s.battery_v) + throttle_offset_));
  return sticks_;
}

StickCommand SilPilot::step(double t_s, double dt_s, const PlantState& s, double stick_per_rad) {
  const double hover = hoverThrottle(s.battery_v);
  double roll = roll_rad_, pitch = pitch_rad_, offset = throttle_offset_;
  if (t_s >= active_from_s_) {
    const Eigen::Vector3d e = target_ - s.position_m;
    const Eigen::Vector3d a =
        Eigen::Vector3d(p_.position_kp_per_s2 * e.x(), p_.position_kp_per_s2 * e.y(),
                        p_.height_kp_per_s2 * e.z()) -
        Eigen::Vector3d(p_.position_kd_per_s * s.velocity_mps.x(),
                        p_.position_kd_per_s * s.velocity_mps.y(),
                        p_.height_kd_per_s * s.velocity_mps.z());
    const double g = plant_.gravity_mps2;
    // The plant's small-angle map (quadrotor_plant.h): a_x = -g sin(pitch), a_y = g sin(roll).
    const double lim = p_.max_tilt_rad;
    pitch = std::max(-lim, std::min(lim, -a.x() / g));
    roll = std::max(-lim, std::min(lim, a.y() / g));
    // z is down: a positive a.z (descend) means less throttle.
    offset = std::max(-0.3, std::min(0.3, -a.z() / g)) * hover;
  }
  const double f = p_.hand_lag_s > 0.0 ? 1.0 - std::exp(-dt_s / p_.hand_lag_s) : 1.0;
  roll_rad_ += (roll - roll_rad_) * f;
  pitch_rad_ += (pitch - pitch_rad_) * f;
  throttle_offset_ += (offset - throttle_offset_) * f;
  sticks_.roll_stick = roll_rad_ * stick_per_rad;
  sticks_.pitch_stick = pitch_rad_ * stick_per_rad;
  sticks_.thrust = std::max(0.0, std::min(1.0, hover + throttle_offset_));
  return sticks_;
}

}  // namespace sim
}  // namespace pole_quad
