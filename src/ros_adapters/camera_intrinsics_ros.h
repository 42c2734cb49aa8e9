// Reads the front camera's pinhole intrinsics (geometry::CameraIntrinsics, eq. 6) from a
// node's private parameters camera/{fx, fy, u0, v0, width, height}; the tracker and the EKF
// read the same keys from their YAML so that both see one calibration.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/geometry/camera_model.h"

namespace pole_quad {
namespace nodelets_ros {

inline geometry::CameraIntrinsics loadCameraIntrinsics(const ros::NodeHandle& pnh) {
  geometry::CameraIntrinsics c;
  pnh.param("camera/fx", c.fx, c.fx);
  pnh.param("camera/fy", c.fy, c.fy);
  pnh.param("camera/u0", c.u0, c.u0);
  pnh.param("camera/v0", c.v0, c.v0);
  pnh.param("camera/width", c.width, c.width);
  pnh.param("camera/height", c.height, c.height);
  return c;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
