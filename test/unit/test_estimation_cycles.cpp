// The onboard estimation cycles (HorizontalEstimator, AltitudeEstimator) that the nodelets, the
// replay and the offline simulator share: every start and restart rule, the IMU sample a frame
// uses, and that the result depends on the inputs' stamps, not on which topic arrived first.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "pole_quad/estimation/altitude_estimator.h"
#include "pole_quad/estimation/horizontal_estimator.h"
#include "pole_quad/estimation/stamp_ordered_horizon.h"
#include "pole_quad/geometry/pole_projection.h"
#include "test_estimation_inputs.h"

using namespace pole_quad;
using estimation::AltitudeEstimator;
using estimation::HorizontalEstimator;
using estimation_test::linesAt;
using Frame = estimation::HorizontalEstimator::FrameOutcome;
using estimation::HorizontalEkf;

namespace {

constexpr double kG = 9.81;

estimation::ImuSample hoverImu(double t, double pitch = 0.0) {
  estimation::ImuSample s;
  s.stamp_s = t;
  s.attitude_rad = Eigen::Vector3d(0.0, pitch, 0.3);  // a yaw the cycle must not use by default
  // Level and at rest: the specific force is -g along body z (tilted by pitch).
  s.specific_force_mps2 = Eigen::Vector3d(kG * std::sin(pitch), 0, -kG * std::cos(pitch));
  return s;
}

estimation::HorizontalEkfParams trackerNoise() {
  estimation::HorizontalEkfParams p;
  p.line_alpha_sigma_rad = 0.002;
  p.line_beta_sigma_px = 0.2;
  return p;
}

// Frames use the newest IMU sample received, whatever its stamp.
estimation::HorizontalCycleParams noImuDelay() {
  estimation::HorizontalCycleParams c;
  c.imu_delay_s = 0.0;
  return c;
}

// Starts h from the lines seen at x = -1.2 m, y = 0 at t = 0, the IMU sample of t = 0 first;
// the frame's outcome.
auto startAtZero(HorizontalEstimator* h) {
  h->addImu(hoverImu(0.0));
  return h->addFrame(linesAt(0.0, -1.2, 0.0), true).outcome;
}

}  // namespace

TEST(HorizontalEstimator, WaitsForImuThenForLinesThenStartsFromThem) {
  HorizontalEstimator h(trackerNoise());
  // A frame stamped before any IMU sample: nothing to predict with; counted, not started.
  EXPECT_EQ(h.addFrame(linesAt(0.00, -1.2, 0.1), true).outcome, Frame::kNoImu);
  EXPECT_EQ(h.counters().frames_without_imu, 1u);
  h.addImu(hoverImu(0.01));
  // The tracker has not found the pole: still waiting, nothing published.
  const auto waiting = h.addFrame(linesAt(0.03, -1.2, 0.1), false);
  EXPECT_EQ(waiting.outcome, Frame::kWaitingForLines);
  EXPECT_FALSE(waiting.publish());
  const auto start = h.addFrame(linesAt(0.04, -1.2, 0.1), true);
  EXPECT_EQ(start.outcome, Frame::kInitialized);
  EXPECT_TRUE(start.publish());
  EXPECT_TRUE(start.linesFused());
  EXPECT_NEAR(h.filter().state()[0], -1.2, 1e-3);
  EXPECT_NEAR(h.filter().state()[1], 0.1, 1e-3);
  EXPECT_EQ(h.counters().initialisations, 1u);
}

TEST(HorizontalEstimator, YawIsZeroUnlessAsked) {
  HorizontalEstimator h;
  // Before any sample: a zero sample, not a read of an empty buffer.
  EXPECT_EQ(h.latestImu().attitude_rad, Eigen::Vector3d::Zero());
  h.addImu(hoverImu(0.0));
  EXPECT_EQ(h.latestImu().attitude_rad.z(), 0.0);
  estimation::HorizontalCycleParams c;
  c.use_imu_yaw = true;
  HorizontalEstimator with_yaw(estimation::HorizontalEkfParams(), c);
  with_yaw.addImu(hoverImu(0.0));
  EXPECT_DOUBLE_EQ(with_yaw.latestImu().attitude_rad.z(), 0.3);
}

