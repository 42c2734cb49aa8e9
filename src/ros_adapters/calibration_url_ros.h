// Where a camera_info_url points on disk, by camera_info_manager's rules, so that the file can
// be checked (camera::calibrationFileErrors) before camera_info_manager parses it: that parser
// aborts the process on some malformed matrices (camera/calibration_file_check.h).
#pragma once

#include <camera_info_manager/camera_info_manager.h>
#include <ros/package.h>

#include <cstdlib>
#include <string>
#include <vector>

#include <boost/algorithm/string/predicate.hpp>

#include "pole_quad/camera/calibration_file_check.h"

namespace pole_quad {
namespace nodelets_ros {

// The local file camera_info_manager reads for url: ${NAME} and ${ROS_HOME} substituted by the
// manager itself; "" means ${ROS_HOME}/camera_info/<name>.yaml; file:// and package:// as the
// manager resolves them. Empty for a URL that names no readable local file (an unknown package,
// flash:, anything else): the manager refuses those without parsing anything.
inline std::string calibrationFilePath(camera_info_manager::CameraInfoManager& manager,
                                       const std::string& url, const std::string& camera_name) {
  const std::string resolved = manager.resolveURL(url, camera_name);
  if (resolved.empty()) {
    const char* home = std::getenv("ROS_HOME");
    const char* user = std::getenv("HOME");
    const std::string ros_home = home ? std::string(home) : std::string(user ? user : "") + "/.ros";
    return ros_home + "/camera_info/" + camera_name + ".yaml";
  }
  const std::string file = "file://", package = "package://";
  if (boost::istarts_with(resolved, file)) return resolved.substr(file.size());
  if (!boost::istarts_with(resolved, package)) return "";
  const std::string rest = resolved.substr(package.size());
  const std::size_t slash = rest.find('/');
  if (slash == std::string::npos) return "";
  const std::string root = ros::package::getPath(rest.substr(0, slash));
  return root.empty() ? "" : root + rest.substr(slash);
}

// The shape errors of the calibration file behind url (none when there is no such file).
inline std::vector<std::string> calibrationUrlErrors(
    camera_info_manager::CameraInfoManager& manager, const std::string& url,
    const std::string& camera_name) {
  const std::string path = calibrationFilePath(manager, url, camera_name);
  if (path.empty()) return {};
  std::vector<std::string> errors;
  for (const std::string& e : camera::calibrationFileErrors(path)) {
    errors.push_back("camera_info_url: " + e);
  }
  return errors;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
