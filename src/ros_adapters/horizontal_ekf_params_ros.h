// The horizontal EKF's start-up check: estimation::HorizontalEkfParams (eq. 10-20), its cycle
// and the node's settings, read from config/horizontal_ekf.yaml (camera/* as the tracker's)
// through their tables (estimation_param_table.h); cfg/HorizontalEkf.cfg carries the same names.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

// The calibration must be given (no silent default camera) and every value in range.
inline std::vector<std::string> horizontalEkfConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  requireCameraKeys(pnh, &e);
  requireKeys(pnh, {"pole_diameter_m"}, "the pole's diameter sets the range", &e);
  append(&e, configErrors(pnh, estimation::horizontalEkfParamTable(),
                          estimation::horizontalCycleParamTable(),
                          params::horizontalEkfNodeSettingsTable()));
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
