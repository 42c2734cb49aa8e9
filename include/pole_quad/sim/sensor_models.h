// Sensor models of the simulator at their own rates and noise: the FlightCtrl's IMU
// (attitude, rates, specific force with a per-run bias), the down-facing sonar (range
// limited to 2 m, dropouts) and the battery voltage reading.
#pragma once

#include <random>

#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/sim/plant_params.h"
#include "pole_quad/sim/quadrotor_plant.h"

namespace pole_quad {
namespace sim {

class SensorModels {
 public:
  SensorModels(const ImuModelParams& imu, const SonarModelParams& sonar,
               const BatteryParams& battery, double gravity_mps2, std::uint32_t seed);
  estimation::ImuSample imu(const PlantState& s);
  // Raw range as the sensor reports it; 0 for no echo (dropout or beyond range).
  double sonarRaw(const PlantState& s);
  double batteryVoltage(const PlantState& s);

 private:
  ImuModelParams imu_;
  SonarModelParams sonar_;
  BatteryParams battery_;
  double gravity_;
  Eigen::Vector3d accel_bias_;
  std::mt19937 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
};

}  // namespace sim
}  // namespace pole_quad
