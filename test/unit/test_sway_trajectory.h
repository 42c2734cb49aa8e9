// The recorded flight of the replay test and the evaluation benchmark: the vehicle 1.2 m in front
// of the pole, 1 m high, swaying 5 cm in x at 0.5 Hz and 3 cm in y at 0.4 Hz (exact derivatives).
#pragma once

#include <cmath>

#include "pole_quad/sim/quadrotor_plant.h"

namespace sway_test {

inline pole_quad::sim::PlantState stateAt(double t) {
  const double w1 = 2 * M_PI * 0.5, w2 = 2 * M_PI * 0.4;
  pole_quad::sim::PlantState s;
  s.t = t;
  s.position_m << -1.2 + 0.05 * std::sin(w1 * t), 0.03 * std::sin(w2 * t), -1.0;
  s.velocity_mps << 0.05 * w1 * std::cos(w1 * t), 0.03 * w2 * std::cos(w2 * t), 0.0;
  s.accel_mps2 << -0.05 * w1 * w1 * std::sin(w1 * t), -0.03 * w2 * w2 * std::sin(w2 * t), 0.0;
  return s;
}

}  // namespace sway_test
