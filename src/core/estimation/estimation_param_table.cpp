#include "pole_quad/estimation/estimation_param_table.h"

#include "pole_quad/geometry/geometry_param_table.h"

namespace pole_quad {
namespace estimation {

using params::closed;
using params::positive;
constexpr params::Change kS = params::Change::kStartup;
constexpr params::Change kR = params::Change::kReconfigurable;

const params::Table<ImuGateParams>& imuGateParamTable() {
  static const params::Table<ImuGateParams> t = [] {
    params::Table<ImuGateParams> t;
    using G = ImuGateParams;
    t.add("enabled", POLE_QUAD_MEMBER(G, enabled), {}, "", kS,
          "IMU plausibility gate on; false: only non-finite samples are refused");
    t.add("max_abs_angle_rad", POLE_QUAD_MEMBER(G, max_abs_angle_rad), positive(3.2), "rad", kS,
          "Largest |roll|, |pitch| accepted");
    t.add("max_abs_specific_force_mps2", POLE_QUAD_MEMBER(G, max_abs_specific_force_mps2),
          positive(1000.0), "m/s^2", kS, "Largest specific force accepted on each axis");
    t.add("max_abs_rate_radps", POLE_QUAD_MEMBER(G, max_abs_rate_radps), positive(100.0), "rad/s",
          kS, "Largest roll/pitch body rate accepted");
    t.add("max_force_step_mps2", POLE_QUAD_MEMBER(G, max_force_step_mps2), positive(1000.0),
          "m/s^2", kS, "Spike check: largest force step from the last accepted sample");
    t.add("max_jerk_mps3", POLE_QUAD_MEMBER(G, max_jerk_mps3), closed(0.0, 1e5), "m/s^3", kS,
          "Spike check: force step allowed per second since the last accepted sample");
    t.add("max_angle_step_rad", POLE_QUAD_MEMBER(G, max_angle_step_rad), positive(3.2), "rad", kS,
          "Spike check: largest attitude step, plus max_abs_rate_radps * dt");
    t.add("max_rate_step_radps", POLE_QUAD_MEMBER(G, max_rate_step_radps), positive(100.0), "rad/s",
          kS, "Spike check: largest rate step");
    t.add("max_angular_accel_radps2", POLE_QUAD_MEMBER(G, max_angular_accel_radps2),
          closed(0.0, 1e5), "rad/s^2", kS, "Spike check: rate step allowed per second");
    t.add("max_anchor_age_s", POLE_QUAD_MEMBER(G, max_anchor_age_s), positive(60.0), "s", kS,
          "Last accepted sample older than this: only the absolute limits apply");
    return t;
  }();
  return t;
}

const params::Table<HorizontalEkfParams>& horizontalEkfParamTable() {
  static const params::Table<HorizontalEkfParams> t = [] {
    params::Table<HorizontalEkfParams> t;
    using H = HorizontalEkfParams;
    // No camera/*: the nodelet takes the calibration from camera/camera_info.
    t.include(geometry::poleParamTable(), POLE_QUAD_MEMBER(H, pole), "");
    t.add("accel_noise_density", POLE_QUAD_MEMBER(H, accel_noise_density), positive(10.0),
          "m/s^2/sqrt(Hz)", kR, "Acceleration input noise (eq. 13)");
    t.add("euler_rate_noise_density", POLE_QUAD_MEMBER(H, euler_rate_noise_density), positive(5.0),
          "rad/s/sqrt(Hz)", kR, "Euler-rate input noise");
    t.add("position_random_walk", POLE_QUAD_MEMBER(H, position_random_walk), closed(0.0, 1.0),
          "m/sqrt(s)", kR, "Position random walk");
    t.add("velocity_random_walk", POLE_QUAD_MEMBER(H, velocity_random_walk), closed(0.0, 1.0),
          "m/s/sqrt(s)", kR, "Velocity random walk");
    t.add("attitude_random_walk", POLE_QUAD_MEMBER(H, attitude_random_walk), closed(0.0, 1.0),
          "rad/sqrt(s)", kR, "Attitude random walk");
    t.add("line_alpha_sigma_rad", POLE_QUAD_MEMBER(H, line_alpha_sigma_rad), closed(1e-5, 1.0),
          "rad", kR, "Line angle noise (eq. 17)");
    t.add("line_beta_sigma_px", POLE_QUAD_MEMBER(H, line_beta_sigma_px), closed(0.01, 100.0), "px",
          kR, "Line offset noise (eq. 17)");
    t.add("use_tracker_covariance", POLE_QUAD_MEMBER(H, use_tracker_covariance), {}, "", kR,
          "Use the tracker's per-line covariance, floored by the sigmas above");
    t.add("line_sigma_floor_fraction", POLE_QUAD_MEMBER(H, line_sigma_floor_fraction),
          closed(0.0, 1.0), "-", kS, "Floor of the tracker covariance, fraction of the sigmas");
    t.add("imu_attitude_sigma_rad", POLE_QUAD_MEMBER(H, imu_attitude_sigma_rad), closed(1e-5, 1.0),
          "rad", kR, "IMU roll/pitch noise (eq. 19)");
    t.add("fc_attitude_bias_sigma_rad", POLE_QUAD_MEMBER(H, fc_attitude_bias_sigma_rad),
          closed(0.0, 0.2), "rad", kR,
          "Stationary sigma of the FlightCtrl's attitude error b (0 = white attitude, eq. 19)");
    t.add("fc_attitude_bias_tau_s", POLE_QUAD_MEMBER(H, fc_attitude_bias_tau_s),
          closed(0.05, 600.0), "s", kR, "Correlation time of the FlightCtrl's attitude error b");
    t.add("euler_rates_from_fc_angles", POLE_QUAD_MEMBER(H, euler_rates_from_fc_angles), {}, "", kS,
          "The input's Euler rates are differences of the FC's angles (no gyro channels)");
    t.add("bias_learning_without_lines_s", POLE_QUAD_MEMBER(H, bias_learning_without_lines_s),
          closed(0.0, 60.0), "s", kS, "No edge accepted this long: b is held, not learned");
    t.add("yaw_sigma_rad", POLE_QUAD_MEMBER(H, yaw_sigma_rad), closed(0.0, 1.0), "rad", kR,
          "Uncertainty of the yaw given to the line update (added to each edge's beta)");
    t.add("yaw_error_shared_by_edges", POLE_QUAD_MEMBER(H, yaw_error_shared_by_edges), {}, "", kS,
          "The yaw error as one error shared by both edges (estimation_params.h)");
    t.add("gate_probability", POLE_QUAD_MEMBER(H, gate_probability), closed(0.5, 0.999999999), "-",
          kR, "Chi-square gate probability per edge");
    t.add("max_predict_dt_s", POLE_QUAD_MEMBER(H, max_predict_dt_s), positive(5.0), "s", kS,
          "A longer prediction step is refused (the filter restarts after such a gap)");
    t.add("initial_position_sigma_m", POLE_QUAD_MEMBER(H, initial_position_sigma_m), positive(10.0),
          "m", kS, "Initial position sigma after a bootstrap");
    t.add("initial_velocity_sigma_mps", POLE_QUAD_MEMBER(H, initial_velocity_sigma_mps),
          positive(10.0), "m/s", kS, "Initial velocity sigma");
    t.add("initial_attitude_sigma_rad", POLE_QUAD_MEMBER(H, initial_attitude_sigma_rad),
          positive(1.0), "rad", kS, "Initial attitude sigma");
    t.add("reinit_after_gated_s", POLE_QUAD_MEMBER(H, reinit_after_gated_s), closed(0.0, 60.0), "s",
          kS, "Both edges gated this long: restart from the lines (0 = never)");
    t.add("reanchor_attitude_after_gated_s", POLE_QUAD_MEMBER(H, reanchor_attitude_after_gated_s),
          closed(0.0, 60.0), "s", kS,
          "IMU attitude update gated this long: reset roll and pitch to the IMU's (0 = never)");
    t.add("gravity_mps2", POLE_QUAD_MEMBER(H, gravity_mps2), closed(9.7, 9.9), "m/s^2", kS,
          "Gravity");
    t.include(imuGateParamTable(), POLE_QUAD_MEMBER(H, imu_gate), "imu_gate/");
    return t;
  }();
  return t;
}

const params::Table<HorizontalCycleParams>& horizontalCycleParamTable() {
  static const params::Table<HorizontalCycleParams> t = [] {
    params::Table<HorizontalCycleParams> t;
    using C = HorizontalCycleParams;
    t.add("use_imu_yaw", POLE_QUAD_MEMBER(C, use_imu_yaw), {}, "", kS,
          "The line update uses the IMU's yaw; false: yaw 0 (the vehicle held facing the pole)");
    t.add("fuse_imu_attitude", POLE_QUAD_MEMBER(C, fuse_imu_attitude), {}, "", kR,
          "Fuse the IMU roll/pitch at each sample's stamp (eq. 19-20)");
    t.add("reinit_after_lost_s", POLE_QUAD_MEMBER(C, reinit_after_lost_s), positive(60.0), "s", kS,
          "Vision lost this long: restart from the next lines");
    t.add("horizon_s", POLE_QUAD_MEMBER(C, horizon_s), params::closed(0.0, 0.5), "s", kS,
          "Inputs wait this long after the newest stamp to be fused in stamp order (the delayed "
          "core); older ones are refused");
    t.add("imu_delay_s", POLE_QUAD_MEMBER(C, imu_delay_s), params::closed(0.0, 0.2), "s", kS,
          "> 0: the output predictor leaves out IMU samples stamped less than this before the "
          "frame (arrival-order independent); 0: every sample received");
    return t;
  }();
  return t;
}

const params::Table<AltitudeKfParams>& altitudeKfParamTable() {
  static const params::Table<AltitudeKfParams> t = [] {
    params::Table<AltitudeKfParams> t;
    using A = AltitudeKfParams;
    t.add("accel_noise_density", POLE_QUAD_MEMBER(A, accel_noise_density), positive(10.0),
          "m/s^2/sqrt(Hz)", kR, "Vertical acceleration input noise");
    t.add("velocity_random_walk", POLE_QUAD_MEMBER(A, velocity_random_walk), closed(0.0, 1.0),
          "m/s/sqrt(s)", kR, "Velocity random walk");
    t.add("sonar_sigma_m", POLE_QUAD_MEMBER(A, sonar_sigma_m), closed(1e-4, 1.0), "m", kR,
          "Sonar noise after calibration");
    t.add("gate_probability", POLE_QUAD_MEMBER(A, gate_probability), closed(0.5, 0.999999999), "-",
          kR, "Chi-square gate probability on the sonar");
    t.add("sonar_scale", POLE_QUAD_MEMBER(A, sonar_scale), closed(0.5, 2.0), "-", kR,
          "Sonar calibration: true range = scale * raw + offset");
    t.add("sonar_offset_m", POLE_QUAD_MEMBER(A, sonar_offset_m), closed(-1.0, 1.0), "m", kR,
          "Sonar calibration offset");
    t.add("sonar_min_range_m", POLE_QUAD_MEMBER(A, sonar_min_range_m), closed(0.0, 10.0), "m", kS,
          "Shorter echoes are refused");
    t.add("sonar_max_range_m", POLE_QUAD_MEMBER(A, sonar_max_range_m), closed(0.0, 20.0), "m", kS,
          "Longer echoes are refused (must exceed sonar_min_range_m)");
    t.add("max_tilt_rad", POLE_QUAD_MEMBER(A, max_tilt_rad), positive(1.5), "rad", kS,
          "Beyond this tilt the sonar beam misses the ground");
    t.add("max_predict_dt_s", POLE_QUAD_MEMBER(A, max_predict_dt_s), positive(5.0), "s", kS,
          "A longer prediction step is refused");
    t.add("initial_velocity_sigma_mps", POLE_QUAD_MEMBER(A, initial_velocity_sigma_mps),
          positive(10.0), "m/s", kS, "Initial climb-rate sigma");
    t.add("gravity_mps2", POLE_QUAD_MEMBER(A, gravity_mps2), closed(9.7, 9.9), "m/s^2", kS,
          "Gravity");
    t.add("horizon_s", POLE_QUAD_MEMBER(A, horizon_s), closed(0.0, 0.5), "s", kS,
          "Inputs wait this long after the newest stamp to be fused in stamp order (the delayed "
          "core); older ones are refused");
    t.include(imuGateParamTable(), POLE_QUAD_MEMBER(A, imu_gate), "imu_gate/");
    return t;
  }();
  return t;
}

std::vector<std::string> validate(const HorizontalEkfParams& p) {
  std::vector<std::string> e = params::validate(horizontalEkfParamTable(), p);
  // The camera's ranges are in the table above; only its cross-field checks are added.
  const std::vector<std::string> x = geometry::cameraCrossFieldErrors(p.camera, "camera/");
  e.insert(e.end(), x.begin(), x.end());
  return e;
}

std::vector<std::string> validate(const HorizontalCycleParams& p) {
  return params::validate(horizontalCycleParamTable(), p);
}

std::vector<std::string> validate(const AltitudeKfParams& p) {
  std::vector<std::string> e = params::validate(altitudeKfParamTable(), p);
  if (!(p.sonar_min_range_m < p.sonar_max_range_m)) {
    e.push_back("sonar_max_range_m = " + params::formatNumber(p.sonar_max_range_m) +
                " (must exceed sonar_min_range_m = " + params::formatNumber(p.sonar_min_range_m) +
                ")");
  }
  return e;
}

}  // namespace estimation
}  // namespace pole_quad
