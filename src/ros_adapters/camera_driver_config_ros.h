// Start-up check of the camera driver's configuration: the calibration file at
// ~camera_info_url must have the matrix shapes camera_calibration_parsers can read (for every
// source: the driver's own camera_info_manager parses it later, and a bad shape aborts the
// manager process); for the live camera it must exist and be for the mode the driver streams
// (~width x ~height). Recorded footage (~source file) keeps the driver's scaling of another
// size's calibration, since the footage's size is only known once it is read.
#pragma once

#include <camera_info_manager/camera_info_manager.h>
#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "pole_quad/camera/camera_param_table.h"
#include "ros_adapters/calibration_url_ros.h"
#include "ros_adapters/param_table_ros.h"
#include "ros_adapters/param_validation.h"

namespace pole_quad {
namespace nodelets_ros {

inline std::vector<std::string> cameraDriverConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e = configErrors(pnh, camera::cameraDriverParamTable());
  if (!e.empty()) return e;  // a source or mode that is not one: the calibration is moot
  const camera::CameraDriverParams p = load(pnh, camera::cameraDriverParamTable());
  const std::string& source = p.source;
  const int width = p.capture.width, height = p.capture.height;
  const std::string& url = p.camera_info_url;
  const std::string& name = p.camera_name;
  // A short-lived manager: the same URL resolution and file parser the driver uses. It loads
  // nothing until asked, so the shapes are checked before its parser sees the file.
  camera_info_manager::CameraInfoManager manager(ros::NodeHandle(pnh, "calibration_check"), name);
  const std::vector<std::string> shape = calibrationUrlErrors(manager, url, name);
  e.insert(e.end(), shape.begin(), shape.end());
  if (!shape.empty()) return e;
  if (source != "v4l2" || !p.require_matching_calibration) return e;
  sensor_msgs::CameraInfo info;
  if (manager.validateURL(url) && manager.loadCameraInfo(url)) info = manager.getCameraInfo();
  const std::vector<std::string> s = param_validation::validateCalibrationSize(
      static_cast<int>(info.width), static_cast<int>(info.height), width, height, url);
  e.insert(e.end(), s.begin(), s.end());
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
