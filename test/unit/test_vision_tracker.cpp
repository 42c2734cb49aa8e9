// Line tracker (vision/line_tracker.h) on rendered sequences with known truth: accuracy on
// the paper's sinusoidal motion in clutter with sigma = 3 grey noise, the ViSP backend as
// reference peer on the same frames, the predicted search centre at fast rotation, and
// every bad input of the issue (LOST or correct, never confidently wrong, counted).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "pole_quad/sim/fast_motion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/render_motion.h"
#include "pole_quad/vision/line_tracker.h"

using namespace pole_quad;

namespace {
constexpr double kRadToDeg = 57.29577951308232;

struct Scores {
  int frames = 0, lost = 0, wrong = 0;
  double alpha_rms_deg = 0, beta_rms_px = 0;
};

// "Correct" = both edges within 1 px and 0.5 deg of the truth.
bool correct(const vision::TrackResult& r, const sim::RenderedFrame& f) {
  for (int i = 0; i < 2; ++i)
    if (std::abs(r.lines[i].line.beta - f.truth[i].beta) > 1.0 ||
        std::abs(r.lines[i].line.alpha - f.truth[i].alpha) > 0.5 / kRadToDeg)
      return false;
  return true;
}

// Tallies a result: lost (no valid lines) or wrong (valid but not correct).
void tally(const vision::TrackResult& r, const sim::RenderedFrame& f, int* lost, int* wrong) {
  if (!r.valid())
    ++*lost;
  else if (!correct(r, f))
    ++*wrong;
}

geometry::CameraPose cameraPoseOf(const sim::VehiclePose& q) {
  return sim::PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad, q.pitch_rad,
                                                  q.yaw_rad);
}

Scores runSinusoid(vision::TrackerBackend backend, int frames) {
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 1);
  vision::VisionParams vp;
  vp.backend = backend;
  vision::LineTracker tracker(vp, cam, 0.15);
  const sim::SinusoidalMotion motion;
  std::mt19937 rng(7);
  Scores s;
  double sa = 0, sb = 0;
  int n = 0;
  for (int k = 0; k < frames; ++k) {
    sim::RenderedFrame f;
    renderer.render(cameraPoseOf(motion.at(0.01 * k)), rng, &f);
    const auto r = tracker.update(f.image);
    ++s.frames;
    if (!r.valid()) {
      ++s.lost;
      continue;
    }
    if (!correct(r, f)) ++s.wrong;
    for (int i = 0; i < 2; ++i) {
      sa += std::pow(r.lines[i].line.alpha - f.truth[i].alpha, 2);
      sb += std::pow(r.lines[i].line.beta - f.truth[i].beta, 2);
      ++n;
    }
  }
  s.alpha_rms_deg = n ? std::sqrt(sa / n) * kRadToDeg : NAN;
  s.beta_rms_px = n ? std::sqrt(sb / n) : NAN;
  return s;
}
}  // namespace

// 1500 frames (15 s of the 100 Hz sinusoid) rather than the 6000 to keep the test
// short; `track_images --synthetic 6000` reports the full figure. The 1500-frame RMS
// (0.088 px, 0.020 deg) is within 5 % of the 6000-frame one (0.092 px, 0.020 deg), far
// inside the limits, which are therefore asserted unchanged.
TEST(LineTracker, SinusoidalMotionInClutterMeetsAccuracy) {
  const Scores s = runSinusoid(vision::TrackerBackend::kRansac, 1500);
  EXPECT_EQ(s.lost, 0);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_LE(s.beta_rms_px, 0.15);
  EXPECT_LE(s.alpha_rms_deg, 0.1);
}

#ifdef POLE_QUAD_HAVE_VISP
TEST(LineTracker, AtLeastAsAccurateAsVispOnTheSameFrames) {
  const Scores ours = runSinusoid(vision::TrackerBackend::kRansac, 600);
  const Scores visp = runSinusoid(vision::TrackerBackend::kVisp, 600);
  RecordProperty("visp_beta_rms_px", std::to_string(visp.beta_rms_px));
  EXPECT_LE(ours.lost, visp.lost);
  EXPECT_LE(ours.beta_rms_px, visp.beta_rms_px);
  EXPECT_LE(ours.alpha_rms_deg, visp.alpha_rms_deg);
}
#endif

