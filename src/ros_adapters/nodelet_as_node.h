// The standalone node shells of src/nodes/: one nodelet loaded into its own process, with the
// node's name, remappings and private parameters, for use without a nodelet manager. The
// configuration is checked before loading, because only a process can refuse with an exit
// status: a nodelet in a manager can merely advertise nothing.
#pragma once

#include <nodelet/loader.h>
#include <ros/ros.h>

#include <string>
#include <vector>

#include "ros_adapters/config_check_ros.h"

namespace pole_quad {
namespace nodelets_ros {

// What a shell checks on the node's private namespace; empty when it may start.
using ConfigCheck = std::vector<std::string> (*)(const ros::NodeHandle& pnh);

// main() of a shell: exit 2 when `check` finds a wrong value (each logged as FATAL), 1 when
// the nodelet `type` cannot be loaded, 0 at shutdown.
inline int runNodeletAsNode(int argc, char** argv, const char* name, const char* type,
                            ConfigCheck check) {
  ros::init(argc, argv, name);
  {
    ros::NodeHandle pnh("~");
    if (refuseToStart(ros::this_node::getName(), check(pnh))) return 2;
  }
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv;
  if (!loader.load(ros::this_node::getName(), type, remappings, my_argv)) {
    ROS_FATAL("%s: could not load %s", name, type);
    return 1;
  }
  ros::spin();
  return 0;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
