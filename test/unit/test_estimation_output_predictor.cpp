// The output predictors of HorizontalEstimator and AltitudeEstimator carry their state from
// input to input instead of copying the delayed core and re-running every waiting input each
// time. Both ways must give the same outputs to the last bit: the same inputs in the same order
// from the same state. These tests run one estimator each way over the same flight, with
// inputs out of order, too late, not finite, lost vision, a gap, a clock step, new parameters
// and a join, and compare every output with == (no tolerance: any difference is a broken rule).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "pole_quad/estimation/altitude_estimator.h"
#include "pole_quad/estimation/horizontal_estimator.h"
#include "test_estimation_inputs.h"

using namespace pole_quad;
using estimation::AltitudeEstimator;
using estimation::HorizontalEstimator;
using estimation_test::linesAt;

namespace {

constexpr double kG = 9.81;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A small deterministic generator (the same flight on every platform).
struct Lcg {
  unsigned r;
  double uniform() {
    r = r * 1103515245u + 12345u;
    return ((r >> 8) & 0xffff) / 65535.0;
  }
};

enum class Kind { kImu, kFrame, kSonar, kParams, kJoin };
struct Event {
  double at_s;  // arrival time: events are handed over in this order
  Kind kind;
  double stamp_s;
  double true_t;  // the flight's time (the stamp before a clock step)
  bool have_lines = true;
};

// 9 s of a swaying hover: 61 Hz IMU arriving 0-24 ms late (so often after the frames it
// precedes), 100 Hz frames 0.5-9 ms late (neighbours swap), 16 Hz echoes. Into it: frames
// and samples later than the 40 ms horizon (refused), non-finite stamps, vision lost 1.3 s
// (longer than reinit_after_lost_s), 0.7 s without any input (longer than max_predict_dt_s),
// twice 0.2 s without frames (IMU samples arriving at once, then late, so that the delayed
// core passes the output and the samples it missed) and, with echoes, 0.2 s without IMU
// samples, new parameters, a join, and from 7.5 s a clock 3 s behind.
std::vector<Event> flight(unsigned seed, bool sonar) {
  Lcg g{seed};
  std::vector<Event> ev;
  auto stampOf = [](double t) { return t < 7.5 ? t : t - 3.0; };
  auto inGap = [](double t) { return t > 5.0 && t < 5.7; };
  for (int k = 0; 0.0164 * k < 9.0; ++k) {
    const double t = 0.0164 * k;
    if (inGap(t)) continue;
    double d = 0.024 * g.uniform();
    if (k % 97 == 50) d = 0.07;       // too late
    if (t > 6.1 && t < 6.5) d = 0.0;  // at once: the frames around the gap carry the output on
    if (!(sonar && t > 6.6 && t < 6.8)) ev.push_back({t + d, Kind::kImu, stampOf(t), t});
    if (k == 200) ev.push_back({t + d, Kind::kImu, kNaN, t});
    if (sonar && k % 4 == 0) {
      const double ds = d + 0.003 * (g.uniform() - 0.5);
      ev.push_back({t + ds, Kind::kSonar, stampOf(t), t});
      if (k % 68 == 8) ev.push_back({t + 0.08, Kind::kSonar, stampOf(t), t});  // too late
    }
  }
  if (!sonar) {
    for (int k = 3; 0.01 * k < 9.0; ++k) {
      const double t = 0.01 * k;
      if (inGap(t) || (t > 6.2 && t < 6.4) || (t > 6.6 && t < 6.75)) continue;
      double d = 0.0005 + 0.0085 * g.uniform();
      if (k % 131 == 70) d = 0.06;  // too late
      if (k % 53 == 20) d = 0.025;  // late, within the horizon
      Event e{t + d, Kind::kFrame, stampOf(t), t};
      e.have_lines = !(t > 2.0 && t < 3.3) && k % 37 != 5;
      ev.push_back(e);
      if (k == 400) ev.push_back({t + d, Kind::kFrame, kNaN, t});
    }
  }
  ev.push_back({1.2345, Kind::kParams, 0.0, 1.2345});
  ev.push_back({4.0005, Kind::kJoin, 4.03, 4.03});
  std::stable_sort(ev.begin(), ev.end(),
                   [](const Event& a, const Event& b) { return a.at_s < b.at_s; });
  return ev;
}

estimation::ImuSample imuAt(double stamp_s, double t) {
  estimation::ImuSample s;
  s.stamp_s = stamp_s;
  const double pitch = 0.02 * std::sin(1.3 * t), roll = 0.015 * std::sin(0.9 * t);
  s.attitude_rad = Eigen::Vector3d(roll, pitch, 0.3);
  s.specific_force_mps2 = Eigen::Vector3d(kG * std::sin(pitch) + 0.05 * std::sin(2.1 * t),
                                          -kG * std::sin(roll), -kG + 0.09 * std::sin(3.0 * t));
  return s;
}

estimation::HorizontalEkfParams trackerNoise(double scale = 1.0) {
  estimation::HorizontalEkfParams p;
  p.line_alpha_sigma_rad = 0.002 * scale;
  p.line_beta_sigma_px = 0.2 * scale;
  return p;
}

void expectSameFrameResult(const HorizontalEstimator::FrameResult& a,
                           const HorizontalEstimator::FrameResult& b, std::size_t i) {
  EXPECT_EQ(a.outcome, b.outcome) << i;
  EXPECT_EQ(a.late, b.late) << i;
  EXPECT_EQ(a.restarted_after_lost, b.restarted_after_lost) << i;
  EXPECT_EQ(a.lost_for_s, b.lost_for_s) << i;
  EXPECT_EQ(a.cycle.predict, b.cycle.predict) << i;
  EXPECT_EQ(a.cycle.lines, b.cycle.lines) << i;
  EXPECT_EQ(a.cycle.attitude, b.cycle.attitude) << i;
  EXPECT_EQ(a.cycle.imu, b.cycle.imu) << i;
  EXPECT_EQ(a.cycle.reinitialized, b.cycle.reinitialized) << i;
  EXPECT_EQ(a.cycle.attitude_reanchored, b.cycle.attitude_reanchored) << i;
  EXPECT_EQ(a.cycle.attitude_already_fused, b.cycle.attitude_already_fused) << i;
}

// Everything the output predictor shows after an input.
::testing::AssertionResult sameOutput(const HorizontalEstimator& a, const HorizontalEstimator& b) {
  const estimation::HorizontalEkf &f = a.filter(), &h = b.filter();
  if (f.initialized() != h.initialized()) return ::testing::AssertionFailure() << "initialized";
  if (!(f.state() == h.state())) return ::testing::AssertionFailure() << "state";
  if (!(f.covariance() == h.covariance())) return ::testing::AssertionFailure() << "covariance";
  if (f.time() != h.time()) return ::testing::AssertionFailure() << "time";
  if (f.lineCounters().count(estimation::Outcome::kAccepted) !=
          h.lineCounters().count(estimation::Outcome::kAccepted) ||
      f.lineCounters().rejected() != h.lineCounters().rejected())
    return ::testing::AssertionFailure() << "line counters";
  if (a.frameImu().stamp_s != b.frameImu().stamp_s)
    return ::testing::AssertionFailure() << "frame IMU";
  const HorizontalEstimator::Counters &c = a.counters(), &d = b.counters();
  const std::uint64_t x[] = {
      c.frames,          c.frames_without_imu, c.imu_samples,         c.frames_with_recent_imu,
      c.initialisations, c.init_failures,      c.restarts_after_lost, c.restarts_after_gap,
      c.published,       c.frames_too_late,    c.imu_too_late,        c.non_finite_stamps,
      c.clock_steps};
  const std::uint64_t y[] = {
      d.frames,          d.frames_without_imu, d.imu_samples,         d.frames_with_recent_imu,
      d.initialisations, d.init_failures,      d.restarts_after_lost, d.restarts_after_gap,
      d.published,       d.frames_too_late,    d.imu_too_late,        d.non_finite_stamps,
      d.clock_steps};
  for (std::size_t k = 0; k < sizeof(x) / sizeof(x[0]); ++k) {
    if (x[k] != y[k]) return ::testing::AssertionFailure() << "counter " << k;
  }
  return ::testing::AssertionSuccess();
}

struct HorizontalRun {
  HorizontalEstimator::Counters counters;
  std::uint64_t frames = 0, copies = 0, resumes = 0, carried = 0;
};

// Runs the flight through `carried` (the default output) and `rerun` (re-run at every frame);
// every output compared on the way.
HorizontalRun compareHorizontal(double imu_delay_s, unsigned seed) {
  estimation::HorizontalCycleParams c;
  c.imu_delay_s = imu_delay_s;
  HorizontalEstimator carried(trackerNoise(), c), rerun(trackerNoise(), c);
  rerun.setRerunOutputEveryFrame(true);
  HorizontalRun run;
  const std::vector<Event> ev = flight(seed, false);
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const Event& e = ev[i];
    const double x = -1.2 + 0.08 * std::sin(0.7 * e.true_t), y = 0.05 * std::sin(1.1 * e.true_t);
    switch (e.kind) {
      case Kind::kImu:
        carried.addImu(imuAt(e.stamp_s, e.true_t));
        rerun.addImu(imuAt(e.stamp_s, e.true_t));
        break;
      case Kind::kFrame: {
        estimation::LineMeasurement z = linesAt(e.true_t, x, y);
        z.stamp_s = e.stamp_s;
        expectSameFrameResult(carried.addFrame(z, e.have_lines), rerun.addFrame(z, e.have_lines),
                              i);
        ++run.frames;
        break;
      }
      case Kind::kParams:
        carried.setParams(trackerNoise(1.5), c);
        rerun.setParams(trackerNoise(1.5), c);
        break;
      case Kind::kJoin: {
        const estimation::HorizontalEkf& f = rerun.delayedFilter();
        carried.startFrom(e.stamp_s, f.state(), f.covariance());
        rerun.startFrom(e.stamp_s, f.state(), f.covariance());
        break;
      }
      case Kind::kSonar:
        break;
    }
    EXPECT_TRUE(sameOutput(carried, rerun)) << "event " << i << " at " << e.at_s;
    if (::testing::Test::HasFailure()) return run;
  }
  carried.flush();
  rerun.flush();
  EXPECT_TRUE(sameOutput(carried, rerun));
  const auto dc = carried.takeDelayed(), dr = rerun.takeDelayed();
  EXPECT_EQ(dc.size(), dr.size());
  for (std::size_t k = 0; k < std::min(dc.size(), dr.size()); ++k) {
    EXPECT_EQ(dc[k].x, dr[k].x) << k;
  }
  run.counters = carried.counters();
  run.copies = carried.outputCopies();
  run.resumes = carried.outputResumes();
  // Frames refused at the door (too late, the one NaN stamp) reach neither output.
  run.carried = run.frames - run.copies - run.resumes - run.counters.frames_too_late - 1;
  return run;
}

}  // namespace

