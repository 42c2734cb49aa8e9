#include "pole_quad/evaluation/replay_config.h"

#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/geometry/geometry_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "pole_quad/params/param_yaml.h"
#include "pole_quad/vision/vision_param_table.h"

namespace pole_quad {
namespace evaluation {

// The nodelets' own tables, read by the core's YAML loader: the replay reads every key the
// tracker and the filters read on the vehicle, with the same names and defaults.
bool loadReplayConfig(const std::string& dir, ReplayParams* p, std::string* error) {
  const std::string tracker_path = dir + "/pole_tracker.yaml";
  const std::string ekf_path = dir + "/horizontal_ekf.yaml";
  const std::string altitude_path = dir + "/altitude_kf.yaml";
  std::string tracker, ekf, altitude;
  if (!params::readTextFile(tracker_path, &tracker, error) ||
      !params::readTextFile(ekf_path, &ekf, error) ||
      !params::readTextFile(altitude_path, &altitude, error))
    return false;

  // The tracker: camera/*, pole_diameter_m and the vision parameters (pole_tracker_nodelet).
  geometry::PoleParams pole;
  pole.diameter_m = p->pole_diameter_m;
  params::TrackerNodeSettings settings;
  settings.use_prediction = p->use_prediction;
  if (!params::loadYaml(tracker, tracker_path, geometry::prefixedCameraParamTable(), &p->camera,
                        error) ||
      !params::loadYaml(tracker, tracker_path, geometry::poleParamTable(), &pole, error) ||
      !params::loadYaml(tracker, tracker_path, vision::visionParamTable(), &p->vision, error) ||
      !params::loadYaml(tracker, tracker_path, vision::linePredictorParamTable(), &p->prediction,
                        error) ||
      !params::loadYaml(tracker, tracker_path, params::trackerNodeSettingsTable(), &settings,
                        error))
    return false;
  p->use_prediction = settings.use_prediction;
  p->pole_diameter_m = pole.diameter_m;

  // The horizontal EKF: its own camera block and diameter, the tracker's where it has none.
  p->ekf.camera = p->camera;
  p->ekf.pole.diameter_m = p->pole_diameter_m;
  if (!params::loadYaml(ekf, ekf_path, estimation::horizontalEkfParamTable(), &p->ekf, error) ||
      !params::loadYaml(ekf, ekf_path, estimation::horizontalCycleParamTable(), &p->cycle, error))
    return false;

  if (!params::loadYaml(altitude, altitude_path, estimation::altitudeKfParamTable(), &p->altitude,
                        error))
    return false;

  // The values the nodelets would refuse to start with are refused here too (the first named).
  std::vector<std::string> errors = vision::validate(p->vision);
  for (const std::vector<std::string>& more :
       {geometry::validate(p->camera), estimation::validate(p->ekf), estimation::validate(p->cycle),
        estimation::validate(p->altitude)}) {
    errors.insert(errors.end(), more.begin(), more.end());
  }
  if (!errors.empty()) {
    *error = errors.front();
    return false;
  }
  return true;
}

}  // namespace evaluation
}  // namespace pole_quad
