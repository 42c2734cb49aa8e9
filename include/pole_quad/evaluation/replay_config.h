// Parameters of the deterministic replay (flight_replayer.h): the same tracker, horizontal
// EKF (eq. 10-20) and altitude KF (eq. 21-22) settings the onboard nodelets read from
// config/{pole_tracker,horizontal_ekf,altitude_kf}.yaml, read here without a parameter
// server through the same parameter tables (params/param_yaml.h), so that a replay matches the
// live stack.
#pragma once

#include <string>
#include <vector>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace evaluation {

struct ReplayParams {
  geometry::CameraIntrinsics camera;  // camera/* of pole_tracker.yaml
  double pole_diameter_m = 0.15;      // [m]
  vision::VisionParams vision;
  // The tracker nodelet's prediction settings (prediction_max_age_s; ~use_prediction).
  vision::LinePredictorParams prediction;
  bool use_prediction = false;
  estimation::HorizontalEkfParams ekf;
  estimation::AltitudeKfParams altitude;
  // The horizontal EKF nodelet's cycle settings (config/horizontal_ekf.yaml): the same table.
  estimation::HorizontalCycleParams cycle;
};

// Reads DIR/pole_tracker.yaml, DIR/horizontal_ekf.yaml and DIR/altitude_kf.yaml over the
// defaults; a key absent from a file keeps its default. False with *error naming the file
// or the value that could not be used (unknown backend, polarity or boolean, a number that is
// not one). Never throws.
bool loadReplayConfig(const std::string& config_dir, ReplayParams* params, std::string* error);

}  // namespace evaluation
}  // namespace pole_quad
