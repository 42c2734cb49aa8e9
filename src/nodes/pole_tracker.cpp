// Standalone pole_tracker: loads pole_quad/PoleTrackerNodelet into this process, with the node's
// name, remappings and private parameters, for use without a nodelet manager.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "pole_tracker");
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv;
  if (!loader.load(ros::this_node::getName(), "pole_quad/PoleTrackerNodelet", remappings,
                   my_argv)) {
    ROS_FATAL("pole_tracker: could not load pole_quad/PoleTrackerNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
