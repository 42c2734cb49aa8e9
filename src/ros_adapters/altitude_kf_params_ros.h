// The altitude KF's start-up check: estimation::AltitudeKfParams (eq. 21-22) and the node's
// settings, read from config/altitude_kf.yaml through their tables (estimation_param_table.h);
// cfg/AltitudeKf.cfg carries the same names.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

static_assert(detail::HasCoreValidate<estimation::AltitudeKfParams>::value);

inline std::vector<std::string> altitudeKfConfigErrors(const ros::NodeHandle& pnh) {
  return configErrors(pnh, estimation::altitudeKfParamTable(),
                      params::altitudeKfNodeSettingsTable());
}

}  // namespace nodelets_ros
}  // namespace pole_quad
