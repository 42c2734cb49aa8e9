// Hough bootstrap (vision/pole_bootstrap.h): finds the pole in the cluttered scene, and
// refuses frames without a pole pair (black, saturated, background only) instead of
// pairing one pole edge with a background edge or a building corner.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/vision/pole_bootstrap.h"

using namespace pole_quad;

namespace {
sim::RenderedFrame renderAt(const sim::RenderParams& p, double x, double y, double yaw = 0.0) {
  static const geometry::CameraIntrinsics cam;
  sim::PoleRenderer r(cam, geometry::PoleParams(), p, 1);
  std::mt19937 rng(11);
  sim::RenderedFrame f;
  r.render(sim::PoleRenderer::cameraPoseFromVehicle(x, y, -1.0, 0.03, -0.02, yaw), rng, &f);
  return f;
}
}  // namespace

TEST(PoleBootstrap, FindsThePoleInClutterAcrossTheView) {
  const geometry::CameraIntrinsics cam;
  vision::PoleBootstrap b(vision::BootstrapParams(), cam, 0.15);
  int found = 0;
  for (double y = -0.3; y <= 0.3001; y += 0.05) {
    const auto f = renderAt(sim::RenderParams(), -1.2, y);
    const auto res = b.detect(f.image);
    if (!res.found) continue;  // allowed (ambiguous view), but must not be wrong
    ++found;
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(res.lines[i].beta, f.truth[i].beta, 1.5) << "y " << y << " edge " << i;
      EXPECT_NEAR(res.lines[i].alpha, f.truth[i].alpha, 0.03) << "y " << y;
    }
    EXPECT_EQ(res.signs[0], -1);  // the pole is darker than the background
    EXPECT_EQ(res.signs[1], 1);
  }
  EXPECT_GE(found, 11);  // of 13 positions
}

TEST(PoleBootstrap, BlackAndSaturatedFramesAreNotFound) {
  vision::PoleBootstrap b(vision::BootstrapParams(), geometry::CameraIntrinsics(), 0.15);
  EXPECT_FALSE(b.detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))).found);
  EXPECT_FALSE(b.detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(255))).found);
  EXPECT_FALSE(b.detect(cv::Mat()).found);
  EXPECT_FALSE(b.detect(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0))).found);
}

TEST(PoleBootstrap, BackgroundAloneIsNotAPole) {
  // Looking 40 deg to the side: building corner, strips, the far thin pole - no pole pair
  // of the right width for the calibrated range window.
  vision::PoleBootstrap b(vision::BootstrapParams(), geometry::CameraIntrinsics(), 0.15);
  for (double yaw : {0.7, -0.7, 1.2}) {
    const auto f = renderAt(sim::RenderParams(), -1.2, 0.0, yaw);
    ASSERT_FALSE(f.pole_in_view);
    EXPECT_FALSE(b.detect(f.image).found) << "yaw " << yaw;
  }
}

TEST(PoleBootstrap, StrongEdgeBesideThePoleIsNotPairedWithIt) {
  vision::PoleBootstrap b(vision::BootstrapParams(), geometry::CameraIntrinsics(), 0.15);
  sim::RenderParams p;
  for (double off : {4.0, 8.0}) {
    p.distractor_offset_px = off;
    const auto f = renderAt(p, -1.2, 0.02);
    const auto res = b.detect(f.image);
    if (!res.found) continue;  // refusing is acceptable, pairing wrong is not
    EXPECT_NEAR(res.lines[1].beta, f.truth[1].beta, 1.5) << "offset " << off;
    EXPECT_NEAR(res.lines[0].beta, f.truth[0].beta, 1.5) << "offset " << off;
  }
}

// A tilt range narrower than one step (max_tilt_deg 0, or NaN) is refused by vision::validate
// in the nodelets; the core given it anyway must neither read past its tilt table (it did:
// a fuzzing finding) nor give up: it keeps one bin either side of vertical and still finds
// the nearly vertical pole of the hover.
TEST(PoleBootstrap, DegenerateTiltRangeStillSearchesVertical) {
  for (double max_tilt : {0.0, 0.5, std::nan("")}) {
    vision::BootstrapParams p;
    p.max_tilt_deg = max_tilt;
    vision::PoleBootstrap b(p, geometry::CameraIntrinsics(), 0.15);
    const auto f = renderAt(sim::RenderParams(), -1.2, 0.0);
    const auto res = b.detect(f.image);
    ASSERT_TRUE(res.found) << "max_tilt_deg " << max_tilt;
    EXPECT_NEAR(res.lines[0].beta, f.truth[0].beta, 1.5);
    EXPECT_NEAR(res.lines[1].beta, f.truth[1].beta, 1.5);
  }
}
