// A wide lens end to end: the simulator's lens post-process (sim/lens_distortion.h) renders
// k1 = -0.3 at 320x240, and the tracker given the calibration (the camera_info's D) fits lines
// in the ideal image within 0.3 px of the undistorted truth, while the same frames tracked
// without it are pixels off at the image border or lost.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pole_quad/geometry/lens_model.h"
#include "pole_quad/sim/lens_distortion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/vision/line_tracker.h"

using namespace pole_quad;

namespace {

geometry::CameraIntrinsics wideLens() {
  geometry::CameraIntrinsics c;
  c.distortion.k1 = -0.3;
  return c;
}

// Worst horizontal distance between two lines over the image's rows [px].
double columnError(const geometry::ImageLine& a, const geometry::ImageLine& b, double v0,
                   int height) {
  return std::max(std::abs(a.columnAt(0, v0) - b.columnAt(0, v0)),
                  std::abs(a.columnAt(height - 1, v0) - b.columnAt(height - 1, v0)));
}

struct SweepResult {
  int frames = 0, valid = 0;
  double worst_px = 0, rms_px = 0, worst_beta_px = 0;
};

// The pole swept across the view by yaw (+-20 deg of the 61 deg field: its edges reach within
// ~20 px of the borders, where k1 = -0.3 moves them by up to 26 px), 2 m/s^2 of nothing else.
SweepResult sweep(const geometry::CameraIntrinsics& tracker_camera) {
  const geometry::CameraIntrinsics camera = wideLens();
  const sim::LensPostProcess lens(camera);
  sim::PoleRenderer renderer(lens.renderCamera(), geometry::PoleParams(), sim::RenderParams(), 3);
  vision::LineTracker tracker(vision::VisionParams(), tracker_camera, 0.15);
  std::mt19937 rng(11);
  SweepResult s;
  double sum2 = 0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    const double yaw = 0.35 * std::sin(2.0 * M_PI * 0.01 * k / 4.0);
    sim::RenderedFrame f;
    const geometry::CameraPose pose =
        sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.0, -1.0, 0.0, 0.0, yaw);
    EXPECT_TRUE(sim::renderThroughLens(renderer, lens, pose, rng, &f));
    EXPECT_EQ(f.image.cols, 320);
    EXPECT_EQ(f.image.rows, 240);
    const vision::TrackResult r = tracker.update(f.image);
    ++s.frames;
    if (!r.valid() || !f.pole_in_view) continue;
    ++s.valid;
    for (int i = 0; i < 2; ++i) {
      const double e = columnError(r.lines[i].line, f.truth[i], camera.v0, camera.height);
      s.worst_px = std::max(s.worst_px, e);
      s.worst_beta_px = std::max(s.worst_beta_px, std::abs(r.lines[i].line.beta - f.truth[i].beta));
      sum2 += e * e;
      ++n;
    }
  }
  s.rms_px = n > 0 ? std::sqrt(sum2 / n) : NAN;
  return s;
}

}  // namespace

TEST(LensPostProcess, RendersTheCameraSizeAndMovesTheBorderEdgesByTheModel) {
  const geometry::CameraIntrinsics camera = wideLens();
  const sim::LensPostProcess lens(camera);
  // The ideal canvas covers the left border's 26 px overshoot at the principal row.
  EXPECT_GE(lens.renderCamera().width, 320 + 2 * 26);
  EXPECT_FALSE(lens.renderCamera().distortion.any());
  EXPECT_DOUBLE_EQ(lens.renderCamera().fx, camera.fx);
  // k1 = -0.3 alone folds over in the far corners: a few thousand black pixels, no more.
  EXPECT_GT(lens.pixelsBeyondFold(), 0);
  EXPECT_LT(lens.pixelsBeyondFold(), 320 * 240 / 20);
  // A vertical ideal edge at column 30: row v0 is where the lens keeps it nearest the border
  // ... and the top row bends it inwards by pixels (the curve the tracker must undo).
  geometry::ImageLine edge;
  edge.beta = 30.0;
  const Eigen::Vector2d mid = geometry::distortPixel(camera, Eigen::Vector2d(30, camera.v0));
  const Eigen::Vector2d top = geometry::distortPixel(camera, Eigen::Vector2d(30, 10));
  EXPECT_GT(top.x() - mid.x(), 3.0);
  EXPECT_NEAR(
      lens.toCameraLine(geometry::ImageLine{0.0, 30.0 + (lens.renderCamera().u0 - camera.u0)}).beta,
      30.0, 1e-12);
}

