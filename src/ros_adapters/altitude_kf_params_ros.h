// Fills estimation::AltitudeKfParams (eq. 21-22) from the parameter server
// (config/altitude_kf.yaml) and from a dynamic_reconfigure AltitudeKfConfig (cfg/AltitudeKf.cfg,
// the same names), both through the table (estimation_param_table.h).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/AltitudeKfConfig.h"
#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

inline estimation::AltitudeKfParams loadAltitudeKfParams(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  estimation::AltitudeKfParams p;
  const std::vector<std::string> e = loadParams(pnh, estimation::altitudeKfParamTable(), &p);
  if (errors) append(errors, e);
  return p;
}

inline params::AltitudeKfNodeSettings loadAltitudeKfNodeSettings(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  params::AltitudeKfNodeSettings s;
  const std::vector<std::string> e = loadParams(pnh, params::altitudeKfNodeSettingsTable(), &s);
  if (errors) append(errors, e);
  return s;
}

inline void applyConfig(const AltitudeKfConfig& c, estimation::AltitudeKfParams* p) {
  applyReconfigurable(c, estimation::altitudeKfParamTable(), p);
}

inline std::vector<std::string> altitudeKfConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  append(&e, estimation::validate(loadAltitudeKfParams(pnh, &e)));
  append(&e, params::validate(params::altitudeKfNodeSettingsTable(),
                              loadAltitudeKfNodeSettings(pnh, &e)));
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