TEST(LineTracker, PredictionKeepsTrackAtRatesWherePreviousLineLosesIt) {
  // Yaw oscillation of 8 deg at 5 Hz: peak 250 deg/s, about 12-13 px per frame at 100 Hz,
  // beyond the +-12 px search from the previous line.
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 3);
  sim::SinusoidalMotion motion;
  motion.amp_yaw_rad = 8.0 / kRadToDeg;
  motion.freq_yaw_hz = 5.0;
  int lost[2] = {0, 0}, wrong[2] = {0, 0};
  for (int use_prediction = 0; use_prediction < 2; ++use_prediction) {
    // The paper's search: around the previous line, +-12 px, no recovery within the frame
    // (the defaults track this motion without a prediction: FastMotion below).
    vision::VisionParams paper;
    paper.tracker.constant_velocity_prediction = false;
    paper.tracker.max_search_half_length_px = paper.tracker.search_half_length_px;
    paper.tracker.recover_in_frame = false;
    vision::LineTracker tracker(paper, cam, 0.15);
    std::mt19937 rng(5), pred_noise_rng(6);
    std::normal_distribution<double> pred_noise(0.0, 1.0);  // a 1 px-noisy prediction
    for (int k = 0; k < 300; ++k) {
      sim::RenderedFrame f;
      renderer.render(cameraPoseOf(motion.at(0.01 * k)), rng, &f);
      std::array<geometry::ImageLine, 2> pred = f.truth;
      for (auto& l : pred) l.beta += pred_noise(pred_noise_rng);
      tally(tracker.update(f.image, use_prediction ? &pred : nullptr), f, &lost[use_prediction],
            &wrong[use_prediction]);
    }
  }
  EXPECT_GE(lost[0], 5);  // the previous-line search loses the pole repeatedly
  EXPECT_EQ(lost[1], 0);  // the predicted search keeps it
  EXPECT_EQ(wrong[1], 0);
  EXPECT_LE(wrong[0], 2);  // lost, not wrong (a frame may straddle the loss)
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override { warmUp(); }
  void warmUp() {
    sim::RenderedFrame f = frame(sim::RenderParams(), 0.0);
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(tracker_.update(f.image).valid());
  }
  sim::RenderedFrame frame(const sim::RenderParams& p, double y) {
    if (!renderer_ || !sameNuisances(renderer_->params(), p))
      renderer_.reset(new sim::PoleRenderer(cam_, geometry::PoleParams(), p, 1));
    const sim::PoleRenderer& r = *renderer_;
    sim::RenderedFrame f;
    r.render(sim::PoleRenderer::cameraPoseFromVehicle(-1.2, y, -1.0, 0.02, 0.0, 0.0), rng_, &f);
    return f;
  }
  // Tracks frames renderings with nuisances p, the vehicle stepping dy_m sideways per frame.
  struct Tally {
    int lost = 0, wrong = 0;
  };
  Tally track(const sim::RenderParams& p, int frames, double dy_m) {
    Tally t;
    for (int k = 0; k < frames; ++k) {
      const auto f = frame(p, dy_m * k);
      tally(tracker_.update(f.image), f, &t.lost, &t.wrong);
    }
    return t;
  }
  static bool sameNuisances(const sim::RenderParams& a, const sim::RenderParams& b) {
    return a.distractor_offset_px == b.distractor_offset_px &&
           a.occluder_top_fraction == b.occluder_top_fraction &&
           a.occluder_bottom_fraction == b.occluder_bottom_fraction;
  }
  std::unique_ptr<sim::PoleRenderer> renderer_;
  geometry::CameraIntrinsics cam_;
  vision::LineTracker tracker_{vision::VisionParams(), cam_, 0.15};
  std::mt19937 rng_{9};
};

TEST_F(BadInput, BlackAndSaturatedFramesAreLostAndCounted) {
  const auto before = tracker_.counters();
  EXPECT_EQ(tracker_.update(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))).status,
            vision::TrackStatus::kLost);
  EXPECT_EQ(tracker_.update(cv::Mat(240, 320, CV_8UC1, cv::Scalar(255))).status,
            vision::TrackStatus::kLost);
  const auto after = tracker_.counters();
  EXPECT_EQ(after.lost - before.lost, 2u);
  EXPECT_EQ(after.rejected_few_inliers - before.rejected_few_inliers, 1u);  // track dropped
  EXPECT_EQ(after.rejected_not_found - before.rejected_not_found, 1u);      // bootstrap fails
  warmUp();  // and it recovers on the next good frame
}

