// Fills estimation::HorizontalEkfParams (eq. 10-20) and HorizontalCycleParams from the parameter
// server (config/horizontal_ekf.yaml, camera/* as the tracker's) and from a dynamic_reconfigure
// HorizontalEkfConfig (cfg/HorizontalEkf.cfg, the same names), through the tables
// (estimation_param_table.h).
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/HorizontalEkfConfig.h"
#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/param_table_ros.h"

namespace pole_quad {
namespace nodelets_ros {

inline estimation::HorizontalEkfParams loadHorizontalEkfParams(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  estimation::HorizontalEkfParams p;
  const std::vector<std::string> e = loadParams(pnh, estimation::horizontalEkfParamTable(), &p);
  if (errors) append(errors, e);
  return p;
}

inline estimation::HorizontalCycleParams loadHorizontalCycleParams(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  estimation::HorizontalCycleParams p;
  const std::vector<std::string> e = loadParams(pnh, estimation::horizontalCycleParamTable(), &p);
  if (errors) append(errors, e);
  return p;
}

inline params::HorizontalEkfNodeSettings loadHorizontalEkfNodeSettings(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  params::HorizontalEkfNodeSettings s;
  const std::vector<std::string> e = loadParams(pnh, params::horizontalEkfNodeSettingsTable(), &s);
  if (errors) append(errors, e);
  return s;
}

inline void applyConfig(const HorizontalEkfConfig& c, estimation::HorizontalEkfParams* p) {
  applyReconfigurable(c, estimation::horizontalEkfParamTable(), p);
}
inline void applyConfig(const HorizontalEkfConfig& c, estimation::HorizontalCycleParams* p) {
  applyReconfigurable(c, estimation::horizontalCycleParamTable(), p);
}

// The calibration must be given (no silent default camera) and every value in range.
inline std::vector<std::string> horizontalEkfConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  requireCameraKeys(pnh, &e);
  requireKeys(pnh, {"pole_diameter_m"}, "the pole's diameter sets the range", &e);
  append(&e, estimation::validate(loadHorizontalEkfParams(pnh, &e)));
  append(&e, estimation::validate(loadHorizontalCycleParams(pnh, &e)));
  append(&e, params::validate(params::horizontalEkfNodeSettingsTable(),
                              loadHorizontalEkfNodeSettings(pnh, &e)));
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