TEST(HorizontalOutputPredictor, CarriedOnIsBitIdenticalToReRunEveryFrame) {
  for (unsigned seed : {1u, 7u}) {
    const HorizontalRun run = compareHorizontal(0.0, seed);
    ASSERT_FALSE(::testing::Test::HasFailure()) << "seed " << seed;
    // The flight reached every case it is meant to (counted by the estimator itself).
    const HorizontalEstimator::Counters& c = run.counters;
    EXPECT_GE(c.frames_too_late, 5u);
    EXPECT_GE(c.imu_too_late, 4u);
    EXPECT_EQ(c.non_finite_stamps, 2u);
    EXPECT_GE(c.restarts_after_lost, 1u);
    EXPECT_GE(c.restarts_after_gap, 1u);
    EXPECT_EQ(c.clock_steps, 1u);
    EXPECT_GE(c.initialisations, 3u);
    // And every path was taken: carried on, resumed after an earlier frame (the IMU arrives up
    // to 24 ms late, so about a third of the frames see one stamped before what the output ran)
    // and copied again.
    std::printf(
        "seed %u: %llu frames, output copied at %llu, resumed at %llu, carried on at %llu\n", seed,
        static_cast<unsigned long long>(run.frames), static_cast<unsigned long long>(run.copies),
        static_cast<unsigned long long>(run.resumes), static_cast<unsigned long long>(run.carried));
    EXPECT_GT(run.carried, run.frames / 3) << "seed " << seed;
    EXPECT_GT(run.resumes, run.frames / 10) << "seed " << seed;
    EXPECT_GE(run.copies, 5u) << "seed " << seed;  // the restarts, the join, the parameters
  }
}