TEST(HorizontalEstimator, RestartsAfterVisionLostLongerThanTheLimit) {
  estimation::HorizontalCycleParams c = noImuDelay();
  c.reinit_after_lost_s = 1.0;
  HorizontalEstimator h(trackerNoise(), c);
  ASSERT_EQ(startAtZero(&h), Frame::kInitialized);
  double t = 0.0;
  // Blind at 100 Hz: IMU-only steps until 1.0 s after the last lines, then a restart.
  int restarts_at = -1;
  for (int k = 1; k <= 120; ++k) {
    t = 0.01 * k;
    h.addImu(hoverImu(t));
    const auto r = h.addFrame(linesAt(t, -1.2, 0.0), false);
    if (r.restarted_after_lost) {
      restarts_at = k;
      EXPECT_NEAR(r.lost_for_s, 1.01, 1e-9);
      EXPECT_EQ(r.outcome, Frame::kWaitingForLines);
      break;
    }
    EXPECT_EQ(r.outcome, Frame::kStepped) << "k " << k;
    EXPECT_FALSE(r.linesFused());
  }
  EXPECT_EQ(restarts_at, 101);  // the first frame more than 1.0 s after the lines
  EXPECT_FALSE(h.filter().initialized());
  EXPECT_EQ(h.counters().restarts_after_lost, 1u);
  // The next lines start it again, where they say the vehicle is.
  h.addImu(hoverImu(t + 0.01));
  EXPECT_EQ(h.addFrame(linesAt(t + 0.01, -1.4, 0.2), true).outcome, Frame::kInitialized);
  EXPECT_NEAR(h.filter().state()[0], -1.4, 1e-3);
}

TEST(HorizontalEstimator, AGapTooLongToPredictOverRestartsFromTheNextLines) {
  HorizontalEstimator h(trackerNoise(), noImuDelay());
  ASSERT_EQ(startAtZero(&h), Frame::kInitialized);
  // 0.8 s without a frame (max_predict_dt_s 0.5): not integrated over.
  h.addImu(hoverImu(0.8));
  const auto r = h.addFrame(linesAt(0.8, -1.2, 0.0), true);
  EXPECT_EQ(r.outcome, Frame::kGapRestart);
  EXPECT_FALSE(r.publish());
  EXPECT_EQ(h.counters().restarts_after_gap, 1u);
  EXPECT_EQ(h.addFrame(linesAt(0.81, -1.2, 0.0), true).outcome, Frame::kInitialized);
}

TEST(HorizontalEstimator, ALateFrameIsFusedWhereItBelongsAndOneOlderThanTheHorizonIsRefused) {
  HorizontalEstimator h(trackerNoise(), noImuDelay());
  ASSERT_DOUBLE_EQ(h.cycleParams().horizon_s, 0.04);
  startAtZero(&h);
  h.addImu(hoverImu(0.02));
  ASSERT_EQ(h.addFrame(linesAt(0.02, -1.2, 0.0), true).outcome, Frame::kStepped);
  const auto x = h.filter().state();
  // Stamped before the frame of 0.02 but arriving after it (reordered transport), within the
  // horizon: fused at 0.01, and the output brought again to 0.02 (published already).
  const auto late = h.addFrame(linesAt(0.01, -1.21, 0.0), true);
  EXPECT_EQ(late.outcome, Frame::kStepped);
  EXPECT_TRUE(late.late);
  EXPECT_FALSE(late.publish());
  EXPECT_TRUE(late.linesFused());
  EXPECT_DOUBLE_EQ(h.filter().time(), 0.02);
  EXPECT_GT((h.filter().state() - x).norm(), 1e-6);  // the lines of 0.01 moved it
  EXPECT_EQ(h.counters().frames_too_late, 0u);
  // The delayed core fuses the three in stamp order.
  for (int k = 3; k <= 10; ++k) {
    h.addImu(hoverImu(0.01 * k));
    h.addFrame(linesAt(0.01 * k, -1.2, 0.0), true);
  }
  const auto delayed = h.takeDelayed();
  ASSERT_GE(delayed.size(), 3u);
  EXPECT_DOUBLE_EQ(delayed[0].stamp_s, 0.00);
  EXPECT_DOUBLE_EQ(delayed[1].stamp_s, 0.01);
  EXPECT_DOUBLE_EQ(delayed[2].stamp_s, 0.02);
  // The delayed core is at 0.06 (0.10 - horizon): a frame of 0.03 is older than what it
  // fused; refused, counted, state unchanged.
  ASSERT_DOUBLE_EQ(h.delayedFilter().time(), 0.06);
  const auto x10 = h.filter().state();
  const auto r = h.addFrame(linesAt(0.03, -1.3, 0.0), true);
  EXPECT_EQ(r.outcome, Frame::kRefused);
  EXPECT_FALSE(r.publish());
  EXPECT_EQ(h.filter().state(), x10);
  EXPECT_EQ(h.counters().frames_too_late, 1u);
  // A non-finite stamp: refused as well, never a NaN in the state.
  EXPECT_EQ(h.addFrame(linesAt(std::nan(""), -1.3, 0.0), true).outcome, Frame::kRefused);
  EXPECT_TRUE(h.filter().state().allFinite());
  EXPECT_EQ(h.counters().non_finite_stamps, 1u);
}

