// vision::PoleTrackingCycle, the frame cycle the tracker nodelet, the replay and the offline
// closed loop share: which frames consult the filter's estimate (every frame with
// use_prediction, else only those after a loss), that after a loss the estimate guards the
// re-lock against the SIL's distractor band as the nodelet's tracker did, and that the
// look-alike monitor runs on tracked frames only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/vision/pole_tracking_cycle.h"

using namespace pole_quad;

namespace {

std::uint64_t predictions(const vision::PoleTrackingCycle& c) {
  const auto& n = c.predictor().counters();
  return std::accumulate(n.begin(), n.end(), std::uint64_t{0});
}

vision::PredictorEstimate estimateAt(double t, double x, double y, double roll) {
  vision::PredictorEstimate e;
  e.stamp_s = t;
  e.x_m = x;
  e.y_m = y;
  e.roll_rad = roll;
  return e;
}

}  // namespace

TEST(PoleTrackingCycle, OnlyFramesAfterALossConsultTheEstimateUnlessAskedForEveryFrame) {
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 1);
  std::mt19937 rng(1);
  const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.0, -1.0, 0.0, 0.0, 0.0);
  vision::PoleTrackingCycle cycle(vision::VisionParams(), vision::LinePredictorParams(), cam,
                                  geometry::PoleParams());
  sim::RenderedFrame f;
  double t = 0.0;
  // Lost at the start: the first frame asks for the estimate (none yet), then it tracks.
  for (int k = 0; k < 10; ++k, t += 0.01) {
    renderer.render(pose, rng, &f);
    cycle.setEstimate(estimateAt(t, -1.2, 0.0, 0.0));
    cycle.process(t, f.image);
  }
  ASSERT_TRUE(cycle.tracker().tracking());
  const std::uint64_t while_lost = predictions(cycle);
  EXPECT_EQ(while_lost, 1u);  // the first frame only
  for (int k = 0; k < 20; ++k, t += 0.01) {
    renderer.render(pose, rng, &f);
    cycle.setEstimate(estimateAt(t - 0.01, -1.2, 0.0, 0.0));
    const vision::TrackingCycleResult r = cycle.process(t, f.image);
    EXPECT_FALSE(r.have_estimate);
    EXPECT_FALSE(r.used_prediction);
  }
  EXPECT_EQ(predictions(cycle), while_lost);  // tracking frames did not consult it
  // A black frame loses the pole; the next frame asks (and has) the estimate.
  cycle.process(t, cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(0)));
  t += 0.01;
  renderer.render(pose, rng, &f);
  const vision::TrackingCycleResult after = cycle.process(t, f.image);
  EXPECT_TRUE(after.have_estimate);
  EXPECT_FALSE(after.used_prediction);
  // With use_prediction every frame consults it, and it centres the search.
  cycle.setUsePrediction(true);
  const std::uint64_t before = predictions(cycle);
  for (int k = 0; k < 10; ++k) {
    t += 0.01;
    renderer.render(pose, rng, &f);
    cycle.setEstimate(estimateAt(t - 0.01, -1.2, 0.0, 0.0));
    const vision::TrackingCycleResult r = cycle.process(t, f.image);
    EXPECT_TRUE(r.used_prediction);
    EXPECT_TRUE(r.track.used_prediction);
  }
  EXPECT_EQ(predictions(cycle), before + 10);
}

// The nodelet's guard, now the cycle's: after a loss the distractor band beside the pole is
// refused when the estimate is there (every re-lock on the pole), and is the hazard without it.
TEST(PoleTrackingCycle, AfterALossTheEstimateGuardsTheRelockAgainstTheBand) {
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 1);
  int frames = 0, false_with = 0, false_without = 0, correct_with = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    const double y = 0.04 * seed - 0.04;
    const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, y, -1.0, 0.02, 0.0, 0.0);
    vision::PoleTrackingCycle with(vision::VisionParams(), vision::LinePredictorParams(), cam,
                                   geometry::PoleParams());
    vision::PoleTrackingCycle without(vision::VisionParams(), vision::LinePredictorParams(), cam,
                                      geometry::PoleParams());
    sim::RenderedFrame f;
    double t = 0.0;
    for (int k = 0; k < 10; ++k, t += 0.01) {
      renderer.render(pose, rng, &f);
      with.process(t, f.image);
      without.process(t, f.image);
    }
    ASSERT_TRUE(with.tracker().tracking() && without.tracker().tracking()) << seed;
    const cv::Mat black(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
    with.process(t, black);
    without.process(t, black);
    for (int k = 0; k < 20; ++k) {
      t += 0.01;
      // The filter's estimate of the true pose (W y is the paper's; REP's is -y).
      with.setEstimate(estimateAt(t - 0.01, -1.2, y, 0.02));
      renderer.render(pose, rng, &f);
      sim::drawDistractorBand(f.truth, cam.v0, 6.0, 10.0, 70.0, &f.image);
      const double true_width = f.truth[1].beta - f.truth[0].beta;
      const vision::TrackResult a = with.process(t, f.image).track;
      const vision::TrackResult b = without.process(t, f.image).track;
      ++frames;
      const auto off = [&](const vision::TrackResult& r) {
        return std::abs(r.lines[1].line.beta - r.lines[0].line.beta - true_width);
      };
      if (a.valid() && off(a) > 4.0) ++false_with;
      if (b.valid() && off(b) > 4.0) ++false_without;
      if (a.valid() && std::abs(a.lines[0].line.beta - f.truth[0].beta) < 1.0 &&
          std::abs(a.lines[1].line.beta - f.truth[1].beta) < 1.0)
        ++correct_with;
    }
  }
  std::printf(
      "band after a loss, %d frames: with the estimate %d false, %d correct; without %d "
      "false\n",
      frames, false_with, correct_with, false_without);
  EXPECT_GE(false_without, frames / 4);  // the hazard is real without the estimate
  EXPECT_EQ(false_with, 0);
  EXPECT_EQ(correct_with, frames);
}

// The monitor through the cycle: the band is reported on tracked frames; a lost frame reports
// nothing and ends the episode.
TEST(PoleTrackingCycle, TheLookAlikeMonitorRunsOnTrackedFramesOnly) {
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 2);
  std::mt19937 rng(2);
  const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.05, -1.0, 0.0, 0.0, 0.0);
  vision::PoleTrackingCycle cycle(vision::VisionParams(), vision::LinePredictorParams(), cam,
                                  geometry::PoleParams());
  sim::RenderedFrame f;
  double t = 0.0;
  std::uint64_t tracked = 0;
  for (int k = 0; k < 10; ++k, t += 0.01) {
    renderer.render(pose, rng, &f);
    tracked += cycle.process(t, f.image).track.valid();
  }
  ASSERT_TRUE(cycle.tracker().tracking());
  int found = 0;
  for (int k = 0; k < 10; ++k, t += 0.01) {
    renderer.render(pose, rng, &f);
    sim::drawDistractorBand(f.truth, cam.v0, 6.0, 10.0, 70.0, &f.image);
    const vision::TrackingCycleResult r = cycle.process(t, f.image);
    tracked += r.track.valid();
    if (r.track.valid() && r.look_alike.found && r.look_alike.edge == 0) ++found;
  }
  EXPECT_EQ(found, 10);
  const vision::TrackingCycleResult lost =
      cycle.process(t, cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(0)));
  EXPECT_FALSE(lost.track.valid());
  EXPECT_FALSE(lost.look_alike.found);
  EXPECT_EQ(cycle.lookAlike().counters().onsets, 1u);
  EXPECT_EQ(cycle.lookAlike().counters().frames_checked, tracked);
}
