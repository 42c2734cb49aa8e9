// Reads the MikroKopter parameter structs (pole_quad/mikrokopter/mikrokopter_params.h) from the
// parameter server through their tables (mikrokopter_param_table.h), shared by the bridge
// nodelet and the simulated FlightCtrl node so that both read config/mikrokopter.yaml the same
// way.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "pole_quad/mikrokopter/mikrokopter_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace mikrokopter_ros {

template <class S>
S loadWith(const ros::NodeHandle& nh, const params::Table<S>& table,
           std::vector<std::string>* errors) {
  S s;
  const std::vector<std::string> e = nodelets_ros::loadParams(nh, table, &s);
  if (errors) nodelets_ros::append(errors, e);
  return s;
}

inline mikrokopter::AnalogMap loadAnalogMap(const ros::NodeHandle& nh,
                                            std::vector<std::string>* errors = nullptr) {
  return loadWith(nh, mikrokopter::analogMapParamTable(), errors);
}
inline mikrokopter::CommandScaling loadCommandScaling(const ros::NodeHandle& nh,
                                                      std::vector<std::string>* errors = nullptr) {
  return loadWith(nh, mikrokopter::commandScalingParamTable(), errors);
}
inline mikrokopter::LinkParams loadLinkParams(const ros::NodeHandle& nh,
                                              std::vector<std::string>* errors = nullptr) {
  return loadWith(nh, mikrokopter::linkParamTable(), errors);
}
inline mikrokopter::SampleConditionerParams loadSampleConditionerParams(
    const ros::NodeHandle& nh, std::vector<std::string>* errors = nullptr) {
  return loadWith(nh, mikrokopter::sampleConditionerParamTable(), errors);
}
inline params::BridgeNodeSettings loadBridgeNodeSettings(
    const ros::NodeHandle& nh, std::vector<std::string>* errors = nullptr) {
  return loadWith(nh, params::bridgeNodeSettingsTable(), errors);
}

// Everything wrong with the bridge's parameters (empty: it may start).
inline std::vector<std::string> bridgeConfigErrors(const ros::NodeHandle& nh) {
  std::vector<std::string> e;
  nodelets_ros::append(&e, mikrokopter::validate(loadLinkParams(nh, &e)));
  nodelets_ros::append(&e, mikrokopter::validate(loadCommandScaling(nh, &e)));
  nodelets_ros::append(&e, mikrokopter::validate(loadSampleConditionerParams(nh, &e)));
  nodelets_ros::append(&e, mikrokopter::validate(loadAnalogMap(nh, &e)));
  nodelets_ros::append(
      &e, params::validate(params::bridgeNodeSettingsTable(), loadBridgeNodeSettings(nh, &e)));
  return e;
}

}  // namespace mikrokopter_ros
}  // namespace pole_quad