TEST(HorizontalEstimator, NewParametersApplyAtTheNextFrame) {
  estimation::HorizontalCycleParams c = noImuDelay();
  HorizontalEstimator h(trackerNoise(), c);
  startAtZero(&h);
  h.addImu(hoverImu(0.01));
  EXPECT_EQ(h.addFrame(linesAt(0.01, -1.2, 0.0), true).cycle.attitude,
            estimation::Outcome::kAccepted);
  c.fuse_imu_attitude = false;
  h.setParams(trackerNoise(), c);
  h.addImu(hoverImu(0.02));
  // Not attempted any more: the outcome stays "not initialised" (no update made).
  EXPECT_EQ(h.addFrame(linesAt(0.02, -1.2, 0.0), true).cycle.attitude,
            estimation::Outcome::kNotInitialized);
}

TEST(HorizontalEstimator, AFrameUsesTheNewestSampleStampedImuDelayBeforeIt) {
  estimation::HorizontalCycleParams c;
  c.imu_delay_s = 0.02;
  HorizontalEstimator h(trackerNoise(), c);
  h.addImu(hoverImu(0.000));
  h.addImu(hoverImu(0.016));
  h.addImu(hoverImu(0.033));  // younger than 0.02 s at the frame of 0.050
  h.addFrame(linesAt(0.050, -1.2, 0.0), true);
  EXPECT_DOUBLE_EQ(h.frameImu().stamp_s, 0.016);
  EXPECT_EQ(h.counters().frames_with_recent_imu, 0u);
  // With no sample old enough, the oldest kept one is used, and that is counted.
  HorizontalEstimator young(trackerNoise(), c);
  young.addImu(hoverImu(0.045));
  young.addImu(hoverImu(0.049));
  young.addFrame(linesAt(0.050, -1.2, 0.0), true);
  EXPECT_DOUBLE_EQ(young.frameImu().stamp_s, 0.045);
  EXPECT_EQ(young.counters().frames_with_recent_imu, 1u);
  // imu_delay_s 0: the newest sample received, whatever its stamp.
  c.imu_delay_s = 0.0;
  HorizontalEstimator newest(trackerNoise(), c);
  newest.addImu(hoverImu(0.016));
  newest.addImu(hoverImu(0.049));
  newest.addFrame(linesAt(0.050, -1.2, 0.0), true);
  EXPECT_DOUBLE_EQ(newest.frameImu().stamp_s, 0.049);
}

namespace {
// A 61 Hz IMU stream of a slowly pitching hover, handed to one estimator in stamp order.
struct ImuStream {
  const std::vector<double>& stamps;
  std::size_t next = 0;
  // Adds every sample not yet added that is stamped at or before until_s.
  void feedUntil(HorizontalEstimator* e, double until_s) {
    for (; next < stamps.size() && stamps[next] <= until_s; ++next) {
      e->addImu(hoverImu(stamps[next], 0.01 * std::sin(stamps[next])));
    }
  }
};
}  // namespace

