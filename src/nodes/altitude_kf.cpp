// Standalone altitude_kf: loads pole_quad/AltitudeKfNodelet into this process, with the node's
// name, remappings and private parameters, for use without a nodelet manager.
// A wrong configuration value is logged as FATAL and the process exits with status 2.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include "ros_adapters/altitude_kf_params_ros.h"
#include "ros_adapters/config_check_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "altitude_kf");
  {
    ros::NodeHandle pnh("~");
    if (pole_quad::nodelets_ros::refuseToStart(
            ros::this_node::getName(), pole_quad::nodelets_ros::altitudeKfConfigErrors(pnh))) {
      return 2;
    }
  }
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv;
  if (!loader.load(ros::this_node::getName(), "pole_quad/AltitudeKfNodelet", remappings, my_argv)) {
    ROS_FATAL("altitude_kf: could not load pole_quad/AltitudeKfNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
