// Renderer (sim/pole_renderer.h): its truth agrees with the estimator's line model, the
// drawn edges sit where the truth says, noise has the configured sigma, bad poses are
// refused, and the frame has the camera's size and encoding.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/sim/pole_renderer.h"

using namespace pole_quad;

namespace {
sim::RenderParams cleanParams() {
  sim::RenderParams p;
  p.noise_sigma_grey = 0.0;
  p.edge_jitter_px = 0.0;
  p.cluttered_background = false;
  p.background_gradient_grey = 0.0;
  return p;
}
// Column where row v's intensity crosses the midpoint between the two sides of an edge
// near column c (linear interpolation) - an estimate independent of the tracker.
double midCrossing(const cv::Mat& im, int v, double c, double lo_grey, double hi_grey) {
  const double mid = 0.5 * (lo_grey + hi_grey);
  const std::uint8_t* p = im.ptr<std::uint8_t>(v);
  for (int u = static_cast<int>(c) - 4; u < static_cast<int>(c) + 4; ++u) {
    const double a = p[u], b = p[u + 1];
    if ((a - mid) * (b - mid) <= 0.0 && a != b) return u + (mid - a) / (b - a);
  }
  return NAN;
}
}  // namespace

TEST(Renderer, TruthAgreesWithEstimatorModel) {
  geometry::CameraIntrinsics cam;
  geometry::PoleParams pole;
  sim::PoleRenderer r(cam, pole, sim::RenderParams(), 1);
  const double poses[][5] = {
      {-1.2, 0.0, 0.0, 0.0, 0.0}, {-1.0, 0.2, 0.08, -0.05, 0.1}, {-1.5, -0.3, -0.1, 0.07, -0.2}};
  for (const auto& q : poses) {
    std::array<geometry::ImageLine, 2> truth;
    ASSERT_TRUE(r.truthLines(
        sim::PoleRenderer::cameraPoseFromVehicle(q[0], q[1], -1.0, q[2], q[3], q[4]), &truth));
    geometry::PoleView view;
    ASSERT_TRUE(geometry::projectPoleEdges(cam, pole, q[0], q[1], q[2], q[3], q[4], &view));
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(truth[i].alpha, view.lines[i].alpha, 1e-9);
      EXPECT_NEAR(truth[i].beta, view.lines[i].beta, 1e-7);
    }
    EXPECT_LT(truth[0].beta, truth[1].beta);
  }
}

TEST(Renderer, DrawnEdgesSitOnTheTruth) {
  geometry::CameraIntrinsics cam;
  sim::RenderParams p = cleanParams();
  sim::PoleRenderer r(cam, geometry::PoleParams(), p, 1);
  std::mt19937 rng(1);
  sim::RenderedFrame f;
  // Tilted (roll) and off-centre so that the edges cross many sub-pixel phases.
  ASSERT_TRUE(r.render(sim::PoleRenderer::cameraPoseFromVehicle(-1.1, 0.07, -1.0, 0.06, 0.0, 0.0),
                       rng, &f));
  ASSERT_TRUE(f.pole_in_view);
  // The right edge: dark limb (ambient grey) against the background.
  double sum = 0, n = 0, worst = 0;
  for (int v = 10; v < cam.height - 10; v += 3) {
    const double c = f.truth[1].columnAt(v, cam.v0);
    const double lo = f.image.at<std::uint8_t>(v, static_cast<int>(c) - 3);
    const double hi = f.image.at<std::uint8_t>(v, static_cast<int>(c) + 4);
    const double x = midCrossing(f.image, v, c, lo, hi);
    ASSERT_TRUE(std::isfinite(x)) << "row " << v;
    sum += x - c;
    worst = std::max(worst, std::abs(x - c));
    ++n;
  }
  // 8-bit quantisation and the ramp's linear interpolation: well under a tenth of a pixel.
  EXPECT_LT(std::abs(sum / n), 0.05);
  EXPECT_LT(worst, 0.2);
}

