#include "pole_quad/sim/quadrotor_plant.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace sim {

QuadrotorPlant::QuadrotorPlant(const PlantParams& params, std::uint32_t seed)
    : params_(params), roll_(params.attitude), pitch_(params.attitude), rng_(seed) {
  reset(s_.position_m);
}

double QuadrotorPlant::batteryVoltage(double t) const {
  // A LiPo's plateau then knee: linear fall over most of the flight, steeper at the end.
  const BatteryParams& b = params_.battery;
  const double f = std::max(0.0, std::min(1.0, t / b.flight_time_s));
  return b.full_v - (b.full_v - b.empty_v) * (0.7 * f + 0.3 * f * f * f);
}

void QuadrotorPlant::reset(const Eigen::Vector3d& position, double t) {
  s_ = PlantState();
  s_.t = t;
  s_.position_m = position;
  s_.battery_v = batteryVoltage(t);
  s_.thrust_n = params_.mass_kg * params_.gravity_mps2;
  roll_.reset(0.0);
  pitch_.reset(0.0);
  gust_.setZero();
}

void QuadrotorPlant::step(double dt, const StickCommand& cmd) {
  if (!(dt > 0.0) || !std::isfinite(cmd.roll_stick) || !std::isfinite(cmd.pitch_stick) ||
      !std::isfinite(cmd.thrust)) {
    return;
  }
  const AttitudeOutput r = roll_.step(dt, cmd.roll_stick);
  const AttitudeOutput p = pitch_.step(dt, cmd.pitch_stick);
  s_.roll_rad = r.angle_rad;
  s_.pitch_rad = p.angle_rad;
  s_.roll_rate_radps = r.rate_radps;
  s_.pitch_rate_radps = p.rate_radps;

  s_.battery_v = batteryVoltage(s_.t + dt);
  const double u = std::max(0.0, std::min(1.0, cmd.thrust));
  const double target = params_.thrust_coefficient_n_per_v2 * s_.battery_v * s_.battery_v * u;
  s_.thrust_n += (target - s_.thrust_n) * (1.0 - std::exp(-dt / params_.motor_time_constant_s));

  // Thrust along -z_B; WRB = Rx(roll) Ry(pitch) (yaw zero): its third column.
  const double sr = std::sin(s_.roll_rad), cr = std::cos(s_.roll_rad);
  const double sp = std::sin(s_.pitch_rad), cp = std::cos(s_.pitch_rad);
  const Eigen::Vector3d zb(sp, -sr * cp, cr * cp);
  Eigen::Vector3d a = -s_.thrust_n / params_.mass_kg * zb;
  a.z() += params_.gravity_mps2;
  a.head<2>() -= params_.linear_drag_per_s * s_.velocity_mps.head<2>();
  if (external_accel_.allFinite()) a.head<2>() += external_accel_;
  if (params_.gust_sigma_mps2 > 0.0) {
    // Ornstein-Uhlenbeck gusts with the given stationary std and correlation time.
    const double phi = std::exp(-dt / params_.gust_time_constant_s);
    const double q = params_.gust_sigma_mps2 * std::sqrt(1.0 - phi * phi);
    for (int i = 0; i < 2; ++i) gust_[i] = phi * gust_[i] + q * n01_(rng_);
    a.head<2>() += gust_;
  }
  // White noise: a density d gives a per-step std of d / sqrt(dt) on the acceleration.
  const double sh = params_.accel_noise_density / std::sqrt(dt);
  const double sv = params_.vertical_accel_noise_density / std::sqrt(dt);
  a += Eigen::Vector3d(sh * n01_(rng_), sh * n01_(rng_), sv * n01_(rng_));

  s_.position_m += s_.velocity_mps * dt + 0.5 * a * dt * dt;
  s_.velocity_mps += a * dt;
  s_.accel_mps2 = a;
  s_.t += dt;
}

}  // namespace sim
}  // namespace pole_quad