TEST(LensTracking, WithTheCalibrationLinesAreWithinAThirdOfAPixelOfTheUndistortedTruth) {
  const SweepResult with = sweep(wideLens());
  geometry::CameraIntrinsics no_calibration = wideLens();
  no_calibration.distortion = geometry::LensDistortion();
  const SweepResult without = sweep(no_calibration);
  std::printf(
      "k1 -0.3 sweep: with D %d/%d frames valid, worst %.3f px (beta %.3f), rms %.3f px; "
      "without D %d/%d valid, worst %.3f px (beta %.3f), rms %.3f px\n",
      with.valid, with.frames, with.worst_px, with.worst_beta_px, with.rms_px, without.valid,
      without.frames, without.worst_px, without.worst_beta_px, without.rms_px);
  EXPECT_GE(with.valid, 390);
  EXPECT_LT(with.worst_px, 0.3);
  EXPECT_LT(with.rms_px, 0.15);
  // Without the calibration the same frames are far off (or lost): the lens is not negligible.
  EXPECT_TRUE(without.valid < 300 || without.worst_px > 2.0)
      << without.valid << " valid, worst " << without.worst_px;
}

// A calibration arriving while tracking (setCamera): the track is kept, the next frame is
// tracked with the new lens, and a camera that is not one is refused with the old one kept.
TEST(LensTracking, SetCameraKeepsTheTrackAndRefusesAnInvalidCamera) {
  const geometry::CameraIntrinsics camera = wideLens();
  const sim::LensPostProcess lens(camera);
  sim::PoleRenderer renderer(lens.renderCamera(), geometry::PoleParams(), sim::RenderParams(), 3);
  geometry::CameraIntrinsics nominal = camera;
  nominal.distortion = geometry::LensDistortion();
  vision::LineTracker tracker(vision::VisionParams(), nominal, 0.15);
  std::mt19937 rng(5);
  const geometry::CameraPose pose =
      sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.0, -1.0, 0.0, 0.0, 0.0);
  sim::RenderedFrame f;
  for (int k = 0; k < 5; ++k) {
    sim::renderThroughLens(renderer, lens, pose, rng, &f);
    ASSERT_TRUE(tracker.update(f.image).valid());
  }
  tracker.setCamera(camera);
  EXPECT_TRUE(tracker.camera().distortion.any());
  sim::renderThroughLens(renderer, lens, pose, rng, &f);
  const vision::TrackResult r = tracker.update(f.image);
  EXPECT_EQ(r.status, vision::TrackStatus::kTracking);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(columnError(r.lines[i].line, f.truth[i], camera.v0, camera.height), 0.3);
  }
  geometry::CameraIntrinsics bad = camera;
  bad.fx = -1.0;
  EXPECT_THROW(tracker.setCamera(bad), std::invalid_argument);
  EXPECT_DOUBLE_EQ(tracker.camera().fx, camera.fx);
}

