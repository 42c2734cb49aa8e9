// The one place that fills estimation::HorizontalEkfParams (eq. 10-20) from the parameter
// server (config/horizontal_ekf.yaml, camera/* as the tracker's) and from a
// dynamic_reconfigure HorizontalEkfConfig (cfg/HorizontalEkf.cfg, the same names).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/HorizontalEkfConfig.h"
#include "pole_quad/estimation/estimation_params.h"
#include "ros_adapters/camera_intrinsics_ros.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/imu_gate_params_ros.h"
#include "ros_adapters/param_validation.h"

namespace pole_quad {
namespace nodelets_ros {

inline estimation::HorizontalEkfParams loadHorizontalEkfParams(const ros::NodeHandle& pnh) {
  estimation::HorizontalEkfParams p;
  p.camera = loadCameraIntrinsics(pnh);
  pnh.param("pole_diameter_m", p.pole.diameter_m, p.pole.diameter_m);
  pnh.param("accel_noise_density", p.accel_noise_density, p.accel_noise_density);
  pnh.param("euler_rate_noise_density", p.euler_rate_noise_density, p.euler_rate_noise_density);
  pnh.param("position_random_walk", p.position_random_walk, p.position_random_walk);
  pnh.param("velocity_random_walk", p.velocity_random_walk, p.velocity_random_walk);
  pnh.param("attitude_random_walk", p.attitude_random_walk, p.attitude_random_walk);
  pnh.param("line_alpha_sigma_rad", p.line_alpha_sigma_rad, p.line_alpha_sigma_rad);
  pnh.param("line_beta_sigma_px", p.line_beta_sigma_px, p.line_beta_sigma_px);
  pnh.param("use_tracker_covariance", p.use_tracker_covariance, p.use_tracker_covariance);
  pnh.param("line_sigma_floor_fraction", p.line_sigma_floor_fraction, p.line_sigma_floor_fraction);
  pnh.param("imu_attitude_sigma_rad", p.imu_attitude_sigma_rad, p.imu_attitude_sigma_rad);
  pnh.param("yaw_sigma_rad", p.yaw_sigma_rad, p.yaw_sigma_rad);
  pnh.param("yaw_error_shared_by_edges", p.yaw_error_shared_by_edges, p.yaw_error_shared_by_edges);
  pnh.param("gate_probability", p.gate_probability, p.gate_probability);
  pnh.param("max_predict_dt_s", p.max_predict_dt_s, p.max_predict_dt_s);
  pnh.param("initial_position_sigma_m", p.initial_position_sigma_m, p.initial_position_sigma_m);
  pnh.param("initial_velocity_sigma_mps", p.initial_velocity_sigma_mps,
            p.initial_velocity_sigma_mps);
  pnh.param("initial_attitude_sigma_rad", p.initial_attitude_sigma_rad,
            p.initial_attitude_sigma_rad);
  pnh.param("gravity_mps2", p.gravity_mps2, p.gravity_mps2);
  pnh.param("reinit_after_gated_s", p.reinit_after_gated_s, p.reinit_after_gated_s);
  pnh.param("reanchor_attitude_after_gated_s", p.reanchor_attitude_after_gated_s,
            p.reanchor_attitude_after_gated_s);
  loadImuGateParams(pnh, &p.imu_gate);
  return p;
}

inline void applyConfig(const HorizontalEkfConfig& c, estimation::HorizontalEkfParams* p) {
  p->accel_noise_density = c.accel_noise_density;
  p->euler_rate_noise_density = c.euler_rate_noise_density;
  p->position_random_walk = c.position_random_walk;
  p->velocity_random_walk = c.velocity_random_walk;
  p->attitude_random_walk = c.attitude_random_walk;
  p->line_alpha_sigma_rad = c.line_alpha_sigma_rad;
  p->line_beta_sigma_px = c.line_beta_sigma_px;
  p->use_tracker_covariance = c.use_tracker_covariance;
  p->imu_attitude_sigma_rad = c.imu_attitude_sigma_rad;
  p->yaw_sigma_rad = c.yaw_sigma_rad;
  p->gate_probability = c.gate_probability;
}

// The calibration must be given (no silent default camera) and every value in range.
inline std::vector<std::string> horizontalEkfConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  requireCameraKeys(pnh, &e);
  requireKeys(pnh, {"pole_diameter_m"}, "the pole's diameter sets the range", &e);
  const std::vector<std::string> v = param_validation::validate(loadHorizontalEkfParams(pnh));
  e.insert(e.end(), v.begin(), v.end());
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
