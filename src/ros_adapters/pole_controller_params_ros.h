// The pole controller's start-up check: control::ServoParams (section V, eq. 24), the joystick,
// the servo cycle, the initial set-point and the node's settings, read from
// config/pole_controller.yaml through their tables (control_param_table.h);
// cfg/PoleController.cfg carries the same names.
#pragma once

#include <ros/names.h>
#include <ros/node_handle.h>

#include "pole_quad/geometry/geometry_param_table.h"

#include "pole_quad/control/control_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

static_assert(detail::HasCoreValidate<control::ServoParams>::value &&
              detail::HasCoreValidate<control::JoystickParams>::value &&
              detail::HasCoreValidate<control::ServoCycleParams>::value);

// The horizontal EKF's private namespace, a sibling of the controller's (launch/onboard.launch
// names the node horizontal_ekf): the keep-out monitor uses its pole diameter and camera.
inline ros::NodeHandle ekfNodeHandle(const ros::NodeHandle& pnh) {
  return ros::NodeHandle(ros::names::parentNamespace(pnh.getNamespace()) + "/horizontal_ekf");
}

inline std::vector<std::string> controllerConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e =
      configErrors(pnh, control::servoParamTable(), control::joystickParamTable(),
                   control::servoCycleParamTable(), control::setpointParamTable(),
                   params::controllerNodeSettingsTable());
  // The stand-off against the pole the EKF is configured with (absent: the EKF's default).
  const control::ServoParams servo = load(pnh, control::servoParamTable());
  const geometry::PoleParams pole = load(ekfNodeHandle(pnh), geometry::poleParamTable());
  append(&e, control::validateStandoff(servo, pole.diameter_m));
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