// The property that makes a replay reproduce the flight: a sample stamped within imu_delay_s of
// a frame may reach the filter before or after that frame's lines, and the estimates are the
// same to the last bit either way.
TEST(HorizontalEstimator, EstimatesDoNotDependOnWhetherTheImuOrTheLinesArrivedFirst) {
  estimation::HorizontalCycleParams c;
  c.imu_delay_s = 0.02;
  HorizontalEstimator early(trackerNoise(), c), late(trackerNoise(), c);
  std::vector<double> imu_stamps, frame_stamps;
  for (int k = 0; k < 100; ++k) imu_stamps.push_back(0.0164 * k);  // 61 Hz
  for (int k = 3; k < 160; ++k) frame_stamps.push_back(0.01 * k);  // 100 Hz
  ImuStream early_imu{imu_stamps}, late_imu{imu_stamps};
  int compared = 0;
  for (double tf : frame_stamps) {
    // "early": every sample stamped before the frame has arrived. "late": samples stamped in
    // the last 15 ms before the frame arrive after its lines (a D frame's wire time).
    early_imu.feedUntil(&early, tf);
    late_imu.feedUntil(&late, tf - 0.015);
    const double x = -1.2 + 0.05 * std::sin(tf);
    const auto a = early.addFrame(linesAt(tf, x, 0.0), true);
    const auto b = late.addFrame(linesAt(tf, x, 0.0), true);
    ASSERT_EQ(a.outcome, b.outcome) << "frame " << tf;
    ASSERT_EQ(early.frameImu().stamp_s, late.frameImu().stamp_s) << "frame " << tf;
    ASSERT_EQ(early.filter().state(), late.filter().state()) << "frame " << tf;
    ++compared;
  }
  EXPECT_EQ(compared, 157);
  // With imu_delay_s 0 the same two arrival orders give different estimates: the test can fail.
  c.imu_delay_s = 0.0;
  HorizontalEstimator e0(trackerNoise(), c), l0(trackerNoise(), c);
  ImuStream e0_imu{imu_stamps}, l0_imu{imu_stamps};
  bool differed = false;
  for (double tf : frame_stamps) {
    e0_imu.feedUntil(&e0, tf);
    l0_imu.feedUntil(&l0, tf - 0.015);
    e0.addFrame(linesAt(tf, -1.2, 0.0), true);
    l0.addFrame(linesAt(tf, -1.2, 0.0), true);
    differed |= !(e0.filter().state() == l0.filter().state());
  }
  EXPECT_TRUE(differed);
}

TEST(AltitudeEstimator, AnEchoBeforeAnyImuIsRefusedAndTheFirstGoodOneStarts) {
  AltitudeEstimator a;
  // No attitude yet to correct the tilt with: counted, not used.
  EXPECT_TRUE(a.addSonar(0.0, 0.6).empty());
  EXPECT_EQ(a.counters().echoes_without_imu, 1u);
  EXPECT_FALSE(a.filter().initialized());
  // IMU samples alone do not start it.
  EXPECT_TRUE(a.addImu(hoverImu(0.01)).empty());
  const auto u = a.addSonar(0.01, 0.6);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_TRUE(u[0].initialized);
  EXPECT_NEAR(u[0].x[0], -0.6, 1e-9);  // z down: height 0.6 m
  EXPECT_EQ(a.counters().initialisations, 1u);
}