TEST_F(BadInput, WrongSizeOrEncodingIsRejectedAndCounted) {
  const auto before = tracker_.counters().rejected_bad_image;
  EXPECT_EQ(tracker_.update(cv::Mat(480, 640, CV_8UC1, cv::Scalar(100))).reason,
            vision::RejectReason::kBadImage);
  EXPECT_EQ(tracker_.update(cv::Mat(240, 320, CV_8UC3, cv::Scalar(1, 2, 3))).reason,
            vision::RejectReason::kBadImage);
  EXPECT_EQ(tracker_.update(cv::Mat(240, 320, CV_16UC1, cv::Scalar(1000))).reason,
            vision::RejectReason::kBadImage);
  EXPECT_EQ(tracker_.update(cv::Mat()).reason, vision::RejectReason::kBadImage);
  EXPECT_EQ(tracker_.counters().rejected_bad_image - before, 4u);
  // The track survives bad frames: the next good frame is tracked, not bootstrapped.
  const auto f = frame(sim::RenderParams(), 0.0);
  EXPECT_EQ(tracker_.update(f.image).status, vision::TrackStatus::kTracking);
}

TEST_F(BadInput, PoleLeavingTheViewIsLostOrCorrect) {
  const Tally t = track(sim::RenderParams(), 251, 0.004);  // 1 m sideways: out of view
  EXPECT_EQ(t.wrong, 0);
  EXPECT_GE(t.lost, 20);
  EXPECT_GT(tracker_.counters().lost, 0u);
}

TEST_F(BadInput, OccluderOverAThirdOfThePoleHeight) {
  sim::RenderParams p;
  p.occluder_top_fraction = 0.33;
  p.occluder_bottom_fraction = 0.66;
  const Tally t = track(p, 50, 0.002);
  EXPECT_EQ(t.wrong, 0);
  EXPECT_EQ(t.lost, 0);  // two thirds of the samples suffice
}

TEST_F(BadInput, StrongBackgroundEdgeBesideThePoleEdge) {
  for (double off : {3.0, 5.0, 8.0}) {
    sim::RenderParams p;
    p.distractor_offset_px = off;
    const Tally t = track(p, 40, 0.002);
    EXPECT_EQ(t.wrong, 0) << "offset " << off << " px, lost " << t.lost;
    std::printf("distractor %.0f px: %d lost, %d wrong of 40\n", off, t.lost, t.wrong);
  }
}

TEST(LineTrackerBackends, VispUnavailableOrWorking) {
  vision::VisionParams vp;
  vp.backend = vision::TrackerBackend::kVisp;
#ifdef POLE_QUAD_HAVE_VISP
  vision::LineTracker t(vp, geometry::CameraIntrinsics(), 0.15);
  EXPECT_EQ(t.backendName(), "visp");
#else
  EXPECT_THROW(vision::LineTracker(vp, geometry::CameraIntrinsics(), 0.15), std::invalid_argument);
#endif
}

TEST(LineTracker, ExposureChangesRollingShutterAndMotionBlur) {
  // Exposure steps between 100 % and 55 % every 25 frames; a PS3-Eye-like rolling shutter
  // (8 ms readout) and 5 ms exposure on the sinusoid sped up 3x (up to 130 px/s). The
  // reference is the truth when the middle row is half exposed (4 + 2.5 ms into the frame);
  // the remaining skew is a slant of < 0.3 deg, so "correct" (1 px, 0.5 deg) must hold.
  const geometry::CameraIntrinsics cam;
  sim::RenderParams bright, dim;
  bright.readout_s = dim.readout_s = 0.008;
  bright.exposure_s = dim.exposure_s = 0.005;
  dim.exposure_gain = 0.55;
  sim::PoleRenderer rb(cam, geometry::PoleParams(), bright, 1),
      rd(cam, geometry::PoleParams(), dim, 1);
  vision::LineTracker tracker(vision::VisionParams(), cam, 0.15);
  sim::SinusoidalMotion motion;
  motion.freq_x_hz *= 3;
  motion.freq_y_hz *= 3;
  motion.freq_roll_hz *= 3;
  motion.freq_pitch_hz *= 3;
  std::mt19937 rng(21);
  int lost = 0, wrong = 0;
  for (int k = 0; k < 300; ++k) {
    auto pose = [&](double t) { return cameraPoseOf(motion.at(t)); };
    sim::RenderedFrame f;
    ((k / 25) % 2 ? rd : rb).render(pose(0.01 * k), pose(0.01 * k + 0.01), rng, &f);
    ASSERT_TRUE(rb.truthLines(pose(0.01 * k + 0.0065), &f.truth));
    tally(tracker.update(f.image), f, &lost, &wrong);
  }
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(wrong, 0);
}

