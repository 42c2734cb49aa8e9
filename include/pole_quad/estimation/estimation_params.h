// Parameters of the horizontal EKF (eq. 10-20) and the altitude KF (eq. 21-22).
// Noise is given as continuous-time densities where it drives the process, so that the
// filters behave the same at 30, 60, 100 or 200 Hz; measurement noise is per sample.
#pragma once

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/pole_model.h"

namespace pole_quad {
namespace estimation {

// Plausibility of each IMU sample before a filter integrates it (imu_gate.h). The step
// limits are between a sample and the last accepted one, dt apart: limit + rate * dt.
struct ImuGateParams {
  bool enabled = true;                         // false: only non-finite samples are refused
  double max_abs_angle_rad = 1.4;              // |roll|, |pitch| (80 deg) [rad]
  double max_abs_specific_force_mps2 = 39.24;  // each axis (4 g) [m/s^2]
  double max_abs_rate_radps = 10.0;            // roll/pitch body rates [rad/s]
  // Spike check. Defaults: well above a hover's sample-to-sample changes (<= 3.7 m/s^2 and
  // 0.05 rad seen in the SIL), well below a corrupted high bit (>= 5 m/s^2, 0.45 rad).
  double max_force_step_mps2 = 5.0;        // [m/s^2]
  double max_jerk_mps3 = 50.0;             // [m/s^3]
  double max_angle_step_rad = 0.08;        // [rad], plus max_abs_rate_radps * dt
  double max_rate_step_radps = 3.0;        // [rad/s]
  double max_angular_accel_radps2 = 60.0;  // [rad/s^2]
  // Last accepted sample older than this: the next one only needs the absolute limits [s].
  double max_anchor_age_s = 0.5;
};

struct HorizontalEkfParams {
  geometry::CameraIntrinsics camera;  // calibration of the front camera
  geometry::PoleParams pole;          // diameter and which edge model h_cam uses

  // Defaults: what config/horizontal_ekf.yaml flies, tuned in the offline closed loop
  // (pole_quad_sim --scenario hover: worst state inside 3 sigma 97.6%) against the tracker's
  // measured accuracy (0.09 px, 0.02 deg RMS on rendered frames) and the 70 Hz IMU. The paper's
  // simulation used 0.15, 0.02, 1 deg, 4 px and no yaw uncertainty.
  // Process noise (eq. 13, as densities). Acceleration input noise [m/s^2/sqrt(Hz)]:
  // white noise on the IMU-derived acceleration b_k, density q = sigma^2 [m^2/s^3].
  double accel_noise_density = 0.06;
  // Euler-rate input noise [rad/s/sqrt(Hz)].
  double euler_rate_noise_density = 0.01;
  // Extra random walk per state beyond the input noise [unit/sqrt(s)]: x, y [m], vx, vy
  // [m/s], roll, pitch [rad]. The paper's diagonal Q, made rate-independent.
  double position_random_walk = 1e-3;
  double velocity_random_walk = 1e-2;
  double attitude_random_walk = 1e-3;

  // Measurement noise (eq. 17) of the lines.
  double line_alpha_sigma_rad = 0.002;  // [rad]
  double line_beta_sigma_px = 0.1;      // [px] (the tracker: 0.09 px RMS on rendered frames)
  // When true the tracker's per-line covariance is used, floored by the sigmas above
  // scaled by line_sigma_floor_fraction.
  bool use_tracker_covariance = false;
  double line_sigma_floor_fraction = 0.05;
  double imu_attitude_sigma_rad = 0.0087;  // IMU roll/pitch (eq. 19), white part [rad]
  // The FlightCtrl's angle error is not white: its angles are gyro-integrated with a slow
  // accelerometer correction, so the error wanders (the SIL's model: 0.5 deg, 2 s, per-flight
  // means to -0.46 deg). The filter carries it as the states b_roll, b_pitch, first-order
  // Gauss-Markov with this stationary sigma [rad] (0: no bias states, the white model of eq. 19).
  // 1 deg rather than the SIL's 0.5: it also covers the per-flight mean and a trim offset;
  // replays of the regression bags (30/60 Hz, demo) with 0.5 / 0.7 / 1 deg: NEES 6.8-7.8 /
  // 5.4-7.2 / 4.4-6.5, pitch RMS 0.28-0.36 / 0.25-0.35 / 0.23-0.35 deg.
  double fc_attitude_bias_sigma_rad = 0.017;
  double fc_attitude_bias_tau_s = 2.0;  // ... and this correlation time [s]
  // true: the input's Euler rates are differences of the FlightCtrl's own angles (the FC 0.8x
  // debug map has no gyro channels), so a change of b moves them too and the prediction takes
  // it out; false: real gyro channels, independent of b.
  bool euler_rates_from_fc_angles = true;
  // b is learned only while the lines hold roll and pitch: with no edge accepted for this long
  // the attitude update leaves b as it is (nothing then tells b from the angle) [s].
  double bias_learning_without_lines_s = 0.2;
  // Uncertainty of the yaw the line update is given (not estimated, eq. 16): it moves both
  // edges by about fx * error, so it is added to each edge's beta variance [rad]: a yaw loop
  // holding the heading within ~0.2 deg ... With 0.005 rad (fx 270 px: 1.35 px on each beta,
  // beside 0.2 px of line noise) the edges' NIS means were 0.1-0.3 (expect 2) and the range x
  // 2-3x inside its sigma; 0.003 (0.8 px) cut x RMS by a quarter over 10 SIL hovers per type
  // (docs/results.md "Estimator consistency over seeds"). Smaller fails in manoeuvres: at
  // 0.0017 the demo's side-step yaw took the demo_mission replay to NEES 77, x RMS 53 mm.
  double yaw_sigma_rad = 0.003;
  // ... or, when true, enters as one error shared by the frame's two edges, which is what it is:
  // it blurs the bearing y, not the edges' separation (the range x). Replays of the regression
  // bags: range RMS 2.4 instead of 6.6 mm (100 Hz hover), 5.6 instead of 18.2 (30 Hz), 7.6
  // instead of 23.1 (lost_vision); range velocity 23 instead of 34 mm/s; in the SIL approach the
  // range-velocity error (1 s means) 0.013-0.025 instead of 0.042-0.055 m/s, no stalls. Off by
  // default: the range then follows a tracker edge caught by a background edge (the SIL's
  // building corner, passed in the demo's side-step) far more: the demo_mission replay 68 mm
  // instead of 16 mm, a live flight 0.13 m off for 4 s. Wants the tracker to reject such captures.
  bool yaw_error_shared_by_edges = false;

