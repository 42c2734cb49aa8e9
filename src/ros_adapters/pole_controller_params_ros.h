// The pole controller's start-up check: control::ServoParams (section V, eq. 24), the joystick,
// the servo cycle, the initial set-point and the node's settings, read from
// config/pole_controller.yaml through their tables (control_param_table.h);
// cfg/PoleController.cfg carries the same names.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/control/control_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

static_assert(detail::HasCoreValidate<control::ServoParams>::value &&
              detail::HasCoreValidate<control::JoystickParams>::value &&
              detail::HasCoreValidate<control::ServoCycleParams>::value);

inline std::vector<std::string> controllerConfigErrors(const ros::NodeHandle& pnh) {
  return configErrors(pnh, control::servoParamTable(), control::joystickParamTable(),
                      control::servoCycleParamTable(), control::setpointParamTable(),
                      params::controllerNodeSettingsTable());
}

}  // namespace nodelets_ros
}  // namespace pole_quad
