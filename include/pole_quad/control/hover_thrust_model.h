// Steady-state hover thrust as a function of battery voltage (section V-B, ref. [20]):
// the cubic u_off(V) that feeds eq. 24, and its least-squares fit from logged pairs.
#pragma once

#include <vector>

#include "pole_quad/control/control_params.h"

namespace pole_quad {
namespace control {

// u_off for a measured voltage, with the voltage clamped to the model's range.
double hoverThrust(const HoverThrustParams& p, double voltage_v);

// Fits the cubic to (voltage, hover thrust) samples; false when fewer than 4 distinct
// voltages are given.
bool fitHoverThrust(const std::vector<double>& voltage_v, const std::vector<double>& thrust,
                    HoverThrustParams* out);

}  // namespace control
}  // namespace pole_quad
