// The MAVLink bridge's start-up check and loader, through its one table
// (pole_quad/mavlink/mavlink_param_table.h).
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "pole_quad/mavlink/mavlink_param_table.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace mavlink_ros {

static_assert(nodelets_ros::detail::HasCoreValidate<mavlink::MavlinkBridgeParams>::value);

inline mavlink::MavlinkBridgeParams loadMavlinkBridgeParams(const ros::NodeHandle& pnh) {
  return nodelets_ros::load(pnh, mavlink::mavlinkBridgeParamTable());
}

// Everything wrong with the bridge's parameters (empty: it may start).
inline std::vector<std::string> mavlinkBridgeConfigErrors(const ros::NodeHandle& pnh) {
  return nodelets_ros::configErrors(pnh, mavlink::mavlinkBridgeParamTable());
}

}  // namespace mavlink_ros
}  // namespace pole_quad