// vision::validate: the tracker's configuration checked at start.
TEST(VisionParamsValidation, DefaultsPassAndEachBadValueIsNamed) {
  EXPECT_TRUE(vision::validate(vision::VisionParams()).empty());
  vision::VisionParams p;
  p.tracker.ransac_threshold_px = 0.0;  // no sample could ever be an inlier
  auto e = vision::validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].rfind("ransac_threshold_px = 0 (", 0), 0u) << e[0];
  p = vision::VisionParams();
  p.tracker.samples_per_line = 20;
  p.tracker.min_inliers = 30;  // more inliers than samples: the track would never hold
  e = vision::validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].rfind("min_inliers = 30 (", 0), 0u) << e[0];
  p = vision::VisionParams();
  p.bootstrap.canny_low = 80.0;  // above canny_high = 60
  e = vision::validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].rfind("canny_low = 80 (", 0), 0u) << e[0];
  p = vision::VisionParams();
  p.bootstrap.min_range_m = 3.0;
  p.bootstrap.max_range_m = 1.0;
  e = vision::validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].rfind("max_range_m = 1 (", 0), 0u) << e[0];
  p = vision::VisionParams();
  p.tracker.min_gradient = std::nan("");
  e = vision::validate(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].rfind("min_gradient = nan (", 0), 0u) << e[0];
}

// setParams: a reconfigure keeps the track (the next frame is tracked, not bootstrapped) and
// the new thresholds apply from that frame.
TEST(LineTracker, SetParamsKeepsTheTrackAndAppliesTheNewThresholds) {
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 1);
  const sim::SinusoidalMotion motion;
  std::mt19937 rng(9);
  vision::LineTracker tracker(vision::VisionParams(), cam, 0.15);
  auto frame = [&](int k) {
    sim::RenderedFrame f;
    renderer.render(cameraPoseOf(motion.at(0.01 * k)), rng, &f);
    return f;
  };
  for (int k = 0; k < 50; ++k) tracker.update(frame(k).image);
  ASSERT_TRUE(tracker.tracking());
  const uint64_t attempts = tracker.counters().bootstrap_attempts;

  vision::VisionParams p;
  p.tracker.samples_per_line = 40;  // fewer samples, a wider RANSAC threshold
  p.tracker.ransac_threshold_px = 0.5;
  tracker.setParams(p);
  EXPECT_EQ(tracker.params().tracker.samples_per_line, 40);
  int wrong = 0;
  for (int k = 50; k < 150; ++k) {
    const sim::RenderedFrame f = frame(k);
    const auto r = tracker.update(f.image);
    ASSERT_TRUE(r.valid()) << "frame " << k;
    if (k == 50) {
      EXPECT_EQ(r.status, vision::TrackStatus::kTracking) << "re-bootstrapped";
    }
    if (!correct(r, f)) ++wrong;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(tracker.counters().bootstrap_attempts, attempts);

  // Thresholds that cannot hold the track (more inliers than samples can give) apply at once.
  vision::VisionParams strict = p;
  strict.tracker.samples_per_line = 20;
  strict.tracker.min_inliers = 30;
  tracker.setParams(strict);
  EXPECT_FALSE(tracker.update(frame(150).image).valid());

  // The backend is not a reconfigurable choice: refused, the tracker unchanged.
  vision::VisionParams visp = p;
  visp.backend = vision::TrackerBackend::kVisp;
  EXPECT_THROW(tracker.setParams(visp), std::invalid_argument);
  EXPECT_EQ(tracker.params().tracker.min_inliers, 30);
}

