// Start-up configuration checks, the ROS side: which required keys are missing, and
// the one way a node refuses to start - every wrong value logged as FATAL with the parameter's
// name and value, then nothing advertised or subscribed (nodelets) or a non-zero exit (the
// standalone shells in src/nodes/, which run the same check before loading the nodelet).
#pragma once

#include <ros/console.h>
#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

// Appends "<ns>/<key> is not set (...)" for each key absent from the private namespace.
inline void requireKeys(const ros::NodeHandle& pnh, const std::vector<std::string>& keys,
                        const std::string& why, std::vector<std::string>* errors) {
  for (const std::string& k : keys) {
    if (!pnh.hasParam(k)) errors->push_back(pnh.resolveName(k) + " is not set (" + why + ")");
  }
}

// The check of a node that sees the pole through the camera (the tracker, the EKF): the pole's
// diameter must be given, then its tables. The calibration is camera/camera_info's, not a
// parameter: without one the node publishes no lines (no silent default camera).
template <class... S>
std::vector<std::string> cameraNodeConfigErrors(const ros::NodeHandle& pnh,
                                                const std::string& diameter_why,
                                                const params::Table<S>&... tables) {
  std::vector<std::string> e;
  requireKeys(pnh, {"pole_diameter_m"}, diameter_why, &e);
  append(&e, configErrors(pnh, tables...));
  return e;
}

// Logs each error as FATAL under `who`; true when the node must not start.
inline bool refuseToStart(const std::string& who, const std::vector<std::string>& errors) {
  for (const std::string& e : errors) {
    ROS_FATAL("%s: refusing to start, invalid configuration: %s", who.c_str(), e.c_str());
  }
  return !errors.empty();
}

}  // namespace nodelets_ros
}  // namespace pole_quad
