// Fills control::ServoParams (section V, eq. 24), the servo cycle, the joystick and the initial
// set-point from the parameter server (config/pole_controller.yaml) and from a
// dynamic_reconfigure PoleControllerConfig (cfg/PoleController.cfg, the same names), through the
// tables (control_param_table.h).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/PoleControllerConfig.h"
#include "pole_quad/control/control_param_table.h"
#include "pole_quad/control/control_params.h"
#include "pole_quad/control/joystick_mapping.h"
#include "pole_quad/control/pole_servo_controller.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

template <class S>
S loadWith(const ros::NodeHandle& pnh, const params::Table<S>& table,
           std::vector<std::string>* errors) {
  S s;
  const std::vector<std::string> e = loadParams(pnh, table, &s);
  if (errors) append(errors, e);
  return s;
}

inline control::ServoParams loadServoParams(const ros::NodeHandle& pnh,
                                            std::vector<std::string>* errors = nullptr) {
  return loadWith(pnh, control::servoParamTable(), errors);
}
inline control::ServoCycleParams loadServoCycleParams(const ros::NodeHandle& pnh,
                                                      std::vector<std::string>* errors = nullptr) {
  return loadWith(pnh, control::servoCycleParamTable(), errors);
}
inline control::Setpoint loadInitialSetpoint(const ros::NodeHandle& pnh,
                                             std::vector<std::string>* errors = nullptr) {
  return loadWith(pnh, control::setpointParamTable(), errors);
}
// joystick/* of config/pole_controller.yaml (the F710 / Xbox layout is documented there).
inline control::JoystickParams loadJoystickParams(const ros::NodeHandle& pnh,
                                                  std::vector<std::string>* errors = nullptr) {
  return loadWith(pnh, control::joystickParamTable(), errors);
}
inline params::ControllerNodeSettings loadControllerNodeSettings(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  return loadWith(pnh, params::controllerNodeSettingsTable(), errors);
}

inline void applyConfig(const PoleControllerConfig& c, control::ServoParams* p) {
  applyReconfigurable(c, control::servoParamTable(), p);
}

// Everything wrong with the controller's configuration (empty: it may start).
inline std::vector<std::string> controllerConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  append(&e, control::validate(loadServoParams(pnh, &e)));
  append(&e, control::validate(loadJoystickParams(pnh, &e)));
  append(&e, control::validate(loadServoCycleParams(pnh, &e)));
  append(&e, params::validate(control::setpointParamTable(), loadInitialSetpoint(pnh, &e)));
  append(&e, params::validate(params::controllerNodeSettingsTable(),
                              loadControllerNodeSettings(pnh, &e)));
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
