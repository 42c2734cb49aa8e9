// Standalone pole_controller: pole_quad/PoleControllerNodelet in a process of its own
// (ros_adapters/nodelet_as_node.h). A wrong configuration value is logged as FATAL and the process
// exits with status 2.
#include "ros_adapters/nodelet_as_node.h"
#include "ros_adapters/pole_controller_params_ros.h"

int main(int argc, char** argv) {
  return pole_quad::nodelets_ros::runNodeletAsNode(argc, argv, "pole_controller",
                                                   "pole_quad/PoleControllerNodelet",
                                                   pole_quad::nodelets_ros::controllerConfigErrors);
}
