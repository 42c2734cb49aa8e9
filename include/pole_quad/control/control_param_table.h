// Parameter tables (params/param_table.h) of the pole controller: the servo loops, envelope and
// lost-vision policy, the servo cycle, the joystick and the initial set-point, named as
// config/pole_controller.yaml spells them.
#pragma once

#include "pole_quad/control/control_params.h"
#include "pole_quad/control/pole_servo_controller.h"
#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace control {

const params::Table<ServoParams>& servoParamTable();
const params::Table<ServoCycleParams>& servoCycleParamTable();
const params::Table<JoystickParams>& joystickParamTable();  // names under "joystick/"
const params::Table<Setpoint>& setpointParamTable();        // names under "setpoint/"

std::vector<std::string> validate(const ServoCycleParams& p);

}  // namespace control
}  // namespace pole_quad
