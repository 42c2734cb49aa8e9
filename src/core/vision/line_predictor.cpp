#include "pole_quad/vision/line_predictor.h"

#include <array>
#include <cmath>

#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace vision {

const char* predictionOutcomeName(PredictionOutcome o) {
  static constexpr std::array kNames = {"predicted", "no_estimate", "from_future",
                                        "too_old",   "non_finite",  "no_view"};
  static_assert(kNames.size() == util::enumCount(PredictionOutcome::kNoView),
                "a name per enumerator");
  return util::enumName(o, kNames);
}

LinePredictor::LinePredictor(const LinePredictorParams& params,
                             const geometry::CameraIntrinsics& camera,
                             const geometry::PoleParams& pole)
    : params_(params), camera_(camera), pole_(pole) {}

void LinePredictor::setEstimate(const PredictorEstimate& e) {
  estimate_ = e;
  have_estimate_ = true;
}

PredictionOutcome LinePredictor::predict(double frame_stamp_s,
                                         std::array<geometry::ImageLine, 2>* lines) {
  const PredictionOutcome o = attempt(frame_stamp_s, lines);
  ++counters_[static_cast<int>(o)];
  return o;
}

PredictionOutcome LinePredictor::attempt(double frame_stamp_s,
                                         std::array<geometry::ImageLine, 2>* lines) const {
  if (!have_estimate_) return PredictionOutcome::kNoEstimate;
  const PredictorEstimate& e = estimate_;
  const double dt = frame_stamp_s - e.stamp_s;
  if (dt < 0.0) return PredictionOutcome::kFromFuture;
  // Also refuses a NaN stamp or limit: the comparison is false.
  if (!(dt <= params_.prediction_max_age_s)) return PredictionOutcome::kTooOld;
  const double x = e.x_m + e.vx_mps * dt, y = e.y_m + e.vy_mps * dt;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(e.roll_rad) ||
      !std::isfinite(e.pitch_rad)) {
    return PredictionOutcome::kNonFinite;
  }
  geometry::PoleView view;
  if (!geometry::projectPoleEdges(camera_, pole_, x, y, e.roll_rad, e.pitch_rad, 0.0, &view)) {
    return PredictionOutcome::kNoView;
  }
  *lines = view.lines;
  return PredictionOutcome::kPredicted;
}

}  // namespace vision
}  // namespace pole_quad
