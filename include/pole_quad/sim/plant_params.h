// Parameters of the simulated vehicle and its sensors (section V and Fig. 9): the
// MikroKopter's identified attitude loop (eq. 23), small-angle horizontal dynamics with
// the paper's acceleration noise, thrust from a battery that discharges over a 16-minute
// flight, and the IMU, sonar and link models at their own rates.
#pragma once

#include "pole_quad/sim/attitude_model.h"

namespace pole_quad {
namespace sim {

struct BatteryParams {
  double full_v = 12.6;         // 3-cell LiPo, charged [V]
  double empty_v = 10.4;        // at the end of the flight [V]
  double flight_time_s = 960;   // the paper's 16 minutes [s]
  double noise_sigma_v = 0.02;  // voltage reading noise [V]
};

struct PlantParams {
  double mass_kg = 1.85;  // the paper's vehicle [kg]
  double gravity_mps2 = 9.81;
  // Full-throttle thrust per volt squared: hover needs 0.5 at 11.1 V [N/V^2].
  double thrust_coefficient_n_per_v2 = 0.29459459;
  double motor_time_constant_s = 0.05;  // first-order thrust lag [s]
  // White horizontal acceleration disturbance: sigma 0.5 m/s^2 per 10 ms (section V-A),
  // i.e. a density of 0.05 m/s^2/sqrt(Hz), 0.0025 m^2/s^3; independent of the sim step.
  double accel_noise_density = 0.05;
  double vertical_accel_noise_density = 0.02;  // [m/s^2/sqrt(Hz)]
  double linear_drag_per_s = 0.0;              // optional drag [1/s]
  double gust_sigma_mps2 = 0.0;                // optional wind gusts, std [m/s^2]
  double gust_time_constant_s = 2.0;           // gust correlation time [s]
  AttitudeModelParams attitude;                // eq. 23, roll and pitch alike
  BatteryParams battery;
};

struct ImuModelParams {
  double rate_hz = 70.0;               // the paper's IMU rate over RS232 [Hz]
  double attitude_sigma_rad = 0.0087;  // FlightCtrl roll/pitch noise, 0.5 deg [rad]
  // Heading noise: the FlightCtrl's yaw is gyro-integrated and smooth, not white; a yaw
  // error shifts both edges like a y offset of range * error (the paper's ambiguity).
  double yaw_sigma_rad = 0.001;         // [rad]
  double rate_sigma_radps = 0.02;       // gyro noise per sample [rad/s]
  double accel_sigma_mps2 = 0.3;        // accelerometer noise per sample [m/s^2]
  double accel_bias_sigma_mps2 = 0.02;  // constant bias per run, std [m/s^2]
  double link_delay_s = 0.0083;         // serial transfer to the onboard computer [s]
};

struct SonarModelParams {
  double rate_hz = 20.0;              // [Hz]
  double sigma_m = 0.01;              // [m]
  double max_range_m = 2.0;           // beyond this no echo: reads 0 [m]
  double dropout_probability = 0.02;  // reads 0 [-]
  double scale = 1.0;                 // raw = (true - offset) / scale, what calibration undoes
  double offset_m = 0.0;
};

}  // namespace sim
}  // namespace pole_quad
