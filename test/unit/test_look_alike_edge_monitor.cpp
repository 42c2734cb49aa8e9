// The look-alike edge monitor (vision/look_alike_edge_monitor.h) on rendered frames: the SIL's
// distractor band beside the near edge is reported in every frame, at its offset; clean frames
// of the procedural backgrounds at the stand-off distances rarely are; a band beyond the window
// is not; and bad input (empty or wrong-type images, lines outside the image or not finite, no
// sign) reports nothing rather than crashing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/vision/line_tracker.h"
#include "pole_quad/vision/look_alike_edge_monitor.h"

using namespace pole_quad;

namespace {

// A tracked scene: frames rendered at one pose, and the tracker's signs once it holds.
struct Scene {
  sim::RenderedFrame frame;
  std::array<int, 2> signs{{0, 0}};
};

bool trackedScene(sim::PoleRenderer& renderer, const geometry::CameraIntrinsics& cam, double x,
                  double y, double roll, double pitch, std::mt19937& rng, Scene* out) {
  vision::LineTracker tracker(vision::VisionParams(), cam, 0.15);
  const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(x, y, -1.0, roll, pitch, 0.0);
  for (int k = 0; k < 10; ++k) {
    if (!renderer.render(pose, rng, &out->frame)) return false;
    const vision::TrackResult r = tracker.update(out->frame.image);
    if (r.status == vision::TrackStatus::kTracking) {
      out->signs = {{r.lines[0].sign, r.lines[1].sign}};
      return true;
    }
  }
  return false;
}

}  // namespace

TEST(LookAlikeEdgeMonitor, TheDistractorBandIsReportedInEveryFrameAtItsOffset) {
  const geometry::CameraIntrinsics cam;
  const vision::LookAlikeEdgeMonitor monitor;
  int frames = 0, found = 0, beside_near_edge = 0;
  double worst_offset_error = 0.0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), seed);
    std::mt19937 rng(seed);
    for (int k = 0; k < 10; ++k) {
      Scene s;
      const double x = -0.9 - 0.1 * k, y = 0.05 * (k % 5) - 0.1;
      ASSERT_TRUE(trackedScene(renderer, cam, x, y, 0.02, -0.01, rng, &s)) << seed << " " << k;
      // The SIL fault's band: its same-sign edge 6 + 10 px outside the near edge.
      sim::drawDistractorBand(s.frame.truth, cam.v0, 6.0, 10.0, 70.0, &s.frame.image);
      const vision::LookAlikeEdge e = monitor.check(s.frame.image, s.frame.truth, s.signs, cam.v0);
      ++frames;
      if (!e.found) continue;
      ++found;
      if (e.edge == 0) ++beside_near_edge;
      worst_offset_error = std::max(worst_offset_error, std::abs(e.offset_px - 16.0));
    }
  }
  std::printf("band: %d of %d frames found, %d beside the near edge, offset error <= %.1f px\n",
              found, frames, beside_near_edge, worst_offset_error);
  EXPECT_EQ(found, frames);
  EXPECT_EQ(beside_near_edge, frames);
  // Integer columns, the band's anti-aliased edge and the edge's own rounding: 1.5 px.
  EXPECT_LE(worst_offset_error, 1.5);
}

TEST(LookAlikeEdgeMonitor, CleanFramesOfTheProceduralBackgroundsAreRarelyReported) {
  const geometry::CameraIntrinsics cam;
  const vision::LookAlikeEdgeMonitor monitor;
  int frames = 0, found = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    // Both backgrounds: the vision tests' bilinear one and the SIL's nearest-neighbour one.
    sim::RenderParams rp;
    rp.fast_background = seed % 2 == 0;
    sim::PoleRenderer renderer(cam, geometry::PoleParams(), rp, seed);
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> dist(0.9, 2.0), side(-0.25, 0.25), tilt(-0.05, 0.05);
    for (int k = 0; k < 30; ++k) {
      Scene s;
      if (!trackedScene(renderer, cam, -dist(rng), side(rng), tilt(rng), tilt(rng), rng, &s))
        continue;
      ++frames;
      if (monitor.check(s.frame.image, s.frame.truth, s.signs, cam.v0).found) ++found;
    }
  }
  std::printf("clean: %d of %d frames reported\n", found, frames);
  ASSERT_GE(frames, 250);
  // 2 of 300 when written: background edges 3 and 7 px beside the pole's, twice its strength
  // (look-alikes in their own right). The strength ratio separates the rest: clean frames'
  // vertical background edges reached 0.64-0.82 of the pole edge's response, the band
  // 0.91-1.16.
  EXPECT_LE(found, 0.02 * frames);
}