  // Innovation gate: probability of the chi-square region accepted (per 2-D measurement).
  double gate_probability = 0.9999;
  // A prediction step longer than this is refused (the input is too stale to integrate);
  // the caller re-initialises after such a gap [s].
  double max_predict_dt_s = 0.5;

  // Initial standard deviations when initialised from a bootstrap [m, m/s, rad].
  double initial_position_sigma_m = 0.05;
  double initial_velocity_sigma_mps = 0.1;
  double initial_attitude_sigma_rad = 0.02;

  // Both edges gated (or kNoView) this long while offered (the tracker keeps tracking what the
  // state no longer predicts, e.g. after an input that slipped past the IMU gate): step() restarts
  // the filter from the lines instead of coasting until vision is declared lost [s]; 0 = never.
  double reinit_after_gated_s = 0.25;
  // The IMU attitude update (eq. 19) gated this long: the estimated roll and pitch are reset to
  // the IMU's (the flight controller's own attitude) with initial_attitude_sigma_rad, instead
  // of the gate keeping a wrong attitude out for good [s]; 0 = never.
  double reanchor_attitude_after_gated_s = 0.25;
  ImuGateParams imu_gate;

  double gravity_mps2 = 9.81;
};

// The cycle around the horizontal EKF (horizontal_estimator.h): how long inputs wait to be
// fused in stamp order, and when the filter starts and restarts.
struct HorizontalCycleParams {
  // The line update (eq. 16) uses the IMU's yaw; false: yaw 0, the paper's assumption of a
  // vehicle held facing the pole.
  bool use_imu_yaw = false;
  bool fuse_imu_attitude = true;     // the IMU attitude update (eq. 19) at every cycle
  double reinit_after_lost_s = 1.0;  // vision lost this long: restart from the next lines [s]
  // The delayed core (horizontal_estimator.h) fuses an input once nothing stamped before it
  // can still arrive: this long after the newest stamp seen. Longer than any input's transport
  // delay (demo bag: IMU samples arrive 16.5 ms after their stamp, p99.9 20.1, max 20.9 ms -
  // a 57600-baud D frame is 16.3 ms on the wire, stamped with its first byte; lines 0.7 ms, max
  // 8 ms), with a margin for a loaded computer; a slower tracker (30 Hz with two frames of
  // processing: 67 ms) needs more. An input later than this is refused (counted).
  // It delays nothing the controller gets: the output predictor covers it [s].
  double horizon_s = 0.04;
  // > 0: the output predictor (not the delayed core) leaves out IMU samples stamped less than
  // this before the frame, so that its choice does not depend on whether they arrived before
  // the frame's lines (unless it has no other). 0 = every sample received [s].
  double imu_delay_s = 0.0;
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
  // The altitude cycle's delayed horizon (altitude_estimator.h), as HorizontalCycleParams::
  // horizon_s: the IMU sample and the echo of one FlightCtrl frame arrive 16.5 ms after their
  // stamp (max 20.9 ms in the demo bag), on two topics in either order [s].
  double horizon_s = 0.04;
  ImuGateParams imu_gate;
};

}  // namespace estimation
}  // namespace pole_quad