// The bridge publishes a FlightCtrl frame's IMU sample and its echo on two topics with one
// stamp: whichever arrives first, the filter predicts first and corrects second.
TEST(AltitudeEstimator, TheEchoOfAnImuSamplesInstantGivesTheSameStateInEitherArrivalOrder) {
  AltitudeEstimator imu_first, echo_first;
  for (AltitudeEstimator* a : {&imu_first, &echo_first}) {
    a->addImu(hoverImu(0.0));
    a->addSonar(0.0, 0.60);
  }
  std::size_t updates_a = 0, updates_b = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.0164 * k;
    // Climbing and sinking: height 0.6 + 0.01 sin(3t), so the vertical acceleration (z down)
    // is 0.09 sin(3t) and the specific force along body z -g plus that.
    estimation::ImuSample s = hoverImu(t);
    s.specific_force_mps2.z() += 0.09 * std::sin(3.0 * t);
    const double range = 0.60 + 0.01 * std::sin(3.0 * t);
    updates_a += imu_first.addImu(s).size();
    if (k % 3 == 0) updates_a += imu_first.addSonar(t, range).size();
    if (k % 3 == 0) updates_b += echo_first.addSonar(t, range).size();  // held for its sample
    updates_b += echo_first.addImu(s).size();
    ASSERT_EQ(imu_first.filter().state(), echo_first.filter().state()) << "k " << k;
    ASSERT_EQ(imu_first.filter().covariance(), echo_first.filter().covariance()) << "k " << k;
  }
  EXPECT_EQ(updates_a, updates_b);
  EXPECT_EQ(updates_a, 200u + 66u);  // every prediction and every echo
  EXPECT_EQ(echo_first.counters().echoes_held, 66u);
  EXPECT_EQ(imu_first.counters().echoes_held, 0u);
}

// Why the order is enforced: the bare KF fed the two orders ends in different states.
TEST(AltitudeEstimator, TheBareFilterDependsOnTheArrivalOrder) {
  estimation::AltitudeKf imu_first, echo_first;
  for (estimation::AltitudeKf* kf : {&imu_first, &echo_first}) {
    kf->initializeFromSonar(0.0, 0.6, 0.0, 0.0);
    kf->predict(0.0, hoverImu(0.0), 0.0, 0.0);
  }
  estimation::ImuSample s = hoverImu(0.0164);
  s.specific_force_mps2.z() += 0.5;
  imu_first.predict(s.stamp_s, s, 0.0, 0.0);
  imu_first.updateSonar(s.stamp_s, 0.6, 0.0, 0.0);
  echo_first.updateSonar(s.stamp_s, 0.6, 0.0, 0.0);
  echo_first.predict(s.stamp_s, s, 0.0, 0.0);
  EXPECT_GT(std::abs(imu_first.state()[1] - echo_first.state()[1]), 1e-4);
}

TEST(AltitudeEstimator, EchoesHeldForAnImuThatStoppedAreBoundedAndCounted) {
  AltitudeEstimator a;
  a.addImu(hoverImu(0.0));
  a.addSonar(0.0, 0.6);
  // The IMU stops; echoes keep coming, newer than its last sample.
  for (int k = 1; k <= 20; ++k) EXPECT_TRUE(a.addSonar(0.05 * k, 0.6).empty());
  EXPECT_EQ(a.counters().echoes_held, 20u);
  // Bounded by the horizon: each echo that waited a whole horizon (0.04 s) with no sample of
  // its time is dropped; only the newest (1.0 s) still waits.
  EXPECT_EQ(a.counters().echoes_dropped, 19u);
  EXPECT_EQ(a.pending(), 1u);
}

TEST(AltitudeEstimator, AGapTooLongToPredictOverRestartsAtTheNextEcho) {
  AltitudeEstimator a;
  a.addImu(hoverImu(0.0));
  a.addSonar(0.0, 0.6);
  ASSERT_TRUE(a.filter().initialized());
  // 1 s without IMU (max_predict_dt_s 0.5): not integrated over.
  EXPECT_TRUE(a.addImu(hoverImu(1.0)).empty());
  EXPECT_FALSE(a.filter().initialized());
  EXPECT_EQ(a.counters().restarts_after_gap, 1u);
  const auto u = a.addSonar(1.0, 0.8);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_TRUE(u[0].initialized);
  EXPECT_NEAR(-a.filter().state()[0], 0.8, 1e-9);
}

