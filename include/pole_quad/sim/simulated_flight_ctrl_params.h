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
  int baud = 57600;         // [bit/s] 8N1; the FC never sends faster than the wire allows
  uint8_t address = 1;      // [-] answers as FlightCtrl ('b')
  double stick_gain = 4.0;  // [stick units / ExternControl unit] (firmware STICK_GAIN)
  // The stock firmware's watchdog (uart.c sets PcZugriff = 255 on every frame it decodes, of
  // any command; fc.c/main.c count it down every 20 ms and at 0 clear ExternControl.Config):
  // 255 x 20 ms = 5.1 s without ANY frame from the computer -> back to the RC input. A
  // computer that still renews its debug subscription ('d') keeps the last ExternControl
  // applied. extern_timeout_any_frame false: only 'b' frames reset it (the model before).
  double extern_timeout_s = 5.1;         // [s]
  bool extern_timeout_any_frame = true;  // [-] every decoded frame resets the watchdog
  // fc.c: "if(ExternControl.Config & 0x01 && Parameter_ExternalControl > 128) { StickNick +=
  // ExternControl.Nick * Stick_P; ...; if(ExternControl.Gas < StickGas) StickGas =
  // ExternControl.Gas; }": the computer's nick, roll and yaw are ADDED to the pilot's sticks and
  // its gas can only lower the pilot's throttle stick. false: ExternControl replaces the sticks.
  bool external_adds_to_sticks = true;  // [-]
  // The RC pilot's throttle stick until setRcInput says otherwise: at the top, so the
  // computer's gas applies unchanged (min(external, stick)).
  uint8_t rc_throttle_stick = 255;              // [gas units]
  double debug_subscription_s = 4.0;            // [s] no 'd' for this long -> D stream stops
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
