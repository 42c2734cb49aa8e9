// Standalone camera driver: pole_quad/CameraDriverNodelet in a process of its own
// (ros_adapters/nodelet_as_node.h). A wrong configuration value is logged as FATAL and the process
// exits with status 2.
#include "ros_adapters/camera_driver_config_ros.h"
#include "ros_adapters/nodelet_as_node.h"

int main(int argc, char** argv) {
  return pole_quad::nodelets_ros::runNodeletAsNode(
      argc, argv, "camera_driver", "pole_quad/CameraDriverNodelet",
      pole_quad::nodelets_ros::cameraDriverConfigErrors);
}
