// ~imu_gate/* parameters of the filters' IMU plausibility gate (estimation/imu_gate.h) for the
// horizontal EKF and altitude KF nodelets; defaults are the core's (estimation_params.h).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/estimation/estimation_params.h"

namespace pole_quad {
namespace nodelets_ros {

inline void loadImuGateParams(const ros::NodeHandle& pnh, estimation::ImuGateParams* g) {
  pnh.param("imu_gate/enabled", g->enabled, g->enabled);
  pnh.param("imu_gate/max_abs_angle_rad", g->max_abs_angle_rad, g->max_abs_angle_rad);
  pnh.param("imu_gate/max_abs_specific_force_mps2", g->max_abs_specific_force_mps2,
            g->max_abs_specific_force_mps2);
  pnh.param("imu_gate/max_abs_rate_radps", g->max_abs_rate_radps, g->max_abs_rate_radps);
  pnh.param("imu_gate/max_force_step_mps2", g->max_force_step_mps2, g->max_force_step_mps2);
  pnh.param("imu_gate/max_jerk_mps3", g->max_jerk_mps3, g->max_jerk_mps3);
  pnh.param("imu_gate/max_angle_step_rad", g->max_angle_step_rad, g->max_angle_step_rad);
  pnh.param("imu_gate/max_rate_step_radps", g->max_rate_step_radps, g->max_rate_step_radps);
  pnh.param("imu_gate/max_angular_accel_radps2", g->max_angular_accel_radps2,
            g->max_angular_accel_radps2);
  pnh.param("imu_gate/max_anchor_age_s", g->max_anchor_age_s, g->max_anchor_age_s);
}

}  // namespace nodelets_ros
}  // namespace pole_quad
