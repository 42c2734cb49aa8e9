// The one place that fills estimation::AltitudeKfParams (eq. 21-22) from the parameter
// server (config/altitude_kf.yaml) and from a dynamic_reconfigure AltitudeKfConfig
// (cfg/AltitudeKf.cfg, the same names).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/AltitudeKfConfig.h"
#include "pole_quad/estimation/estimation_params.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/imu_gate_params_ros.h"
#include "ros_adapters/param_validation.h"

namespace pole_quad {
namespace nodelets_ros {

inline estimation::AltitudeKfParams loadAltitudeKfParams(const ros::NodeHandle& pnh) {
  estimation::AltitudeKfParams p;
  pnh.param("accel_noise_density", p.accel_noise_density, p.accel_noise_density);
  pnh.param("velocity_random_walk", p.velocity_random_walk, p.velocity_random_walk);
  pnh.param("sonar_sigma_m", p.sonar_sigma_m, p.sonar_sigma_m);
  pnh.param("sonar_min_range_m", p.sonar_min_range_m, p.sonar_min_range_m);
  pnh.param("sonar_max_range_m", p.sonar_max_range_m, p.sonar_max_range_m);
  pnh.param("max_tilt_rad", p.max_tilt_rad, p.max_tilt_rad);
  pnh.param("gate_probability", p.gate_probability, p.gate_probability);
  pnh.param("max_predict_dt_s", p.max_predict_dt_s, p.max_predict_dt_s);
  pnh.param("initial_velocity_sigma_mps", p.initial_velocity_sigma_mps,
            p.initial_velocity_sigma_mps);
  pnh.param("gravity_mps2", p.gravity_mps2, p.gravity_mps2);
  pnh.param("sonar_scale", p.sonar_scale, p.sonar_scale);
  pnh.param("sonar_offset_m", p.sonar_offset_m, p.sonar_offset_m);
  loadImuGateParams(pnh, &p.imu_gate);
  return p;
}

inline void applyConfig(const AltitudeKfConfig& c, estimation::AltitudeKfParams* p) {
  p->accel_noise_density = c.accel_noise_density;
  p->velocity_random_walk = c.velocity_random_walk;
  p->sonar_sigma_m = c.sonar_sigma_m;
  p->gate_probability = c.gate_probability;
  p->sonar_scale = c.sonar_scale;
  p->sonar_offset_m = c.sonar_offset_m;
}

inline std::vector<std::string> altitudeKfConfigErrors(const ros::NodeHandle& pnh) {
  return param_validation::validate(loadAltitudeKfParams(pnh));
}

}  // namespace nodelets_ros
}  // namespace pole_quad