TEST(Renderer, NoiseHasConfiguredSigma) {
  geometry::CameraIntrinsics cam;
  sim::RenderParams clean = cleanParams(), noisy = cleanParams();
  noisy.noise_sigma_grey = 3.0;
  sim::PoleRenderer rc(cam, geometry::PoleParams(), clean, 5),
      rn(cam, geometry::PoleParams(), noisy, 5);
  std::mt19937 rng(3);
  sim::RenderedFrame fc, fn;
  const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.0, -1.0, 0.0, 0.0, 0.0);
  ASSERT_TRUE(rc.render(pose, rng, &fc));
  ASSERT_TRUE(rn.render(pose, rng, &fn));
  cv::Mat diff;
  fn.image.convertTo(diff, CV_64F);
  cv::Mat base;
  fc.image.convertTo(base, CV_64F);
  diff -= base;
  cv::Scalar mean, sd;
  cv::meanStdDev(diff, mean, sd);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  // Integer-rounded N(0, 3): sigma sqrt(9 + 1/12) = 3.01; 76800 samples give +-0.01.
  EXPECT_NEAR(sd[0], 3.0, 0.15);
}

TEST(Renderer, SizeEncodingAndDeterminism) {
  geometry::CameraIntrinsics cam = geometry::CameraIntrinsics().scaled(640, 480);
  sim::PoleRenderer r(cam, geometry::PoleParams(), sim::RenderParams(), 9);
  std::mt19937 a(4), b(4);
  sim::RenderedFrame fa, fb;
  const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.1, -1.0, 0.02, 0.03, 0.0);
  ASSERT_TRUE(r.render(pose, a, &fa));
  ASSERT_TRUE(r.render(pose, b, &fb));
  EXPECT_EQ(fa.image.type(), CV_8UC1);
  EXPECT_EQ(fa.image.cols, 640);
  EXPECT_EQ(fa.image.rows, 480);
  EXPECT_EQ(cv::norm(fa.image, fb.image, cv::NORM_INF), 0.0);
}

TEST(Renderer, PoleBehindCameraAndBadPose) {
  geometry::CameraIntrinsics cam;
  sim::PoleRenderer r(cam, geometry::PoleParams(), sim::RenderParams(), 2);
  std::mt19937 rng(1);
  sim::RenderedFrame f;
  // Looking away from the pole (yaw = pi): a frame of background, no truth.
  ASSERT_TRUE(
      r.render(sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0, -1, 0, 0, 3.14159), rng, &f));
  EXPECT_FALSE(f.pole_in_front);
  EXPECT_FALSE(f.pole_in_view);
  // Inside the pole: no silhouette.
  ASSERT_TRUE(r.render(sim::PoleRenderer::cameraPoseFromVehicle(0.01, 0, -1, 0, 0, 0), rng, &f));
  EXPECT_FALSE(f.pole_in_front);
  // Non-finite pose: refused.
  EXPECT_FALSE(r.render(sim::PoleRenderer::cameraPoseFromVehicle(NAN, 0, -1, 0, 0, 0), rng, &f));
}

TEST(Renderer, MotionBlurWidensTheEdgeAroundItsMidExposurePosition) {
  geometry::CameraIntrinsics cam;
  sim::RenderParams p = cleanParams();
  p.exposure_s = 0.01;
  p.pose_interval_s = 0.01;
  sim::PoleRenderer r(cam, geometry::PoleParams(), p, 1);
  std::mt19937 rng(1);
  sim::RenderedFrame f;
  const auto a = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.0, -1, 0, 0, 0);
  const auto b = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.02, -1, 0, 0, 0);  // ~4.5 px
  ASSERT_TRUE(r.render(a, b, rng, &f));
  std::array<geometry::ImageLine, 2> ta, tb;
  ASSERT_TRUE(r.truthLines(a, &ta));
  ASSERT_TRUE(r.truthLines(b, &tb));
  const double shift = std::abs(tb[1].beta - ta[1].beta);
  ASSERT_GT(shift, 3.0);
  // Count the columns in transition on the principal row: about ramp + shift wide.
  const int v = static_cast<int>(cam.v0);
  const double lo = p.pole_ambient_grey, hi = p.background_grey;
  int transition = 0;
  for (int u = 0; u < cam.width; ++u) {
    const double x = f.image.at<std::uint8_t>(v, u);
    if (u > std::min(ta[1].beta, tb[1].beta) - 3.0 && x > lo + 3 && x < hi - 3) ++transition;
  }
  EXPECT_GE(transition, static_cast<int>(shift));
  EXPECT_LE(transition, static_cast<int>(shift + 4.0));
  const double mid = 0.5 * (ta[1].beta + tb[1].beta);
  EXPECT_NEAR(midCrossing(f.image, v, mid, lo, hi), mid, 0.3);
}

