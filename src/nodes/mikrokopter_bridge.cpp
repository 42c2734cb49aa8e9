// Standalone MikroKopter bridge: pole_quad/MikroKopterBridgeNodelet in a process of its own
// (ros_adapters/nodelet_as_node.h).
// A wrong configuration value is logged as FATAL and the process exits with status 2.
#include <ros/node_handle.h>

#include <climits>
#include <cstdlib>

#include <boost/asio/serial_port.hpp>
#include <string>
#include <vector>

#include "ros_adapters/mikrokopter_params_ros.h"
#include "ros_adapters/nodelet_as_node.h"

namespace {

// The static checks, and - when the device is there now - whether it accepts the baud rate
// (the nodelet finds out only on its io thread, where it can refuse but not exit).
std::vector<std::string> bridgeErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e = pole_quad::mikrokopter_ros::bridgeConfigErrors(pnh);
  if (!e.empty()) return e;
  const std::string device = pole_quad::mikrokopter_ros::loadBridgeNodeSettings(pnh).device;
  const int baud = pole_quad::mikrokopter_ros::loadLinkParams(pnh).baud;
  // A pseudo-terminal (the simulated FlightCtrl) accepts any rate, and opening and closing its
  // slave here would hang up the simulator's end: not probed.
  char real[PATH_MAX];
  if (::realpath(device.c_str(), real) && std::string(real).rfind("/dev/pts/", 0) == 0) return e;
  boost::asio::io_context io;
  boost::asio::serial_port port(io);
  boost::system::error_code ec;
  port.open(device, ec);
  if (ec) return e;  // absent or busy: the nodelet keeps retrying, as for a replugged link
  port.set_option(boost::asio::serial_port_base::baud_rate(baud), ec);
  if (ec)
    e.push_back("baud = " + std::to_string(baud) + " (" + device + " refuses it: " + ec.message() +
                ")");
  port.close(ec);
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  return pole_quad::nodelets_ros::runNodeletAsNode(
      argc, argv, "mikrokopter_bridge", "pole_quad/MikroKopterBridgeNodelet", bridgeErrors);
}
