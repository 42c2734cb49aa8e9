// The horizontal EKF's start-up check: estimation::HorizontalEkfParams (eq. 10-20), its cycle
// and the node's settings, read from config/horizontal_ekf.yaml (camera/* as the tracker's)
// through their tables (estimation_param_table.h); cfg/HorizontalEkf.cfg carries the same names.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/config_check_ros.h"

namespace pole_quad {
namespace nodelets_ros {

static_assert(detail::HasCoreValidate<estimation::HorizontalEkfParams>::value &&
              detail::HasCoreValidate<estimation::HorizontalCycleParams>::value);

inline std::vector<std::string> horizontalEkfConfigErrors(const ros::NodeHandle& pnh) {
  return cameraNodeConfigErrors(
      pnh, "the pole's diameter sets the range", estimation::horizontalEkfParamTable(),
      estimation::horizontalCycleParamTable(), params::horizontalEkfNodeSettingsTable());
}

}  // namespace nodelets_ros
}  // namespace pole_quad