// The fast-motion footage (sim/fast_motion.h): no lost frame at up to 25 px and 2 deg a
// frame, with blur, low contrast and a partly occluded edge; beta within 0.3 px and alpha
// within 0.1 deg of the truth (RMS), every frame within 1 px and 0.5 deg.
namespace {
struct FastScores {
  int lost = 0, wrong = 0;
  double beta_rms_px = 0, alpha_rms_deg = 0, max_shift_px = 0, max_rotation_deg = 0;
  vision::TrackerCounters counters;
};

vision::VisionParams paperSearch() {
  vision::VisionParams p;
  p.tracker.constant_velocity_prediction = false;
  p.tracker.max_search_half_length_px = p.tracker.search_half_length_px;
  p.tracker.recover_in_frame = false;
  return p;
}

// frames of scenario s; with drop_every > 0, drop_count frames are dropped (the camera's
// burst losses) after every frame k = drop_offset (mod drop_every).
FastScores runFast(sim::FastScenario s, const vision::VisionParams& vp, int frames,
                   int drop_every = 0, int drop_count = 0, int drop_offset = 0) {
  const sim::FastMotionSequence seq(s, 1);
  vision::LineTracker tracker(vp, seq.renderer().camera(), 0.15);
  std::mt19937 rng(7);
  FastScores r;
  double sa = 0, sb = 0;
  int n = 0;
  for (int k = 0; k < frames; ++k) {
    if (drop_every > 0 && k > drop_offset && (k - drop_offset) % drop_every == 1) k += drop_count;
    sim::RenderedFrame f;
    if (!seq.frame(k, rng, &f)) {
      ADD_FAILURE() << "frame " << k;
      break;
    }
    double shift, rot;
    seq.motion(k, &shift, &rot);
    r.max_shift_px = std::max(r.max_shift_px, shift);
    r.max_rotation_deg = std::max(r.max_rotation_deg, rot);
    const auto res = tracker.update(f.image);
    tally(res, f, &r.lost, &r.wrong);
    if (!res.valid()) continue;
    for (int i = 0; i < 2; ++i) {
      sa += std::pow(res.lines[i].line.alpha - f.truth[i].alpha, 2);
      sb += std::pow(res.lines[i].line.beta - f.truth[i].beta, 2);
      ++n;
    }
  }
  r.alpha_rms_deg = n ? std::sqrt(sa / n) * kRadToDeg : NAN;
  r.beta_rms_px = n ? std::sqrt(sb / n) : NAN;
  r.counters = tracker.counters();
  return r;
}
}  // namespace

TEST(FastMotion, EveryScenarioIsTrackedWithoutLossAndWithinTheAccuracy) {
  for (int i = 0; i < sim::kFastScenarioCount; ++i) {
    const auto s = static_cast<sim::FastScenario>(i);
    const FastScores r = runFast(s, vision::VisionParams(), 400);
    const char* name = sim::toString(s);
    std::printf(
        "%-14s shift %.1f px rot %.2f deg: lost %d wrong %d beta %.3f px alpha %.3f deg "
        "wide %llu band %llu full %llu\n",
        name, r.max_shift_px, r.max_rotation_deg, r.lost, r.wrong, r.beta_rms_px, r.alpha_rms_deg,
        (unsigned long long)r.counters.recovered_wide_search,
        (unsigned long long)r.counters.recovered_band_bootstrap,
        (unsigned long long)r.counters.recovered_full_bootstrap);
    EXPECT_EQ(r.lost, 0) << name;
    EXPECT_EQ(r.wrong, 0) << name;
    EXPECT_LE(r.beta_rms_px, 0.3) << name;
    EXPECT_LE(r.alpha_rms_deg, 0.1) << name;
    // The footage is as hard as it says.
    if (s == sim::FastScenario::kRoll) {
      EXPECT_GE(r.max_rotation_deg, 1.95);
    } else if (s == sim::FastScenario::kStartStop) {
      EXPECT_GE(r.max_shift_px, 20.0);
    } else {
      EXPECT_GE(r.max_shift_px, 24.5) << name;
    }
  }
}

