// One camera frame through the vision side, as every runtime runs it (the tracker nodelet, the
// replay's re-tracking, the offline closed loop): the filter's latest estimate turned into the
// lines it predicts for the frame (LinePredictor), the tracker (LineTracker) with those lines
// as its search centres (when asked to use them) and, while it has lost the pole, as the check
// of a re-bootstrapped pair (the false-lock guard), then the look-alike edge monitor on the
// tracked pair. Which of these a frame uses is decided here, not by the callers.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/vision/line_predictor.h"
#include "pole_quad/vision/line_tracker.h"
#include "pole_quad/vision/look_alike_edge_monitor.h"

namespace pole_quad {
namespace vision {

struct TrackingCycleResult {
  TrackResult track;
  // The filter's lines for this frame (valid when have_estimate): computed for every frame with
  // use_prediction, else only for the frames after a loss, where the guard checks them.
  std::array<geometry::ImageLine, 2> predicted;
  bool have_estimate = false;
  bool used_prediction = false;  // they centred the search
  LookAlikeEdge look_alike;      // found = false on frames without a track
};

class PoleTrackingCycle {
 public:
  // Throws std::invalid_argument as LineTracker's constructor does (a backend not available, an
  // invalid camera, a lens the backend cannot model).
  PoleTrackingCycle(const VisionParams& vision, const LinePredictorParams& prediction,
                    const geometry::CameraIntrinsics& camera, const geometry::PoleParams& pole);

  // The filter's latest estimate (estimation/horizontal), for the next frames' predictions.
  void setEstimate(const PredictorEstimate& e) { predictor_.setEstimate(e); }
  void setUsePrediction(bool use) { use_prediction_ = use; }
  bool usePrediction() const { return use_prediction_; }
  // A new calibration for the tracker and the predictor; throws (and keeps the old one) as
  // LineTracker::setCamera does.
  void setCamera(const geometry::CameraIntrinsics& camera);
  // New tracker thresholds, keeping the track (LineTracker::setParams; throws the same). The
  // monitor keeps its start-up parameters.
  void setParams(const VisionParams& params) { tracker_.setParams(params); }

  // One frame exposed at stamp_s (CV_8UC1; anything else is the tracker's kBadImage).
  TrackingCycleResult process(double stamp_s, const cv::Mat& image);

  const LineTracker& tracker() const { return tracker_; }
  LineTracker& tracker() { return tracker_; }
  const LinePredictor& predictor() const { return predictor_; }
  const LookAlikeEdgeMonitor& lookAlike() const { return look_alike_; }

 private:
  LineTracker tracker_;
  LinePredictor predictor_;
  LookAlikeEdgeMonitor look_alike_;
  bool use_prediction_ = false;
};

}  // namespace vision
}  // namespace pole_quad
