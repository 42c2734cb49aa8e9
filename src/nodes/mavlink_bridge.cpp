// Standalone MAVLink bridge: pole_quad/MavlinkBridgeNodelet in a process of its own
// (ros_adapters/nodelet_as_node.h). A wrong configuration value is logged as FATAL and the
// process exits with status 2.
#include "ros_adapters/mavlink_params_ros.h"
#include "ros_adapters/nodelet_as_node.h"

int main(int argc, char** argv) {
  return pole_quad::nodelets_ros::runNodeletAsNode(
      argc, argv, "mavlink_bridge", "pole_quad/MavlinkBridgeNodelet",
      pole_quad::mavlink_ros::mavlinkBridgeConfigErrors);
}
