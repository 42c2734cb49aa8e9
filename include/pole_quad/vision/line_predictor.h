// Where the tracker searches in the next frame: the horizontal EKF's latest estimate moved to
// the frame's stamp at constant velocity and projected through the camera (eq. 5-9, yaw 0 as
// in the paper), while the estimate is recent enough. Without a prediction the tracker
// searches around the previous frame's lines.
#pragma once

#include <array>
#include <cstdint>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace vision {

// The horizontal EKF's state (estimation/horizontal): W x, y, their rates, roll, pitch.
struct PredictorEstimate {
  double stamp_s = 0.0;
  double x_m = 0.0, y_m = 0.0, vx_mps = 0.0, vy_mps = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0;
  // From the filter's state vector as estimation/horizontal carries it (x, y, vx, vy, roll,
  // pitch first): state must hold at least those six.
  static PredictorEstimate fromState(double stamp_s, const double* state) {
    PredictorEstimate e;
    e.stamp_s = stamp_s;
    e.x_m = state[0];
    e.y_m = state[1];
    e.vx_mps = state[2];
    e.vy_mps = state[3];
    e.roll_rad = state[4];
    e.pitch_rad = state[5];
    return e;
  }
};

enum class PredictionOutcome : std::uint8_t {
  kPredicted = 0,
  kNoEstimate,  // no estimate received yet
  kFromFuture,  // the estimate is newer than the frame (out of order)
  kTooOld,      // older than prediction_max_age_s
  kNonFinite,   // a NaN or infinite state
  kNoView,      // the pole would not be in front of the camera
};
constexpr int kPredictionOutcomeCount = 6;
const char* predictionOutcomeName(PredictionOutcome o);

class LinePredictor {
 public:
  LinePredictor(const LinePredictorParams& params = LinePredictorParams(),
                const geometry::CameraIntrinsics& camera = geometry::CameraIntrinsics(),
                const geometry::PoleParams& pole = geometry::PoleParams());
  void setParams(const LinePredictorParams& p) { params_ = p; }
  const LinePredictorParams& params() const { return params_; }

  void setEstimate(const PredictorEstimate& e);
  void setCamera(const geometry::CameraIntrinsics& camera) { camera_ = camera; }  // camera_info
  // The lines at frame_stamp_s; *lines is written only for kPredicted. Each call is counted.
  PredictionOutcome predict(double frame_stamp_s, std::array<geometry::ImageLine, 2>* lines);
  // Calls by outcome, indexed by PredictionOutcome.
  const std::array<std::uint64_t, kPredictionOutcomeCount>& counters() const { return counters_; }

 private:
  PredictionOutcome attempt(double frame_stamp_s, std::array<geometry::ImageLine, 2>* lines) const;

  LinePredictorParams params_;
  geometry::CameraIntrinsics camera_;
  geometry::PoleParams pole_;
  bool have_estimate_ = false;
  PredictorEstimate estimate_;
  std::array<std::uint64_t, kPredictionOutcomeCount> counters_{};
};

}  // namespace vision
}  // namespace pole_quad
