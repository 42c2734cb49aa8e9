// The MikroKopter bridge's start-up check and the readers of config/mikrokopter.yaml that the
// standalone bridge and the simulators share, through the tables (mikrokopter_param_table.h,
// params/node_settings.h), so that all of them read it the same way.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "pole_quad/mikrokopter/mikrokopter_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace mikrokopter_ros {

static_assert(nodelets_ros::detail::HasCoreValidate<mikrokopter::LinkParams>::value &&
              nodelets_ros::detail::HasCoreValidate<mikrokopter::CommandScaling>::value &&
              nodelets_ros::detail::HasCoreValidate<mikrokopter::SampleConditionerParams>::value &&
              nodelets_ros::detail::HasCoreValidate<mikrokopter::AnalogMap>::value &&
              nodelets_ros::detail::HasCoreValidate<mikrokopter::BridgeSafetyParams>::value);

inline mikrokopter::AnalogMap loadAnalogMap(const ros::NodeHandle& nh) {
  return nodelets_ros::load(nh, mikrokopter::analogMapParamTable());
}
inline mikrokopter::CommandScaling loadCommandScaling(const ros::NodeHandle& nh) {
  return nodelets_ros::load(nh, mikrokopter::commandScalingParamTable());
}
inline mikrokopter::LinkParams loadLinkParams(const ros::NodeHandle& nh) {
  return nodelets_ros::load(nh, mikrokopter::linkParamTable());
}
inline params::BridgeNodeSettings loadBridgeNodeSettings(const ros::NodeHandle& nh) {
  return nodelets_ros::load(nh, params::bridgeNodeSettingsTable());
}

// Everything wrong with the bridge's parameters (empty: it may start).
inline std::vector<std::string> bridgeConfigErrors(const ros::NodeHandle& nh) {
  return nodelets_ros::configErrors(
      nh, mikrokopter::linkParamTable(), mikrokopter::commandScalingParamTable(),
      mikrokopter::sampleConditionerParamTable(), mikrokopter::analogMapParamTable(),
      params::bridgeNodeSettingsTable(), mikrokopter::bridgeSafetyParamTable());
}

}  // namespace mikrokopter_ros
}  // namespace pole_quad
