// Start-up configuration checks of the camera intrinsics, the pole, both filters and the
// MikroKopter link, under the names the adapters and tests have used. ROS-free (unit-tested
// without a master). The ranges and defaults live in the core's parameter tables
// (pole_quad/<area>/<area>_param_table.h); these forward to the core's validate(), which adds
// the cross-field checks. Each returns one "name = value (must be ...)" message per wrong
// value, empty when all is well.
#pragma once

#include <string>
#include <vector>

#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/geometry/geometry_param_table.h"
#include "pole_quad/mikrokopter/mikrokopter_param_table.h"

namespace pole_quad {
namespace param_validation {

using Errors = std::vector<std::string>;

inline void append(Errors* to, const Errors& from) {
  to->insert(to->end(), from.begin(), from.end());
}

// camera/* of the tracker's and the EKF's YAML (prefix "camera/").
inline Errors validate(const geometry::CameraIntrinsics& c, const std::string& prefix = "camera/") {
  return geometry::validate(c, prefix);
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

inline Errors validate(const geometry::PoleParams& p) {
  return params::validate(geometry::poleParamTable(), p);
}
inline Errors validate(const estimation::HorizontalEkfParams& p) { return estimation::validate(p); }
inline Errors validate(const estimation::AltitudeKfParams& p) { return estimation::validate(p); }
inline bool isStandardBaud(int baud) { return mikrokopter::isStandardBaud(baud); }
inline Errors validate(const mikrokopter::LinkParams& p) { return mikrokopter::validate(p); }
inline Errors validate(const mikrokopter::CommandScaling& s) { return mikrokopter::validate(s); }

}  // namespace param_validation
}  // namespace pole_quad
