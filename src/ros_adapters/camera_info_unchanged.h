// Whether a camera/camera_info message repeats the calibration of one already handled: every
// field a calibration is converted from (cameraFromCalibration: size, K, D and its model) and
// the ones the tracker refuses (binning, region of interest). The camera publishes its
// calibration with every image; a subscriber that handled the same fields before can skip the
// conversion, which would give it the same result again. Compared with ==: a NaN never repeats
// (it is converted and refused each time, as before).
#pragma once

#include <sensor_msgs/CameraInfo.h>

namespace pole_quad {
namespace nodelets_ros {

inline bool sameCalibrationFields(const sensor_msgs::CameraInfo& a,
                                  const sensor_msgs::CameraInfo& b) {
  const sensor_msgs::RegionOfInterest &r = a.roi, &s = b.roi;
  return a.width == b.width && a.height == b.height && a.K == b.K && a.D == b.D &&
         a.distortion_model == b.distortion_model && a.binning_x == b.binning_x &&
         a.binning_y == b.binning_y && r.x_offset == s.x_offset && r.y_offset == s.y_offset &&
         r.width == s.width && r.height == s.height && r.do_rectify == s.do_rectify;
}

// The last message whose calibration a subscriber holds: null before the first.
inline bool repeatsCalibration(const sensor_msgs::CameraInfo::ConstPtr& held,
                               const sensor_msgs::CameraInfo& m) {
  return held != nullptr && sameCalibrationFields(*held, m);
}

}  // namespace nodelets_ros
}  // namespace pole_quad