TEST(HorizontalOutputPredictor, CarriedOnIsBitIdenticalWithImuDelay) {
  // imu_delay_s 20 ms leaves out the samples of the last 20 ms before each frame: the next frame
  // copies again whenever one was left out.
  const HorizontalRun run = compareHorizontal(0.02, 3u);
  ASSERT_FALSE(::testing::Test::HasFailure());
  std::printf(
      "imu_delay_s 0.02: %llu frames, output copied at %llu, resumed at %llu, carried on at %llu\n",
      static_cast<unsigned long long>(run.frames), static_cast<unsigned long long>(run.copies),
      static_cast<unsigned long long>(run.resumes), static_cast<unsigned long long>(run.carried));
  EXPECT_GT(run.resumes, run.frames / 2);
}

namespace {

::testing::AssertionResult sameUpdates(const std::deque<AltitudeEstimator::Update>& a,
                                       const std::deque<AltitudeEstimator::Update>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "number of updates";
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].stamp_s != b[k].stamp_s || a[k].initialized != b[k].initialized ||
        !(a[k].x == b[k].x) || !(a[k].P == b[k].P))
      return ::testing::AssertionFailure() << "update " << k;
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult sameOutput(const AltitudeEstimator& a, const AltitudeEstimator& b) {
  const estimation::AltitudeKf &f = a.filter(), &h = b.filter();
  if (f.initialized() != h.initialized()) return ::testing::AssertionFailure() << "initialized";
  if (!(f.state() == h.state()) || !(f.covariance() == h.covariance()) || f.time() != h.time())
    return ::testing::AssertionFailure() << "state";
  const AltitudeEstimator::Counters &c = a.counters(), &d = b.counters();
  if (c.echoes_without_imu != d.echoes_without_imu || c.initialisations != d.initialisations ||
      c.restarts_after_gap != d.restarts_after_gap || c.published != d.published ||
      c.echoes_dropped != d.echoes_dropped || c.too_late != d.too_late ||
      c.clock_steps != d.clock_steps)
    return ::testing::AssertionFailure() << "counters";
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(AltitudeOutputPredictor, CarriedOnIsBitIdenticalToReRunEveryInput) {
  for (unsigned seed : {1u, 5u}) {
    AltitudeEstimator carried, rerun;
    rerun.setRerunOutputEveryInput(true);
    estimation::AltitudeKfParams changed;
    changed.sonar_sigma_m = 0.02;
    std::uint64_t inputs = 0;
    const std::vector<Event> ev = flight(seed, true);
    for (std::size_t i = 0; i < ev.size(); ++i) {
      const Event& e = ev[i];
      const double range = 0.60 + 0.05 * std::sin(0.8 * e.true_t);
      switch (e.kind) {
        case Kind::kImu:
          ASSERT_TRUE(sameUpdates(carried.addImu(imuAt(e.stamp_s, e.true_t)),
                                  rerun.addImu(imuAt(e.stamp_s, e.true_t))))
              << "event " << i;
          ++inputs;
          break;
        case Kind::kSonar:
          ASSERT_TRUE(
              sameUpdates(carried.addSonar(e.stamp_s, range), rerun.addSonar(e.stamp_s, range)))
              << "event " << i;
          ++inputs;
          break;
        case Kind::kParams:
          carried.setParams(changed);
          rerun.setParams(changed);
          break;
        case Kind::kJoin: {
          const estimation::AltitudeKf& f = rerun.delayedFilter();
          carried.startFrom(e.stamp_s, f.state(), f.covariance());
          rerun.startFrom(e.stamp_s, f.state(), f.covariance());
          break;
        }
        case Kind::kFrame:
          break;
      }
      ASSERT_TRUE(sameOutput(carried, rerun)) << "event " << i << " at " << e.at_s;
    }
    carried.flush();
    rerun.flush();
    ASSERT_TRUE(sameUpdates(carried.takeDelayed(), rerun.takeDelayed()));
    const AltitudeEstimator::Counters& c = carried.counters();
    EXPECT_GE(c.too_late, 4u);
    EXPECT_GE(c.restarts_after_gap, 1u);
    EXPECT_EQ(c.clock_steps, 1u);
    std::printf("seed %u: %llu inputs, output copied at %llu\n", seed,
                static_cast<unsigned long long>(inputs),
                static_cast<unsigned long long>(carried.outputCopies()));
    EXPECT_GT(inputs - carried.outputCopies(), inputs / 3) << "seed " << seed;
    EXPECT_GT(carried.outputCopies(), inputs / 20) << "seed " << seed;
  }
}
