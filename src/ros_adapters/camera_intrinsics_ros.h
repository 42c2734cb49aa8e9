// Reads the front camera's pinhole intrinsics (geometry::CameraIntrinsics, eq. 6) from a
// node's private parameters camera/{fx, fy, u0, v0, width, height} through the table loader;
// the tracker and the EKF read the same keys from their YAML so that both see one calibration.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/geometry/geometry_param_table.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

inline geometry::CameraIntrinsics loadCameraIntrinsics(const ros::NodeHandle& pnh,
                                                       std::vector<std::string>* errors = nullptr) {
  geometry::CameraIntrinsics c;
  const std::vector<std::string> e = loadParams(pnh, geometry::prefixedCameraParamTable(), &c);
  if (errors) append(errors, e);
  return c;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
