// Fills the line tracker's vision::VisionParams (section III-C), its line predictor and the
// tracker node's settings from the parameter server (config/pole_tracker.yaml) and from a
// dynamic_reconfigure PoleTrackerConfig (cfg/PoleTracker.cfg, the same names), through the
// tables (vision_param_table.h). Unset keys keep the core's defaults.
#pragma once

#include <ros/node_handle.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "pole_quad/PoleTrackerConfig.h"
#include "pole_quad/params/node_settings.h"
#include "pole_quad/vision/vision_param_table.h"
#include "pole_quad/vision/vision_params.h"
#include "ros_adapters/camera_intrinsics_ros.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/param_table_ros.h"
#include "ros_adapters/param_validation.h"

namespace pole_quad {
namespace nodelets_ros {

// Throws std::invalid_argument for an unknown backend or polarity name (or a value of the
// wrong type): trackerConfigErrors reports it first.
inline vision::VisionParams loadVisionParams(const ros::NodeHandle& pnh) {
  vision::VisionParams p;
  const std::vector<std::string> e = loadParams(pnh, vision::visionParamTable(), &p);
  if (!e.empty()) throw std::invalid_argument(e.front());
  return p;
}

inline vision::LinePredictorParams loadLinePredictorParams(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  vision::LinePredictorParams p;
  const std::vector<std::string> e = loadParams(pnh, vision::linePredictorParamTable(), &p);
  if (errors) append(errors, e);
  return p;
}

inline params::TrackerNodeSettings loadTrackerNodeSettings(
    const ros::NodeHandle& pnh, std::vector<std::string>* errors = nullptr) {
  params::TrackerNodeSettings s;
  const std::vector<std::string> e = loadParams(pnh, params::trackerNodeSettingsTable(), &s);
  if (errors) append(errors, e);
  return s;
}

inline geometry::PoleParams loadPoleParams(const ros::NodeHandle& pnh,
                                           std::vector<std::string>* errors = nullptr) {
  geometry::PoleParams p;
  const std::vector<std::string> e = loadParams(pnh, geometry::poleParamTable(), &p);
  if (errors) append(errors, e);
  return p;
}

inline void applyConfig(const PoleTrackerConfig& c, vision::VisionParams* p) {
  applyReconfigurable(c, vision::visionParamTable(), p);
}

// The calibration must be given (no silent default camera), the backend and polarity names
// known and every threshold in range. (A visp backend on a build without ViSP is not an error
// here: the nodelet falls back to ransac, loudly.)
inline std::vector<std::string> trackerConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  requireCameraKeys(pnh, &e);
  requireKeys(pnh, {"pole_diameter_m"}, "the pole's diameter sets the expected width", &e);
  append(&e, param_validation::validate(loadCameraIntrinsics(pnh, &e)));
  append(&e, param_validation::validate(loadPoleParams(pnh, &e)));
  append(&e, params::validate(vision::linePredictorParamTable(), loadLinePredictorParams(pnh, &e)));
  append(&e,
         params::validate(params::trackerNodeSettingsTable(), loadTrackerNodeSettings(pnh, &e)));
  try {
    append(&e, vision::validate(loadVisionParams(pnh)));
  } catch (const std::invalid_argument& x) {
    e.push_back(x.what());
  }
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