// The background is the renderer's own: its fine texture is drawn from a generator seeded
// from the renderer's seed, not from OpenCV's process-wide cv::theRNG(), so a frame does not
// depend on how many renderers the process built before it.
TEST(Renderer, AFrameDoesNotDependOnTheRenderersBuiltBefore) {
  geometry::CameraIntrinsics cam;
  const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.05, -1.0, 0.01, 0.02, 0.0);
  auto frame = [&](std::uint32_t seed) {
    sim::PoleRenderer r(cam, geometry::PoleParams(), sim::RenderParams(), seed);
    std::mt19937 rng(4);
    sim::RenderedFrame f;
    EXPECT_TRUE(r.render(pose, rng, &f));
    return f.image;
  };
  const cv::Mat first = frame(7);
  for (std::uint32_t s = 20; s < 23; ++s) frame(s);  // other renderers in between
  EXPECT_EQ(cv::norm(first, frame(7), cv::NORM_INF), 0.0);
  // A different seed is a different background (not only different sensor noise).
  cv::Mat diff;
  cv::absdiff(first, frame(8), diff);
  EXPECT_GT(cv::mean(diff)[0], 3.0);
}

// A band render (the closed-loop simulator's tracking frames) is the full render inside the
// band, bit for bit, for both backgrounds, a tilted camera, motion blur and the occluder; the
// generator ends where the full render leaves it; outside the band the image is 0.
TEST(Renderer, BandRenderEqualsTheFullRenderInsideTheBand) {
  geometry::CameraIntrinsics cam;
  const auto a = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.05, -1.0, 0.04, 0.02, 0.01);
  const auto b = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.06, -1.0, 0.045, 0.02, 0.01);
  for (int variant = 0; variant < 4; ++variant) {
    sim::RenderParams p;
    p.fast_background = variant != 1;
    if (variant == 2) {
      p.exposure_s = 0.008;
      p.readout_s = 0.008;
    }
    if (variant == 3) {
      p.occluder_top_fraction = 0.3;
      p.occluder_bottom_fraction = 0.4;
      p.occluder_follows_left_edge = true;
    }
    sim::PoleRenderer r(cam, geometry::PoleParams(), p, 3);
    for (const cv::Range cols : {cv::Range(100, 200), cv::Range(0, 40), cv::Range(150, 320),
                                 cv::Range(137, 138), cv::Range(-5, 400)}) {
      std::mt19937 rf(9), rb(9);
      sim::RenderedFrame full, band;
      ASSERT_TRUE(r.render(a, b, rf, &full));
      ASSERT_TRUE(r.render(a, b, rb, &band, cols));
      const int c0 = std::max(0, cols.start), c1 = std::min(cam.width, cols.end);
      const cv::Rect in(c0, 0, c1 - c0, cam.height);
      EXPECT_EQ(cv::norm(full.image(in), band.image(in), cv::NORM_INF), 0.0)
          << "variant " << variant << " columns " << cols.start << "-" << cols.end;
      if (c0 > 0) EXPECT_EQ(cv::countNonZero(band.image(cv::Rect(0, 0, c0, cam.height))), 0);
      if (c1 < cam.width)
        EXPECT_EQ(cv::countNonZero(band.image(cv::Rect(c1, 0, cam.width - c1, cam.height))), 0);
      EXPECT_EQ(rf(), rb()) << "the generator must advance as for the full frame";
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(full.truth[i].alpha, band.truth[i].alpha);
        EXPECT_EQ(full.truth[i].beta, band.truth[i].beta);
      }
    }
  }
}