TEST(LookAlikeEdgeMonitor, ABandBeyondTheWindowIsNotReported) {
  const geometry::CameraIntrinsics cam;
  const vision::LookAlikeEdgeMonitor monitor;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 3);
  std::mt19937 rng(3);
  Scene s;
  ASSERT_TRUE(trackedScene(renderer, cam, -1.2, 0.0, 0.0, 0.0, rng, &s));
  // Its same-sign edge 50 px out: beyond exclude_px + window_px (33 px).
  sim::drawDistractorBand(s.frame.truth, cam.v0, 40.0, 10.0, 70.0, &s.frame.image);
  EXPECT_FALSE(monitor.check(s.frame.image, s.frame.truth, s.signs, cam.v0).found);
  // ... and with the window off, not even the near one.
  vision::LookAlikeParams off;
  off.window_px = 0;
  sim::drawDistractorBand(s.frame.truth, cam.v0, 6.0, 10.0, 70.0, &s.frame.image);
  EXPECT_FALSE(
      vision::LookAlikeEdgeMonitor(off).check(s.frame.image, s.frame.truth, s.signs, cam.v0).found);
  EXPECT_TRUE(monitor.check(s.frame.image, s.frame.truth, s.signs, cam.v0).found);
}

// Each bad input reports nothing (found = false), and nothing crashes or reads out of bounds.
TEST(LookAlikeEdgeMonitor, BadInputReportsNothing) {
  const geometry::CameraIntrinsics cam;
  const vision::LookAlikeEdgeMonitor monitor;
  std::array<geometry::ImageLine, 2> lines;
  lines[0].alpha = 0.0;
  lines[0].beta = 140.0;
  lines[1].alpha = 0.0;
  lines[1].beta = 180.0;
  const std::array<int, 2> signs{{1, -1}};
  cv::Mat band(cam.height, cam.width, CV_8UC1, cv::Scalar(100));
  band.colRange(140, 180).setTo(200);
  band.colRange(110, 120).setTo(200);  // a same-sign edge 30 px outside the left edge
  ASSERT_TRUE(monitor.check(band, lines, signs, cam.v0).found);
  // An empty image; a colour image; a tiny one.
  EXPECT_FALSE(monitor.check(cv::Mat(), lines, signs, cam.v0).found);
  EXPECT_FALSE(
      monitor
          .check(cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar::all(0)), lines, signs, cam.v0)
          .found);
  EXPECT_FALSE(monitor.check(cv::Mat(3, 3, CV_8UC1, cv::Scalar(0)), lines, signs, cam.v0).found);
  // Lines outside the image (to the left, the right) and not finite.
  std::array<geometry::ImageLine, 2> outside = lines;
  outside[0].beta = -500.0;
  outside[1].beta = -400.0;
  EXPECT_FALSE(monitor.check(band, outside, signs, cam.v0).found);
  outside[0].beta = 900.0;
  outside[1].beta = 950.0;
  EXPECT_FALSE(monitor.check(band, outside, signs, cam.v0).found);
  std::array<geometry::ImageLine, 2> nan = lines;
  nan[0].beta = std::numeric_limits<double>::quiet_NaN();
  nan[1].alpha = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(monitor.check(band, nan, signs, cam.v0).found);
  // Edges at the image border: the window leaves the image, nothing read beyond it.
  std::array<geometry::ImageLine, 2> border = lines;
  border[0].beta = 2.0;
  border[1].beta = cam.width - 3.0;
  monitor.check(band, border, signs, cam.v0);
  // No sign (an untracked edge).
  EXPECT_FALSE(monitor.check(band, lines, {{0, 0}}, cam.v0).found);
}

// The counters: an episode of the band is one onset however long it lasts; a frame without a
// track ends it, so the band found again afterwards is a second onset.
TEST(LookAlikeEdgeMonitor, EachEpisodeIsOneOnset) {
  const geometry::CameraIntrinsics cam;
  vision::LookAlikeEdgeMonitor monitor;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 2);
  std::mt19937 rng(2);
  Scene s;
  ASSERT_TRUE(trackedScene(renderer, cam, -1.2, 0.05, 0.0, 0.0, rng, &s));
  const cv::Mat clean = s.frame.image.clone();
  cv::Mat band = clean.clone();
  sim::drawDistractorBand(s.frame.truth, cam.v0, 6.0, 10.0, 70.0, &band);
  for (int k = 0; k < 5; ++k) monitor.update(clean, s.frame.truth, s.signs, cam.v0);
  for (int k = 0; k < 10; ++k) monitor.update(band, s.frame.truth, s.signs, cam.v0);
  monitor.untracked();
  for (int k = 0; k < 3; ++k) monitor.update(band, s.frame.truth, s.signs, cam.v0);
  for (int k = 0; k < 2; ++k) monitor.update(clean, s.frame.truth, s.signs, cam.v0);
  EXPECT_EQ(monitor.counters().frames_checked, 20u);
  EXPECT_EQ(monitor.counters().frames_found, 13u);
  EXPECT_EQ(monitor.counters().onsets, 2u);
}