TEST(AltitudeEstimator, NonFiniteInputsNeverReachTheState) {
  AltitudeEstimator a;
  a.addImu(hoverImu(0.0));
  a.addSonar(0.0, 0.6);
  estimation::ImuSample bad = hoverImu(0.02);
  bad.specific_force_mps2.z() = std::nan("");
  a.addImu(bad);  // refused by the KF's gate or as non-finite
  a.addSonar(0.02, std::nan(""));
  EXPECT_TRUE(a.filter().state().allFinite());
  EXPECT_TRUE(a.filter().covariance().allFinite());
  EXPECT_GE(a.filter().sonarCounters().count(estimation::Outcome::kNonFinite), 1u);
}

namespace {
struct Arrival {
  double at_s;  // arrival time
  bool frame;
  double stamp_s;
};
// Inputs of 1.6 s of a swaying hover (61 Hz IMU, 100 Hz frames, 16 Hz echoes), each arriving
// after its own transport delay: the IMU 16-24 ms, frames 0.5-9 ms (so consecutive frames
// swap), a sonar echo with its IMU sample's stamp and delay plus up to 3 ms.
std::vector<Arrival> arrivals(unsigned seed, bool with_sonar) {
  std::vector<Arrival> a;
  unsigned r = seed;
  auto uniform = [&r]() {
    r = r * 1103515245u + 12345u;
    return ((r >> 8) & 0xffff) / 65535.0;
  };
  for (int k = 0; k < 100; ++k) {
    const double t = 0.0164 * k, d = 0.016 + 0.008 * uniform();
    a.push_back({t + d, false, t});
    if (with_sonar && k % 4 == 0) a.push_back({t + d + 0.003 * (uniform() - 0.5), true, t});
  }
  if (!with_sonar) {
    for (int k = 3; k < 160; ++k)
      a.push_back({0.01 * k + 0.0005 + 0.0085 * uniform(), true, 0.01 * k});
  }
  std::stable_sort(a.begin(), a.end(),
                   [](const Arrival& x, const Arrival& y) { return x.at_s < y.at_s; });
  return a;
}
}  // namespace

// What makes a replay reproduce the flight: the delayed core's states depend on the stamps
// alone. Two very different arrival orders of the same inputs, every one within the horizon,
// give the same delayed states to the last bit; the outputs (which serve the controller with
// what has arrived) differ, so the comparison can fail.
TEST(HorizontalEstimator, TheDelayedCoreDoesNotDependOnTheArrivalOrder) {
  std::vector<std::deque<HorizontalEstimator::DelayedFrame>> delayed;
  std::vector<std::vector<HorizontalEkf::State>> outputs;
  for (unsigned seed : {1u, 2u}) {
    HorizontalEstimator h(trackerNoise(), noImuDelay());
    std::deque<HorizontalEstimator::DelayedFrame> d;
    std::vector<HorizontalEkf::State> out;
    for (const Arrival& a : arrivals(seed, false)) {
      const double x = -1.2 + 0.05 * std::sin(a.stamp_s), y = 0.03 * std::sin(2.0 * a.stamp_s);
      if (a.frame) {
        if (h.addFrame(linesAt(a.stamp_s, x, y), true).publish()) out.push_back(h.filter().state());
      } else {
        h.addImu(hoverImu(a.stamp_s, 0.01 * std::sin(a.stamp_s)));
      }
      for (const auto& f : h.takeDelayed()) d.push_back(f);
    }
    h.flush();
    for (const auto& f : h.takeDelayed()) d.push_back(f);
    EXPECT_EQ(h.counters().frames_too_late + h.counters().imu_too_late, 0u);
    delayed.push_back(d);
    outputs.push_back(out);
  }
  ASSERT_EQ(delayed[0].size(), 157u);
  ASSERT_EQ(delayed[1].size(), delayed[0].size());
  for (std::size_t i = 0; i < delayed[0].size(); ++i) {
    ASSERT_EQ(delayed[0][i].stamp_s, delayed[1][i].stamp_s) << i;
    ASSERT_EQ(delayed[0][i].x, delayed[1][i].x) << "frame " << i;
    ASSERT_EQ(delayed[0][i].P, delayed[1][i].P) << "frame " << i;
  }
  bool outputs_differ = outputs[0].size() != outputs[1].size();
  for (std::size_t i = 0; !outputs_differ && i < outputs[0].size(); ++i) {
    outputs_differ = !(outputs[0][i] == outputs[1][i]);
  }
  EXPECT_TRUE(outputs_differ);
}