TEST(FastMotion, ThePapersSearchLosesWhatThePredictionKeeps) {
  // Start-stop sweeps: each start and stop jumps by 15-20 px a frame, beyond +-12 px.
  const FastScores paper = runFast(sim::FastScenario::kStartStop, paperSearch(), 400);
  const FastScores ours = runFast(sim::FastScenario::kStartStop, vision::VisionParams(), 400);
  EXPECT_GE(paper.lost, 20);
  EXPECT_EQ(paper.wrong, 0);
  EXPECT_EQ(ours.lost, 0);
  EXPECT_EQ(ours.wrong, 0);
  // The starts and stops are caught by the wider search within the frame, not the bootstrap.
  EXPECT_GE(ours.counters.recovered_wide_search, 10u);
  EXPECT_EQ(ours.counters.bootstrap_attempts, 1u);
  EXPECT_EQ(ours.counters.bootstrapped, 1u);
  EXPECT_EQ(ours.counters.tracking, 399u);
}

TEST(FastMotion, DroppedFramesAreRecoveredWithinTheFrameAndCounted) {
  // Two frames dropped at the pan's fastest, 25 px a frame (its zero crossings, every 10.2
  // frames from frame 5): jumps of 75 px, beyond the widest search; the bootstrap near the
  // prediction or on the full frame finds the pole.
  const FastScores r = runFast(sim::FastScenario::kPan, vision::VisionParams(), 300, 51, 2, 5);
  const auto& c = r.counters;
  std::printf("drops: lost %d wrong %d wide %llu band %llu full %llu\n", r.lost, r.wrong,
              (unsigned long long)c.recovered_wide_search,
              (unsigned long long)c.recovered_band_bootstrap,
              (unsigned long long)c.recovered_full_bootstrap);
  EXPECT_EQ(r.lost, 0);
  EXPECT_EQ(r.wrong, 0);
  EXPECT_GE(c.recovered_band_bootstrap + c.recovered_full_bootstrap, 3u);
  EXPECT_EQ(c.lost, 0u);
  EXPECT_EQ(c.bootstrapped, 1u + c.recovered_band_bootstrap + c.recovered_full_bootstrap);
  EXPECT_EQ(c.tracking + c.bootstrapped, c.frames);
  // Without the recovery each of those frames is lost.
  vision::VisionParams off;
  off.tracker.recover_in_frame = false;
  const FastScores none = runFast(sim::FastScenario::kPan, off, 300, 51, 2, 5);
  EXPECT_GE(none.lost, 3);
  EXPECT_EQ(none.wrong, 0);
}

TEST(FastMotion, RecoveryIsReportedInTheResult) {
  const sim::FastMotionSequence seq(sim::FastScenario::kStartStop, 1);
  vision::LineTracker tracker(vision::VisionParams(), seq.renderer().camera(), 0.15);
  std::mt19937 rng(3);
  int wide = 0, widened = 0;
  for (int k = 0; k < 120; ++k) {
    sim::RenderedFrame f;
    ASSERT_TRUE(seq.frame(k, rng, &f));
    const auto r = tracker.update(f.image);
    ASSERT_TRUE(r.valid()) << k;
    if (k > 1) {
      EXPECT_TRUE(r.used_velocity);
    }
    if (r.recovery == vision::Recovery::kWideSearch) {
      ++wide;
      EXPECT_EQ(r.status, vision::TrackStatus::kTracking);
      EXPECT_NE(r.recovered_from, vision::RejectReason::kNone);
    } else {
      EXPECT_EQ(r.recovered_from, vision::RejectReason::kNone);
    }
    if (r.search_half_length_px > 12) ++widened;
  }
  EXPECT_EQ(static_cast<std::uint64_t>(wide), tracker.counters().recovered_wide_search);
  EXPECT_GE(wide, 2);
  EXPECT_EQ(static_cast<std::uint64_t>(widened), tracker.counters().widened_searches);
  EXPECT_GE(widened, 5);  // after each start and stop the search grows, then shrinks back
  EXPECT_LT(widened, 100);
  EXPECT_STREQ(vision::toString(vision::Recovery::kBandBootstrap), "band_bootstrap");
}

