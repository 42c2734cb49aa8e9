// The tracker's line prediction (line_predictor.h): the EKF's estimate moved to the frame's
// stamp at constant velocity and projected; refused (and counted) when there is none, when it
// is from the future, too old, non-finite, or gives no view of the pole.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/vision/line_predictor.h"

using namespace pole_quad;
using vision::PredictionOutcome;

namespace {

vision::PredictorEstimate estimate(double stamp_s, double x_m, double vx_mps) {
  vision::PredictorEstimate e;
  e.stamp_s = stamp_s;
  e.x_m = x_m;
  e.vx_mps = vx_mps;
  return e;
}

// Width in px of a pole of diameter d seen from distance r by the default 270 px camera.
double widthPx(double d, double r) { return 2.0 * 270.0 * std::tan(std::asin(0.5 * d / r)); }

}  // namespace

TEST(LinePredictor, MovesTheEstimateToTheFrameStampAndProjectsIt) {
  vision::LinePredictorParams p;  // 0.05 s
  vision::LinePredictor lp(p, geometry::CameraIntrinsics(), geometry::PoleParams());
  std::array<geometry::ImageLine, 2> lines;
  lp.setEstimate(estimate(100.0, -1.2, 0.0));
  ASSERT_EQ(lp.predict(100.01, &lines), PredictionOutcome::kPredicted);
  // Straight in front at 1.2 m: the 0.15 m pole centred on column 160, 33.8 px wide.
  EXPECT_NEAR(0.5 * (lines[0].beta + lines[1].beta), 160.0, 1e-6);
  EXPECT_NEAR(lines[1].beta - lines[0].beta, widthPx(0.15, 1.2), 1e-3);
  EXPECT_NEAR(widthPx(0.15, 1.2), 33.82, 0.01);

  // Approaching at 0.5 m/s: 40 ms later the camera is 2 cm closer, the pole 0.58 px wider.
  lp.setEstimate(estimate(100.0, -1.2, 0.5));
  ASSERT_EQ(lp.predict(100.04, &lines), PredictionOutcome::kPredicted);
  EXPECT_NEAR(lines[1].beta - lines[0].beta, widthPx(0.15, 1.18), 1e-3);
  EXPECT_NEAR(widthPx(0.15, 1.18) - widthPx(0.15, 1.2), 0.58, 0.01);
  geometry::PoleView view;
  ASSERT_TRUE(geometry::projectPoleEdges(geometry::CameraIntrinsics(), geometry::PoleParams(),
                                         -1.18, 0.0, 0.0, 0.0, 0.0, &view));
  EXPECT_NEAR(lines[0].beta, view.lines[0].beta, 1e-9);
  EXPECT_NEAR(lines[1].alpha, view.lines[1].alpha, 1e-12);
}

TEST(LinePredictor, RefusesWhatItCannotPredictAndCountsWhy) {
  vision::LinePredictor lp;
  std::array<geometry::ImageLine, 2> lines;
  lines[0].beta = lines[1].beta = -7.0;  // a refusal must leave them alone
  // Bad input: a frame before any estimate -> kNoEstimate.
  EXPECT_EQ(lp.predict(1.0, &lines), PredictionOutcome::kNoEstimate);
  lp.setEstimate(estimate(2.0, -1.2, 0.0));
  // Bad input: a frame stamped 1 ms before the estimate (out of order) -> kFromFuture.
  EXPECT_EQ(lp.predict(1.999, &lines), PredictionOutcome::kFromFuture);
  // Bad input: the estimate 60 ms old (EKF stalled) -> kTooOld; 45 ms old is used.
  EXPECT_EQ(lp.predict(2.06, &lines), PredictionOutcome::kTooOld);
  EXPECT_EQ(lp.predict(2.045, &lines), PredictionOutcome::kPredicted);
  lines[0].beta = lines[1].beta = -7.0;
  // Bad input: a NaN velocity (a diverged filter) -> kNonFinite.
  vision::PredictorEstimate e = estimate(3.0, -1.2, std::nan(""));
  lp.setEstimate(e);
  EXPECT_EQ(lp.predict(3.01, &lines), PredictionOutcome::kNonFinite);
  e = estimate(3.0, -1.2, 0.0);
  e.roll_rad = INFINITY;
  lp.setEstimate(e);
  EXPECT_EQ(lp.predict(3.01, &lines), PredictionOutcome::kNonFinite);
  // Bad input: a camera 5 cm from the axis, inside the 7.5 cm radius pole -> kNoView.
  lp.setEstimate(estimate(4.0, -0.05, 0.0));
  EXPECT_EQ(lp.predict(4.01, &lines), PredictionOutcome::kNoView);
  EXPECT_DOUBLE_EQ(lines[0].beta, -7.0);
  EXPECT_DOUBLE_EQ(lines[1].beta, -7.0);

  const auto& n = lp.counters();
  EXPECT_EQ(n[static_cast<int>(PredictionOutcome::kPredicted)], 1u);
  EXPECT_EQ(n[static_cast<int>(PredictionOutcome::kNoEstimate)], 1u);
  EXPECT_EQ(n[static_cast<int>(PredictionOutcome::kFromFuture)], 1u);
  EXPECT_EQ(n[static_cast<int>(PredictionOutcome::kTooOld)], 1u);
  EXPECT_EQ(n[static_cast<int>(PredictionOutcome::kNonFinite)], 2u);
  EXPECT_EQ(n[static_cast<int>(PredictionOutcome::kNoView)], 1u);
  EXPECT_STREQ(vision::predictionOutcomeName(PredictionOutcome::kTooOld), "too_old");
}

TEST(LinePredictor, TheMaximumAgeIsAParameter) {
  vision::LinePredictorParams p;
  p.prediction_max_age_s = 0.1;
  vision::LinePredictor lp(p);
  std::array<geometry::ImageLine, 2> lines;
  lp.setEstimate(estimate(0.0, -1.5, 0.0));
  EXPECT_EQ(lp.predict(0.08, &lines), PredictionOutcome::kPredicted);
  EXPECT_EQ(lp.predict(0.12, &lines), PredictionOutcome::kTooOld);
  // Bad input: a NaN limit refuses every prediction rather than accepting any age.
  p.prediction_max_age_s = std::nan("");
  lp.setParams(p);
  EXPECT_EQ(lp.predict(0.01, &lines), PredictionOutcome::kTooOld);
}