TEST(AltitudeEstimator, TheDelayedCoreDoesNotDependOnTheArrivalOrder) {
  std::vector<std::deque<AltitudeEstimator::Update>> delayed;
  for (unsigned seed : {1u, 2u}) {
    AltitudeEstimator alt;
    std::deque<AltitudeEstimator::Update> d;
    for (const Arrival& a : arrivals(seed, true)) {
      if (a.frame) {
        alt.addSonar(a.stamp_s, 0.60 + 0.01 * std::sin(3.0 * a.stamp_s));
      } else {
        estimation::ImuSample s = hoverImu(a.stamp_s);
        s.specific_force_mps2.z() += 0.09 * std::sin(3.0 * a.stamp_s);
        alt.addImu(s);
      }
      for (const auto& u : alt.takeDelayed()) d.push_back(u);
    }
    alt.flush();
    for (const auto& u : alt.takeDelayed()) d.push_back(u);
    EXPECT_EQ(alt.counters().too_late, 0u);
    delayed.push_back(d);
  }
  // Every prediction after the first echo (k 1..99) and every echo (k = 0, 4, ..., 96).
  ASSERT_EQ(delayed[0].size(), 99u + 25u);
  ASSERT_EQ(delayed[1].size(), delayed[0].size());
  for (std::size_t i = 0; i < delayed[0].size(); ++i) {
    ASSERT_EQ(delayed[0][i].stamp_s, delayed[1][i].stamp_s) << i;
    ASSERT_EQ(delayed[0][i].x, delayed[1][i].x) << i;
    ASSERT_EQ(delayed[0][i].P, delayed[1][i].P) << i;
  }
}

TEST(StampOrderedHorizon, AClockStepBackRestartsItInsteadOfRefusingEveryInput) {
  using H = estimation::StampOrderedHorizon<int>;
  auto run = [](double max_step_s, std::vector<double>* released) {
    H h(0.04, max_step_s);
    auto take = [&](const H::Entry& e) { released->push_back(e.stamp_s); };
    for (int k = 0; k <= 50; ++k) {
      h.push(100.0 + 0.01 * k, k % 2, k);
      h.release(take);
    }
    // The clock steps back 10 s and stays there.
    int refused = 0;
    for (int k = 0; k <= 20; ++k) {
      if (h.push(90.0 + 0.01 * k, k % 2, k) == H::Admission::kTooLate) ++refused;
      h.release(take);
    }
    return std::make_pair(refused, h.clockSteps());
  };
  std::vector<double> released;
  const auto with = run(H::kDefaultMaxClockStepS, &released);
  // The first inputs of the new time line are refused until the step is confirmed, then every
  // one is taken again, in order.
  EXPECT_EQ(with.first, H::kClockStepConfirmations - 1);
  EXPECT_EQ(with.second, 1u);
  ASSERT_GE(released.size(), 2u);
  EXPECT_NEAR(released.back(), 90.16, 1e-9);  // 90.20 - the horizon
  EXPECT_NEAR(released[released.size() - 15], 90.02, 1e-9);
  // Without the detection every input after the step is refused (what the horizon did).
  released.clear();
  const auto without = run(0.0, &released);
  EXPECT_EQ(without.first, 21);
  EXPECT_EQ(without.second, 0u);
}

TEST(StampOrderedHorizon, OneStragglerIsTooLateNotAClockStep) {
  estimation::StampOrderedHorizon<int> h(0.04);
  auto drop = [](const auto&) {};
  for (int k = 0; k <= 300; ++k) {
    h.push(0.01 * k, 0, k);
    h.release(drop);
  }
  // A frame from a stalled transport, 1.5 s late, between on-time inputs.
  EXPECT_EQ(h.push(1.5, 1, 0), estimation::StampOrderedHorizon<int>::Admission::kTooLate);
  EXPECT_EQ(h.push(3.01, 0, 0), estimation::StampOrderedHorizon<int>::Admission::kPending);
  EXPECT_EQ(h.push(1.51, 1, 0), estimation::StampOrderedHorizon<int>::Admission::kTooLate);
  EXPECT_EQ(h.clockSteps(), 0u);
  EXPECT_EQ(h.tooLate(), 2u);
}

