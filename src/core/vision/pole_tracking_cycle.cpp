#include "pole_quad/vision/pole_tracking_cycle.h"

namespace pole_quad {
namespace vision {

PoleTrackingCycle::PoleTrackingCycle(const VisionParams& vision,
                                     const LinePredictorParams& prediction,
                                     const geometry::CameraIntrinsics& camera,
                                     const geometry::PoleParams& pole)
    : tracker_(vision, camera, pole.diameter_m),
      predictor_(prediction, camera, pole),
      look_alike_(vision.look_alike) {}

void PoleTrackingCycle::setCamera(const geometry::CameraIntrinsics& camera) {
  tracker_.setCamera(camera);  // throws before anything changed
  predictor_.setCamera(camera);
}

TrackingCycleResult PoleTrackingCycle::process(double stamp_s, const cv::Mat& image) {
  TrackingCycleResult out;
  // Without use_prediction a tracking frame does not use the filter's lines: not computed then.
  const bool want_estimate = use_prediction_ || !tracker_.tracking();
  out.have_estimate =
      want_estimate && predictor_.predict(stamp_s, &out.predicted) == PredictionOutcome::kPredicted;
  out.used_prediction = use_prediction_ && out.have_estimate;
  out.track = tracker_.update(image, out.used_prediction ? &out.predicted : nullptr,
                              out.have_estimate ? &out.predicted : nullptr);
  if (out.track.valid()) {
    out.look_alike = look_alike_.update(image, {{out.track.lines[0].line, out.track.lines[1].line}},
                                        {{out.track.lines[0].sign, out.track.lines[1].sign}},
                                        tracker_.camera().v0);
  } else {
    look_alike_.untracked();
  }
  return out;
}

}  // namespace vision
}  // namespace pole_quad
