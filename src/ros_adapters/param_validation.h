// Start-up configuration checks for the parameter structs of the areas whose core
// headers this adapter layer does not own: camera intrinsics, the pole, the horizontal EKF and
// altitude KF, and the MikroKopter link. ROS-free (unit-tested without a master); each returns
// one "name = value (must be ...)" message per wrong value, empty when all is well. The control
// and vision structs have their own control::validate / vision::validate in the core.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"

namespace pole_quad {
namespace param_validation {

using Errors = std::vector<std::string>;

inline std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
// NaN fails every check (comparisons with it are false).
inline void range(Errors* e, const std::string& name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    e->push_back(name + " = " + num(v) + " (must be in [" + num(lo) + ", " + num(hi) + "])");
  }
}
inline void positive(Errors* e, const std::string& name, double v, double hi) {
  if (!(v > 0.0 && v <= hi)) {
    e->push_back(name + " = " + num(v) + " (must be in (0, " + num(hi) + "])");
  }
}
inline void append(Errors* to, const Errors& from) {
  to->insert(to->end(), from.begin(), from.end());
}

// camera/* of the tracker's and the EKF's YAML (prefix "camera/").
inline Errors validate(const geometry::CameraIntrinsics& c, const std::string& prefix = "camera/") {
  Errors e;
  range(&e, prefix + "width", c.width, 16, 8192);
  range(&e, prefix + "height", c.height, 16, 8192);
  positive(&e, prefix + "fx", c.fx, 1e5);
  positive(&e, prefix + "fy", c.fy, 1e5);
  range(&e, prefix + "u0", c.u0, 0.0, c.width);
  range(&e, prefix + "v0", c.v0, 0.0, c.height);
  return e;
}

// The calibration must be for the image size the driver streams (a calibration for another
// mode describes another field of view; scaling it hides binning and cropping).
inline Errors validateCalibrationSize(int calib_width, int calib_height, int mode_width,
                                      int mode_height, const std::string& source) {
  Errors e;
  if (calib_width <= 0 || calib_height <= 0) {
    e.push_back("camera_info_url = " + source +
                " (no calibration: the file is missing, unreadable or has no image size)");
  } else if (calib_width != mode_width || calib_height != mode_height) {
    e.push_back("camera_info_url = " + source + " (calibrated for " + std::to_string(calib_width) +
                "x" + std::to_string(calib_height) + ", but width x height = " +
                std::to_string(mode_width) + "x" + std::to_string(mode_height) + ")");
  }
  return e;
}

inline Errors validate(const geometry::PoleParams& p, const std::string& name = "pole_diameter_m") {
  Errors e;
  positive(&e, name, p.diameter_m, 2.0);
  return e;
}

inline Errors validate(const estimation::HorizontalEkfParams& p) {
  Errors e = validate(p.camera);
  append(&e, validate(p.pole));
  // Ranges are cfg/HorizontalEkf.cfg's where a value is reconfigurable.
  positive(&e, "accel_noise_density", p.accel_noise_density, 10.0);
  positive(&e, "euler_rate_noise_density", p.euler_rate_noise_density, 5.0);
  range(&e, "position_random_walk", p.position_random_walk, 0.0, 1.0);
  range(&e, "velocity_random_walk", p.velocity_random_walk, 0.0, 1.0);
  range(&e, "attitude_random_walk", p.attitude_random_walk, 0.0, 1.0);
  positive(&e, "line_alpha_sigma_rad", p.line_alpha_sigma_rad, 1.0);
  positive(&e, "line_beta_sigma_px", p.line_beta_sigma_px, 100.0);
  range(&e, "line_sigma_floor_fraction", p.line_sigma_floor_fraction, 0.0, 1.0);
  positive(&e, "imu_attitude_sigma_rad", p.imu_attitude_sigma_rad, 1.0);
  range(&e, "yaw_sigma_rad", p.yaw_sigma_rad, 0.0, 1.0);
  range(&e, "gate_probability", p.gate_probability, 0.5, 0.999999999);
  positive(&e, "max_predict_dt_s", p.max_predict_dt_s, 5.0);
  positive(&e, "initial_position_sigma_m", p.initial_position_sigma_m, 10.0);
  positive(&e, "initial_velocity_sigma_mps", p.initial_velocity_sigma_mps, 10.0);
  positive(&e, "initial_attitude_sigma_rad", p.initial_attitude_sigma_rad, 1.0);
  range(&e, "gravity_mps2", p.gravity_mps2, 9.7, 9.9);
  return e;
}

inline Errors validate(const estimation::AltitudeKfParams& p) {
  Errors e;
  positive(&e, "accel_noise_density", p.accel_noise_density, 10.0);
  range(&e, "velocity_random_walk", p.velocity_random_walk, 0.0, 1.0);
  positive(&e, "sonar_sigma_m", p.sonar_sigma_m, 1.0);
  range(&e, "sonar_min_range_m", p.sonar_min_range_m, 0.0, 10.0);
  range(&e, "sonar_max_range_m", p.sonar_max_range_m, 0.0, 20.0);
  if (!(p.sonar_min_range_m < p.sonar_max_range_m)) {
    e.push_back("sonar_max_range_m = " + num(p.sonar_max_range_m) +
                " (must exceed sonar_min_range_m = " + num(p.sonar_min_range_m) + ")");
  }
  positive(&e, "max_tilt_rad", p.max_tilt_rad, 1.5);
  range(&e, "gate_probability", p.gate_probability, 0.5, 0.999999999);
  positive(&e, "max_predict_dt_s", p.max_predict_dt_s, 5.0);
  positive(&e, "initial_velocity_sigma_mps", p.initial_velocity_sigma_mps, 10.0);
  range(&e, "gravity_mps2", p.gravity_mps2, 9.7, 9.9);
  range(&e, "sonar_scale", p.sonar_scale, 0.5, 2.0);
  range(&e, "sonar_offset_m", p.sonar_offset_m, -1.0, 1.0);
  return e;
}

// The rates a Linux serial port accepts (termios B-constants); Boost.Asio refuses others.
inline bool isStandardBaud(int baud) {
  static const int kRates[] = {1200,    2400,    4800,    9600,    19200,   38400,   57600,
                               115200,  230400,  460800,  500000,  576000,  921600,  1000000,
                               1152000, 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};
  for (int r : kRates) {
    if (baud == r) return true;
  }
  return false;
}

inline Errors validate(const mikrokopter::LinkParams& p) {
  Errors e;
  if (!isStandardBaud(p.baud)) {
    e.push_back("baud = " + std::to_string(p.baud) +
                " (not a serial rate the port accepts: 9600, 19200, 38400, 57600, 115200, ...)");
  }
  range(&e, "min_frame_gap_s", p.min_frame_gap_s, 0.0, 0.1);
  // The 'd' request carries the interval in 10 ms units in one byte.
  range(&e, "debug_interval_s", p.debug_interval_s, 0.01, 2.55);
  // The FlightCtrl drops the subscription after 4 s without a renewal.
  positive(&e, "debug_renew_s", p.debug_renew_s, 3.9);
  positive(&e, "watchdog_timeout_s", p.watchdog_timeout_s, 1.0);
  positive(&e, "release_repeat_s", p.release_repeat_s, 1.0);
  range(&e, "release_repeats", p.release_repeats, 1, 20);
  positive(&e, "stale_timeout_s", p.stale_timeout_s, 10.0);
  return e;
}

inline Errors validate(const mikrokopter::CommandScaling& s) {
  Errors e;
  positive(&e, "nick_units_per_rad", s.nick_units_per_rad, 1000.0);
  positive(&e, "roll_units_per_rad", s.roll_units_per_rad, 1000.0);
  positive(&e, "yaw_units_per_radps", s.yaw_units_per_radps, 1000.0);
  for (const auto& k :
       {std::make_pair("nick_sign", s.nick_sign), std::make_pair("roll_sign", s.roll_sign),
        std::make_pair("yaw_sign", s.yaw_sign)}) {
    if (k.second != 1.0 && k.second != -1.0) {
      e.push_back(std::string(k.first) + " = " + num(k.second) + " (must be 1 or -1)");
    }
  }
  range(&e, "gas_min", s.gas_min, 0.0, 255.0);
  range(&e, "gas_max", s.gas_max, 0.0, 255.0);
  if (!(s.gas_min < s.gas_max)) {
    e.push_back("gas_max = " + num(s.gas_max) + " (must exceed gas_min = " + num(s.gas_min) + ")");
  }
  positive(&e, "max_angle_units", s.max_angle_units, 127.0);
  return e;
}

}  // namespace param_validation
}  // namespace pole_quad