// The false-lock guard: a dark band beside the pole's near edge (the SIL's distractor_edge),
// the track lost for a frame, then 20 frames with the band, the vehicle 0-0.28 m to the side.
// Unconstrained, the bootstrap takes the band's outer edge with the pole's far edge (a pole
// ~25 % wider: nearer by as much) or finds no pair at all. With the filter's prediction of the
// pair the tracker refuses such a pair, searches around the predicted lines with the track's
// own edge polarity instead (counted as an expected_search recovery) and takes only the pole.
// The same holds when the filter's lines only check the pair and do not centre the search
// (the onboard default, use_prediction off): the third tracker.
TEST(LineTracker, AfterALossAPairWiderThanThePredictionIsRefused) {
  const geometry::CameraIntrinsics cam;
  sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 1);
  int frames = 0, false_unguarded = 0, false_guarded = 0, refused = 0, correct_guarded = 0;
  int false_checked = 0, searched_checked = 0, correct_checked = 0, searched = 0;
  std::uint64_t counted = 0, counted_checked = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    vision::LineTracker free_tracker(vision::VisionParams(), cam, 0.15);
    vision::LineTracker guarded(vision::VisionParams(), cam, 0.15);
    vision::LineTracker checked(vision::VisionParams(), cam, 0.15);
    const double y = 0.04 * seed - 0.04;
    const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(-1.2, y, -1.0, 0.02, 0.0, 0.0);
    sim::RenderedFrame f;
    int tracked = 0;
    for (int k = 0; k < 20 && tracked < 3; ++k) {
      renderer.render(pose, rng, &f);
      const bool a = free_tracker.update(f.image).valid();
      const bool b = guarded.update(f.image, &f.truth).valid();
      const bool c = checked.update(f.image, nullptr, &f.truth).valid();
      tracked = a && b && c ? tracked + 1 : 0;
    }
    ASSERT_EQ(tracked, 3) << "seed " << seed;
    const cv::Mat black(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
    free_tracker.update(black);
    guarded.update(black, &f.truth);
    checked.update(black, nullptr, &f.truth);
    ASSERT_FALSE(guarded.tracking());
    ASSERT_FALSE(checked.tracking());
    const std::uint64_t before = guarded.counters().recovered_expected_search;
    const std::uint64_t before_checked = checked.counters().recovered_expected_search;
    for (int k = 0; k < 20; ++k) {
      renderer.render(pose, rng, &f);
      sim::drawDistractorBand(f.truth, cam.v0, 6.0, 10.0, 70.0, &f.image);
      const double true_width = f.truth[1].beta - f.truth[0].beta;
      const auto off = [&](const vision::TrackResult& r) {
        return std::abs(r.lines[1].line.beta - r.lines[0].line.beta - true_width);
      };
      const vision::TrackResult a = free_tracker.update(f.image);
      const vision::TrackResult b = guarded.update(f.image, &f.truth);
      const vision::TrackResult c = checked.update(f.image, nullptr, &f.truth);
      ++frames;
      if (c.valid() && off(c) > 4.0) ++false_checked;
      if (c.recovery == vision::Recovery::kExpectedSearch) ++searched_checked;
      if (c.valid() && correct(c, f)) ++correct_checked;
      if (a.valid() && off(a) > 4.0) ++false_unguarded;
      if (b.valid() && off(b) > 4.0) ++false_guarded;
      if (b.valid() && correct(b, f)) ++correct_guarded;
      if (!b.valid() && b.reason == vision::RejectReason::kPairGeometry) ++refused;
      if (b.recovery == vision::Recovery::kExpectedSearch) ++searched;
    }
    counted += guarded.counters().recovered_expected_search - before;
    counted_checked += checked.counters().recovered_expected_search - before_checked;
  }
  std::printf(
      "band beside the pole after a loss, %d frames: unguarded %d false pairs; guarded "
      "%d false, %d refused, %d found by the expected search, %d correct; checked only %d false, "
      "%d found by the expected search, %d correct\n",
      frames, false_unguarded, false_guarded, refused, searched, correct_guarded, false_checked,
      searched_checked, correct_checked);
  EXPECT_GE(false_unguarded, frames / 4);  // the hazard is real without the guard
  EXPECT_EQ(false_guarded, 0);
  EXPECT_EQ(false_checked, 0);
  // Each of the 8 losses ends in the first frame (the search then tracks from the pole), and
  // the pole's lines are within 1 px and 0.5 deg from then on.
  EXPECT_EQ(searched, 8);
  EXPECT_EQ(searched_checked, 8);
  EXPECT_EQ(counted, 8u);
  EXPECT_EQ(counted_checked, 8u);
  EXPECT_EQ(correct_guarded, frames);
  EXPECT_EQ(correct_checked, frames);
}