// At the hover (pole in the image centre) the lens only shrinks the pole's width, by the bend
// of its edges towards the top and bottom rows: with the calibration the width's bias is the
// ideal lens's (the tracker's own edge bias, ~0.12 px), without it about 0.19 px narrower, a
// 0.6% range error at 1.2 m. (The post-process resamples with cubic interpolation: bilinear
// added 0.03 px of bias by blurring the edges.)
TEST(LensTracking, AtTheHoverTheCalibrationKeepsTheWidthBiasOfTheIdealLens) {
  double mean_width_error[3];
  for (int mode = 0; mode < 3; ++mode) {  // ideal lens, k1 -0.3 with D, k1 -0.3 without D
    geometry::CameraIntrinsics camera = wideLens();
    if (mode == 0) camera.distortion = geometry::LensDistortion();
    const sim::LensPostProcess lens(camera);
    sim::PoleRenderer renderer(lens.renderCamera(), geometry::PoleParams(), sim::RenderParams(), 3);
    geometry::CameraIntrinsics tracker_camera = camera;
    if (mode == 2) tracker_camera.distortion = geometry::LensDistortion();
    vision::LineTracker tracker(vision::VisionParams(), tracker_camera, 0.15);
    std::mt19937 rng(11);
    double sum = 0;
    int n = 0;
    for (int k = 0; k < 150; ++k) {
      sim::RenderedFrame f;
      const geometry::CameraPose pose = sim::PoleRenderer::cameraPoseFromVehicle(
          -1.2, 0.0, -0.6, 0.01 * std::sin(0.1 * k), 0.02 * std::sin(0.07 * k), 0.0);
      sim::renderThroughLens(renderer, lens, pose, rng, &f);
      const vision::TrackResult r = tracker.update(f.image);
      if (!r.valid()) continue;
      sum += (r.lines[1].line.beta - r.lines[0].line.beta) - (f.truth[1].beta - f.truth[0].beta);
      ++n;
    }
    ASSERT_GE(n, 145) << "mode " << mode;
    mean_width_error[mode] = sum / n;
  }
  std::printf("hover width error: ideal lens %.3f px, k1 -0.3 with D %.3f px, without D %.3f px\n",
              mean_width_error[0], mean_width_error[1], mean_width_error[2]);
  EXPECT_NEAR(mean_width_error[1], mean_width_error[0], 0.03);
  EXPECT_LT(mean_width_error[2], mean_width_error[0] - 0.12);
}

// The pole 18 deg off centre (88 px), where the lens bows its edges by ~5 px over the image
// height: the Hough bootstrap, run on the remapped ideal image while lost, finds it at once (on
// the delivered image it never did: 600 of 600 frames lost), and the track holds.
TEST(LensTracking, BootstrapsOffCentreThroughTheLens) {
  const geometry::CameraIntrinsics camera = wideLens();
  const sim::LensPostProcess lens(camera);
  sim::RenderParams rp;
  rp.fast_background = true;  // as the closed loop renders
  sim::PoleRenderer renderer(lens.renderCamera(), geometry::PoleParams(), rp, 1);
  vision::LineTracker tracker(vision::VisionParams(), camera, 0.15);
  std::mt19937 rng(11);
  int lost = 0, first_valid = -1;
  double worst_px = 0.0;
  for (int k = 0; k < 300; ++k) {
    sim::RenderedFrame f;
    const geometry::CameraPose pose = sim::PoleRenderer::cameraPoseFromVehicle(
        -1.2, 0.4, -0.6, 0.03 * std::sin(0.05 * k), 0.03 * std::sin(0.037 * k), 0.0);
    sim::renderThroughLens(renderer, lens, pose, rng, &f);
    const vision::TrackResult r = tracker.update(f.image);
    if (!r.valid()) {
      ++lost;
      continue;
    }
    if (first_valid < 0) first_valid = k;
    for (int i = 0; i < 2; ++i) {
      worst_px = std::max(worst_px, columnError(r.lines[i].line, f.truth[i], camera.v0, 240));
    }
  }
  std::printf("off centre: first valid frame %d, %d of 300 lost, worst %.3f px\n", first_valid,
              lost, worst_px);
  EXPECT_EQ(first_valid, 0);
  EXPECT_EQ(lost, 0);
  EXPECT_LT(worst_px, 0.3);
}

#ifdef POLE_QUAD_HAVE_VISP
// ViSP's vpMeLine has no lens model: with a non-zero D it would fit the bowed edge of the
// delivered image, so the visp backend refuses such a camera, at construction and as a new
// calibration (the tracker keeps its old camera and tracks on).
TEST(LensDistortion, VispBackendRefusesANonZeroDistortion) {
  vision::VisionParams vp;
  vp.backend = vision::TrackerBackend::kVisp;
  try {
    vision::LineTracker t(vp, wideLens(), 0.15);
    ADD_FAILURE() << "a visp tracker was built with k1 = -0.3";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("distortion"), std::string::npos) << e.what();
  }
  const geometry::CameraIntrinsics ideal;
  vision::LineTracker t(vp, ideal, 0.15);
  EXPECT_THROW(t.setCamera(wideLens()), std::invalid_argument);
  EXPECT_EQ(t.camera().distortion.k1, 0.0);
  // The same calibration is taken by the ransac backend.
  vision::LineTracker r(vision::VisionParams(), ideal, 0.15);
  EXPECT_NO_THROW(r.setCamera(wideLens()));
  EXPECT_EQ(r.camera().distortion.k1, -0.3);
}
#endif
