// Attitude/thrust set-point (what the nested PI/P and altitude controllers of Sec. V output)
// -> the FlightCtrl's ExternControl payload, with the documented scaling of CommandScaling,
// and back (for the simulated FlightCtrl and for logging).
#pragma once

#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"

namespace pole_quad {
namespace mikrokopter {

struct AttitudeThrust {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rate_radps = 0.0;
  double thrust = 0.0;  // normalised 0..1
  bool valid = false;
};

// Rounds and saturates; NaN or infinite inputs give a hand-back frame (Config = 0), never a
// command built from garbage. frame is copied into ExternControl::frame.
ExternControl externControlFromCommand(const AttitudeThrust& c, const CommandScaling& s,
                                       uint8_t frame = 0);
// Inverse of the scaling (quantised values), valid = Config bit 0.
AttitudeThrust commandFromExternControl(const ExternControl& e, const CommandScaling& s);
// Config = 0, everything else 0: the FlightCtrl returns to the RC pilot's sticks.
ExternControl releaseFrame();

}  // namespace mikrokopter
}  // namespace pole_quad
