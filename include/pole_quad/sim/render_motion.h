// Test motions for the renderer: the 4-DOF sinusoidal motion of the paper's simulation
// (Fig. 6: x, y, roll, pitch oscillating about a hover 1.2 m in front of the pole), used
// by the vision tests, benchmarks and `track_images --synthetic` to score the tracker.
#pragma once

#include <cmath>

namespace pole_quad {
namespace sim {

struct VehiclePose {
  double x_m = -1.2, y_m = 0.0, z_m = -1.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
};

struct SinusoidalMotion {
  double hover_x_m = -1.2;  // mean stand-off (W x) [m]
  double hover_z_m = -1.0;  // height (W z, down) [m]
  double amp_x_m = 0.15, freq_x_hz = 0.10;
  double amp_y_m = 0.20, freq_y_hz = 0.15;
  double amp_roll_rad = 0.087, freq_roll_hz = 0.35;  // 5 deg
  double amp_pitch_rad = 0.087, freq_pitch_hz = 0.25;
  double amp_yaw_rad = 0.0, freq_yaw_hz = 0.0;

  VehiclePose at(double t_s) const {
    constexpr double k2Pi = 6.283185307179586;
    VehiclePose p;
    p.x_m = hover_x_m + amp_x_m * std::sin(k2Pi * freq_x_hz * t_s);
    p.y_m = amp_y_m * std::sin(k2Pi * freq_y_hz * t_s + 0.5);
    p.z_m = hover_z_m;
    p.roll_rad = amp_roll_rad * std::sin(k2Pi * freq_roll_hz * t_s + 1.0);
    p.pitch_rad = amp_pitch_rad * std::sin(k2Pi * freq_pitch_hz * t_s + 2.0);
    p.yaw_rad = amp_yaw_rad * std::sin(k2Pi * freq_yaw_hz * t_s);
    return p;
  }
};

}  // namespace sim
}  // namespace pole_quad