TEST(StampOrderedHorizon, AStampFarAheadIsDroppedOnceTheClockIsSeenWhereItWas) {
  using H = estimation::StampOrderedHorizon<int>;
  H h(0.04);
  std::vector<double> released;
  auto take = [&](const H::Entry& e) { released.push_back(e.stamp_s); };
  for (int k = 0; k <= 20; ++k) {
    h.push(0.01 * k, 0, k);
    h.release(take);
  }
  h.push(10.0, 1, 0);  // one stamp from a clock 10 s ahead
  h.release(take);
  for (int k = 21; k <= 30; ++k) {
    EXPECT_EQ(h.push(0.01 * k, 0, k), H::Admission::kPending) << k;
    h.release(take);
  }
  EXPECT_EQ(h.clockSteps(), 1u);
  EXPECT_EQ(h.droppedAtClockSteps(), 1u);
  EXPECT_NEAR(h.newest(), 0.30, 1e-9);
  // The horizon orders again: a frame 20 ms late is taken, not refused.
  EXPECT_EQ(h.push(0.285, 1, 0), H::Admission::kPending);
  h.releaseAll(take);
  EXPECT_TRUE(std::is_sorted(released.begin() + 21, released.end()));
  EXPECT_EQ(std::count(released.begin(), released.end(), 10.0), 0);
}

TEST(HorizontalEstimator, AClockStepBackRestartsFromTheNextLines) {
  HorizontalEstimator h(trackerNoise(), noImuDelay());
  ASSERT_EQ(startAtZero(&h), Frame::kInitialized);
  for (int k = 1; k <= 200; ++k) {
    h.addImu(hoverImu(0.01 * k));
    h.addFrame(linesAt(0.01 * k, -1.2, 0.0), true);
  }
  ASSERT_NEAR(h.filter().time(), 2.0, 1e-9);
  // The wall clock steps back 1.5 s (NTP): stamps from 0.5 s again.
  int published = 0, initialized = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.5 + 0.01 * k;
    h.addImu(hoverImu(t));
    const auto r = h.addFrame(linesAt(t, -1.3, 0.0), true);
    published += r.publish() ? 1 : 0;
    initialized += r.outcome == Frame::kInitialized ? 1 : 0;
  }
  EXPECT_EQ(h.counters().clock_steps, 1u);
  EXPECT_EQ(initialized, 1);  // started again from the lines of the new time line
  EXPECT_GE(published, 95);
  EXPECT_LE(h.counters().frames_too_late + h.counters().imu_too_late, 2u);
  EXPECT_NEAR(h.filter().time(), 1.49, 1e-9);
  EXPECT_NEAR(h.filter().state()[0], -1.3, 0.01);
}

TEST(AltitudeEstimator, AClockStepBackRestartsAtTheNextEcho) {
  AltitudeEstimator a;
  for (int k = 0; k <= 200; ++k) {
    a.addImu(hoverImu(0.01 * k));
    if (k % 5 == 0) a.addSonar(0.01 * k, 0.6);
  }
  ASSERT_TRUE(a.filter().initialized());
  // Stamps from 0.5 s again: 1.5 s back.
  std::size_t updates = 0;
  bool restarted = false;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.5 + 0.01 * k;
    updates += a.addImu(hoverImu(t)).size();
    if (k % 5 == 0) {
      const auto u = a.addSonar(t, 0.8);
      updates += u.size();
      for (const auto& x : u) restarted |= x.initialized;
    }
  }
  EXPECT_EQ(a.counters().clock_steps, 1u);
  EXPECT_TRUE(restarted);
  EXPECT_GE(updates, 90u);  // IMU predictions and echoes on the new time line
  EXPECT_LE(a.counters().too_late, 2u);
  EXPECT_NEAR(-a.filter().state()[0], 0.8, 0.02);
  EXPECT_NEAR(a.filter().time(), 1.49, 1e-9);
}
