// One IMU sample as the flight controller reports it, in SI units and the paper's body
// frame (x forward, y right, z down). The accelerometer gives specific force: level and at
// rest it reads (0, 0, -g); eq. 12's a_m is the same quantity with the opposite sign
// convention, so here a_W = WRB f_B + (0, 0, g).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace pole_quad {
namespace estimation {

struct ImuSample {
  double stamp_s = 0.0;
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();         // roll, pitch, yaw
  Eigen::Vector3d body_rates_radps = Eigen::Vector3d::Zero();     // omega in B
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();  // accelerometer in B

  bool finite() const {
    return std::isfinite(stamp_s) && attitude_rad.allFinite() && body_rates_radps.allFinite() &&
           specific_force_mps2.allFinite();
  }
};

}  // namespace estimation
}  // namespace pole_quad
