// The line tracker's start-up check: the pole, the line predictor, the node's settings and
// vision::VisionParams (section III-C), read from config/pole_tracker.yaml through their tables
// (geometry_param_table.h, vision_param_table.h); cfg/PoleTracker.cfg carries the same names.
// Unset keys keep the core's defaults. The calibration is camera/camera_info's, not a parameter.
#pragma once

#include <ros/node_handle.h>

#include "pole_quad/geometry/geometry_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "pole_quad/vision/vision_param_table.h"
#include "ros_adapters/config_check_ros.h"

namespace pole_quad {
namespace nodelets_ros {

static_assert(detail::HasCoreValidate<geometry::CameraIntrinsics>::value &&
              detail::HasCoreValidate<vision::VisionParams>::value);

// The backend and polarity names must be known and every threshold in range. (A visp backend
// on a build without ViSP is not an error here: the nodelet falls back to ransac, loudly.)
inline std::vector<std::string> trackerConfigErrors(const ros::NodeHandle& pnh) {
  return cameraNodeConfigErrors(pnh, "the pole's diameter sets the expected width",
                                geometry::poleParamTable(), vision::linePredictorParamTable(),
                                params::trackerNodeSettingsTable(), vision::visionParamTable());
}

}  // namespace nodelets_ros
}  // namespace pole_quad
