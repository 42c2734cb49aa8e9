// Parameters of the simulated MikroKopter FlightCtrl (simulated_flight_ctrl.h): link speed,
// the firmware's timeouts, the Analog map it fills (the same struct the bridge reads), and the
// eq. 23 attitude model it applies ExternControl to.
#pragma once

#include <cstdint>

#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"
#include "pole_quad/sim/attitude_model.h"

namespace pole_quad {
namespace sim {

struct SimulatedFlightCtrlParams {
  int baud = 57600;                   // [bit/s] 8N1; the FC never sends faster than the wire allows
  uint8_t address = 1;                // [-] answers as FlightCtrl ('b')
  double stick_gain = 4.0;            // [stick units / ExternControl unit] (firmware STICK_GAIN)
  double extern_timeout_s = 5.0;      // [s] no 'b' for this long -> back to RC input
  double debug_subscription_s = 4.0;  // [s] no 'd' for this long -> D stream stops
  double yaw_rate_radps_per_unit = 1.0 / 40.0;  // [rad/s per ExternControl yaw unit]
  double range_m = 1.0;                         // [m] simulated sonar (altitude channel)
  double voltage_v = 12.0;                      // [V] battery
  double gravity_mps2 = 9.80665;                // [m/s^2]
  uint64_t seed = 1;                            // [-] seed of the garbage generator
  mikrokopter::VersionInfo version{0, 84, 11, 0, 2, {0, 0, 0, 0, 0}};  // reported by 'V'
  mikrokopter::AnalogMap analog;  // where each value goes in Analog[]
  AttitudeModelParams attitude;   // eq. 23, used for nick and roll
};

}  // namespace sim
}  // namespace pole_quad
