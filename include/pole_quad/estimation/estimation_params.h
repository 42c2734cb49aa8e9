// Parameters of the horizontal EKF (eq. 10-20) and the altitude KF (eq. 21-22).
// Noise is given as continuous-time densities where it drives the process, so that the
// filters behave the same at 30, 60, 100 or 200 Hz; measurement noise is per sample.
#pragma once

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/pole_model.h"

namespace pole_quad {
namespace estimation {

struct HorizontalEkfParams {
  geometry::CameraIntrinsics camera;  // calibration of the front camera
  geometry::PoleParams pole;          // diameter and which edge model h_cam uses

  // Process noise (eq. 13, as densities). Acceleration input noise [m/s^2/sqrt(Hz)]:
  // white noise on the IMU-derived acceleration b_k, density q = sigma^2 [m^2/s^3].
  double accel_noise_density = 0.15;
  // Euler-rate input noise [rad/s/sqrt(Hz)].
  double euler_rate_noise_density = 0.02;
  // Extra random walk per state beyond the input noise [unit/sqrt(s)]: x, y [m], vx, vy
  // [m/s], roll, pitch [rad]. The paper's diagonal Q, made rate-independent.
  double position_random_walk = 1e-3;
  double velocity_random_walk = 1e-2;
  double attitude_random_walk = 1e-3;

  // Measurement noise (eq. 17). Lines: the paper's simulation uses 1 deg and 4 px.
  double line_alpha_sigma_rad = 0.0174533;  // [rad]
  double line_beta_sigma_px = 4.0;          // [px]
  // When true the tracker's per-line covariance is used, floored by the sigmas above
  // scaled by line_sigma_floor_fraction.
  bool use_tracker_covariance = false;
  double line_sigma_floor_fraction = 0.05;
  double imu_attitude_sigma_rad = 0.0087;  // IMU roll/pitch (eq. 19) [rad]
  // Uncertainty of the yaw the line update is given (not estimated, eq. 16): it moves both
  // edges by about fx * error, so it is added to each edge's beta variance [rad].
  double yaw_sigma_rad = 0.0;

  // Innovation gate: probability of the chi-square region accepted (per 2-D measurement).
  double gate_probability = 0.9999;
  // A prediction step longer than this is refused (the input is too stale to integrate);
  // the caller re-initialises after such a gap [s].
  double max_predict_dt_s = 0.5;

  // Initial standard deviations when initialised from a bootstrap [m, m/s, rad].
  double initial_position_sigma_m = 0.05;
  double initial_velocity_sigma_mps = 0.1;
  double initial_attitude_sigma_rad = 0.02;

  double gravity_mps2 = 9.81;
};

struct AltitudeKfParams {
  // White acceleration input noise [m/s^2/sqrt(Hz)] on the rotated IMU z-acceleration;
  // 0.08 covers the paper's 0.5 m/s^2 per sample at 70 Hz (0.06) with a margin.
  double accel_noise_density = 0.08;
  // Random walk on the accelerometer's z bias is not modelled; a small velocity random
  // walk absorbs it [m/s/sqrt(s)].
  double velocity_random_walk = 0.05;
  double sonar_sigma_m = 0.01;      // sonar range noise after calibration [m]
  double sonar_min_range_m = 0.15;  // echoes shorter than this are refused [m]
  double sonar_max_range_m = 2.0;   // the paper's sonar works to 2 m [m]
  double max_tilt_rad = 0.5;        // beyond this the sonar beam misses the ground [rad]
  double gate_probability = 0.999;  // chi-square gate on the sonar innovation (1 dof)
  double max_predict_dt_s = 0.5;    // [s]
  double initial_velocity_sigma_mps = 0.1;
  double gravity_mps2 = 9.81;
  // Sonar calibration: true range = scale * raw + offset (fitted by least squares).
  double sonar_scale = 1.0;
  double sonar_offset_m = 0.0;
};

}  // namespace estimation
}  // namespace pole_quad
