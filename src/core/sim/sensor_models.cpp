#include "pole_quad/sim/sensor_models.h"

#include <cmath>

#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace sim {

SensorModels::SensorModels(const ImuModelParams& imu, const SonarModelParams& sonar,
                           const BatteryParams& battery, double gravity, std::uint32_t seed)
    : imu_(imu), sonar_(sonar), battery_(battery), gravity_(gravity), rng_(seed) {
  accel_bias_ = imu_.accel_bias_sigma_mps2 * Eigen::Vector3d(n01_(rng_), n01_(rng_), n01_(rng_));
}

estimation::ImuSample SensorModels::imu(const PlantState& s) {
  estimation::ImuSample m;
  m.stamp_s = s.t;
  m.attitude_rad = Eigen::Vector3d(s.roll_rad + imu_.attitude_sigma_rad * n01_(rng_),
                                   s.pitch_rad + imu_.attitude_sigma_rad * n01_(rng_),
                                   s.yaw_rad + imu_.yaw_sigma_rad * n01_(rng_));
  // Body rates from the Euler rates (eq. 4 inverted; yaw rate zero).
  m.body_rates_radps = geometry::bodyRatesFromEulerRates(
      s.roll_rad, s.pitch_rad, Eigen::Vector3d(s.roll_rate_radps, s.pitch_rate_radps, 0.0));
  const Eigen::Matrix3d wrb = geometry::worldFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad);
  m.specific_force_mps2 =
      wrb.transpose() * (s.accel_mps2 - Eigen::Vector3d(0, 0, gravity_)) + accel_bias_;
  for (int i = 0; i < 3; ++i) {
    m.body_rates_radps[i] += imu_.rate_sigma_radps * n01_(rng_);
    m.specific_force_mps2[i] += imu_.accel_sigma_mps2 * n01_(rng_);
  }
  return m;
}

double SensorModels::sonarRaw(const PlantState& s) {
  const double tilt = std::cos(s.roll_rad) * std::cos(s.pitch_rad);
  const double range = -s.position_m.z() / tilt;
  if (u01_(rng_) < sonar_.dropout_probability || range > sonar_.max_range_m || range <= 0.0) {
    return 0.0;
  }
  return (range + sonar_.sigma_m * n01_(rng_) - sonar_.offset_m) / sonar_.scale;
}

double SensorModels::batteryVoltage(const PlantState& s) {
  return s.battery_v + battery_.noise_sigma_v * n01_(rng_);
}

}  // namespace sim
}  // namespace pole_quad
