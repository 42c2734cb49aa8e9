// IMU plausibility gate (imu_gate.h) and what it buys the filters: a corrupted debug frame that
// slipped past the MikroKopter 12-bit sum CRC (a plausible-looking acceleration or angle spike)
// is refused and counted, and the EKF and the altitude KF stay on the truth; the horizontal EKF
// restarts from the lines when both edges stay gated (fault_serial_corrupt).
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/estimation/altitude_kf.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/estimation/imu_gate.h"
#include "pole_quad/geometry/pole_projection.h"
#include "test_estimation_inputs.h"

using namespace pole_quad;
using estimation::HorizontalEkf;
using estimation::ImuGate;
using estimation::ImuSample;
using estimation::Outcome;
using estimation_test::hoverImu;
using estimation_test::linesAt;

namespace {

HorizontalEkf hoveringFilter(const estimation::HorizontalEkfParams& p, double x, double y) {
  HorizontalEkf ekf(p);
  HorizontalEkf::State x0;
  x0 << x, y, 0, 0, 0, 0, 0, 0;
  ekf.initialize(0.0, x0, HorizontalEkf::Covariance::Identity() * 1e-4);
  return ekf;
}

// The SIL link under 1% corrupted bytes: lines at 100 Hz, IMU samples every 16.3 ms of which
// ~60% are lost; latest-sample semantics as in the nodelet. One sample at `spike_t` carries
// `spike` (a corrupted value within the bridge's 4 g / 80 deg limits) and the next two samples
// are lost, so that the filter would integrate it for ~50 ms. Returns the worst |x|,|y| error.
struct SpikeRun {
  double worst_error_m = 0.0;
  uint64_t imu_gated = 0, lines_gated = 0, reinits = 0;
};
SpikeRun flyThroughSpike(const estimation::HorizontalEkfParams& p, const ImuSample& spike,
                         double duration_s = 2.0) {
  const double x = -1.2, y = 0.0;
  HorizontalEkf ekf = hoveringFilter(p, x, y);
  ImuSample latest = hoverImu(0.0);
  double next_imu = 0.0163;
  int imu_index = 0;
  SpikeRun r;
  for (int k = 1; k <= static_cast<int>(duration_s * 100); ++k) {
    const double t = 0.01 * k;
    while (next_imu <= t) {
      ++imu_index;
      if (imu_index == 30) {
        latest = spike;
        latest.stamp_s = next_imu;
      } else if (imu_index != 31 && imu_index != 32) {
        latest = hoverImu(next_imu);
      }
      next_imu += 0.0163;
    }
    const auto z = linesAt(t, x, y);
    ekf.step(t, latest, &z);
    r.worst_error_m = std::max(
        r.worst_error_m, std::max(std::abs(ekf.state()[0] - x), std::abs(ekf.state()[1] - y)));
  }
  r.imu_gated = ekf.imuCounters().count(Outcome::kGated);
  r.lines_gated = ekf.lineCounters().count(Outcome::kGated);
  r.reinits = ekf.reinitializations();
  return r;
}

}  // namespace

TEST(ImuGate, IsolatedAccelerationSpikeIsGatedAndCountedTheNextSampleAccepted) {
  ImuGate g;
  EXPECT_EQ(g.check(hoverImu(0.000)), Outcome::kAccepted);
  EXPECT_EQ(g.check(hoverImu(0.016)), Outcome::kAccepted);
  ImuSample spike = hoverImu(0.033);
  spike.specific_force_mps2.x() = 19.6;  // +2 g in one 16 ms sample: a corrupted high bit
  EXPECT_EQ(g.check(spike), Outcome::kGated);
  EXPECT_EQ(g.check(spike), Outcome::kGated) << "the same stamp offered again: same verdict";
  EXPECT_EQ(g.check(hoverImu(0.049)), Outcome::kAccepted);
  EXPECT_EQ(g.counters().count(Outcome::kGated), 1u) << "counted once per sample, not per offer";
  EXPECT_EQ(g.counters().count(Outcome::kAccepted), 3u);
  EXPECT_DOUBLE_EQ(g.lastAccepted().stamp_s, 0.049);
}

TEST(ImuGate, GenuineStepIsAcceptedAtItsSecondSample) {
  ImuGate g;
  ImuSample s = hoverImu(0.0);
  EXPECT_EQ(g.check(s), Outcome::kAccepted);
  // A real 8 m/s^2 change (e.g. a bump) that persists: the first sample is refused, the second
  // agrees with the first and both the step and the new level are accepted.
  for (int k = 1; k <= 3; ++k) {
    s = hoverImu(0.016 * k);
    s.specific_force_mps2.x() = 8.0;
    EXPECT_EQ(g.check(s), k == 1 ? Outcome::kGated : Outcome::kAccepted) << "sample " << k;
  }
}

TEST(ImuGate, AngleSpikeAndItsDerivedRateSpikeAreGated) {
  ImuGate g;
  EXPECT_EQ(g.check(hoverImu(0.0)), Outcome::kAccepted);
  ImuSample s = hoverImu(0.016);
  s.attitude_rad.y() = 0.446;     // pitch + 256 counts of 0.1 deg: a corrupted high byte
  s.body_rates_radps.y() = 27.9;  // the bridge's rate from the angle difference
  EXPECT_EQ(g.check(s), Outcome::kOutOfRange) << "27.9 rad/s is beyond the 10 rad/s limit";
  s.body_rates_radps.y() = 0.0;  // with a gyro channel: only the angle is wrong
  s.stamp_s = 0.032;
  EXPECT_EQ(g.check(s), Outcome::kGated);
  EXPECT_EQ(g.check(hoverImu(0.048)), Outcome::kAccepted);
}

TEST(ImuGate, AbsurdAndNonFiniteSamplesAreRefusedByReason) {
  ImuGate g;
  ImuSample s = hoverImu(0.0);
  s.specific_force_mps2.z() = -5000.0;  // a saturated int16 (sil_simulator's imu_absurd)
  EXPECT_EQ(g.check(s), Outcome::kOutOfRange);
  s = hoverImu(0.01);
  s.attitude_rad.x() = 57.0;  // 3277 deg
  EXPECT_EQ(g.check(s), Outcome::kOutOfRange);
  s = hoverImu(0.02);
  s.specific_force_mps2.y() = std::nan("");
  EXPECT_EQ(g.check(s), Outcome::kNonFinite);
  EXPECT_FALSE(g.hasAccepted()) << "no refused sample may become the reference";
  EXPECT_EQ(g.check(hoverImu(0.03)), Outcome::kAccepted) << "the first sane sample anchors";
  EXPECT_EQ(g.counters().count(Outcome::kOutOfRange), 2u);
  EXPECT_EQ(g.counters().count(Outcome::kNonFinite), 1u);
}

TEST(ImuGate, AfterALongGapTheNextSampleNeedsOnlyTheAbsoluteLimits) {
  ImuGate g;
  EXPECT_EQ(g.check(hoverImu(0.0)), Outcome::kAccepted);
  ImuSample s = hoverImu(0.6);  // 0.6 s without IMU (link down): no reference to compare with
  s.attitude_rad.x() = 0.3;
  s.specific_force_mps2.y() = -3.0;
  EXPECT_EQ(g.check(s), Outcome::kAccepted);
}

TEST(ImuGate, DisabledGateRefusesOnlyNonFiniteSamples) {
  estimation::ImuGateParams p;
  p.enabled = false;
  ImuGate g(p);
  ImuSample s = hoverImu(0.0);
  s.specific_force_mps2.z() = -5000.0;
  EXPECT_EQ(g.check(s), Outcome::kAccepted);
  s.stamp_s = 0.01;
  s.attitude_rad.x() = std::nan("");
  EXPECT_EQ(g.check(s), Outcome::kNonFinite);
}

TEST(HorizontalEkfImuGate, OneCorruptedAccelerationSampleNoLongerDivertsTheFilter) {
  estimation::HorizontalEkfParams p;
  ImuSample spike = hoverImu(0.0);
  spike.specific_force_mps2.x() = 30.0;  // 3 g forward, within the bridge's 4 g limit

  p.imu_gate.enabled = false;
  p.reinit_after_gated_s = 0.0;
  const SpikeRun without = flyThroughSpike(p, spike);
  p.imu_gate.enabled = true;
  const SpikeRun with = flyThroughSpike(p, spike);
  std::printf(
      "3 g spike held 49 ms: worst error %.3f m without the gate (%lu lines gated), "
      "%.4f m with it (%lu IMU samples gated)\n",
      without.worst_error_m, static_cast<unsigned long>(without.lines_gated), with.worst_error_m,
      static_cast<unsigned long>(with.imu_gated));
  EXPECT_GT(without.worst_error_m, 0.02) << "the spike should matter without the gate";
  EXPECT_LT(with.worst_error_m, 0.005);
  EXPECT_EQ(with.imu_gated, 1u);
  EXPECT_EQ(with.lines_gated, 0u);
}

TEST(HorizontalEkfImuGate, CorruptedAttitudeDoesNotEnterTheStateOrTheAttitudeUpdate) {
  estimation::HorizontalEkfParams p;
  ImuSample spike = hoverImu(0.0);
  spike.attitude_rad.x() = 0.446;    // roll + 256 counts
  spike.body_rates_radps.x() = 9.0;  // a rate inside the absolute limit
  const SpikeRun with = flyThroughSpike(p, spike);
  EXPECT_LT(with.worst_error_m, 0.005);
  EXPECT_EQ(with.imu_gated, 1u);
  p.imu_gate.enabled = false;
  p.reinit_after_gated_s = 0.0;
  const SpikeRun without = flyThroughSpike(p, spike);
  EXPECT_GT(without.worst_error_m, 0.02);
}

TEST(HorizontalEkfReinit, PersistentlyGatedLinesRestartTheFilterFromThem) {
  // The state is 1.8 m / 1 m off with a tiny covariance (as after an input that slipped through):
  // every line update is gated. The filter restarts from the lines after 0.25 s.
  estimation::HorizontalEkfParams p;
  HorizontalEkf ekf = hoveringFilter(p, -3.0, 1.0);
  double reinit_t = -1.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.01 * k;
    const auto z = linesAt(t, -1.2, 0.0);
    const HorizontalEkf::CycleResult r = ekf.step(t, hoverImu(t), &z);
    if (r.reinitialized && reinit_t < 0.0) reinit_t = t;
  }
  EXPECT_NEAR(reinit_t, 0.26, 0.015) << "first gated at 0.01 s, restart 0.25 s later";
  EXPECT_EQ(ekf.reinitializations(), 1u);
  EXPECT_NEAR(ekf.state()[0], -1.2, 0.01);
  EXPECT_NEAR(ekf.state()[1], 0.0, 0.01);
  EXPECT_GT(ekf.lineCounters().count(Outcome::kAccepted), 140u) << "the lines fused afterwards";
}

TEST(HorizontalEkfReinit, DisabledReinitKeepsGatingAndAFewGatedFramesDoNotRestart) {
  estimation::HorizontalEkfParams p;
  p.reinit_after_gated_s = 0.0;
  HorizontalEkf ekf = hoveringFilter(p, -3.0, 1.0);
  for (int k = 1; k <= 50; ++k) {
    const auto z = linesAt(0.01 * k, -1.2, 0.0);
    ekf.step(0.01 * k, hoverImu(0.01 * k), &z);
  }
  EXPECT_EQ(ekf.reinitializations(), 0u);
  EXPECT_EQ(ekf.lineCounters().count(Outcome::kGated), 100u);

  // Enabled: one outlier frame every 10 frames (gated) never adds up to a restart.
  estimation::HorizontalEkfParams q;
  HorizontalEkf good = hoveringFilter(q, -1.2, 0.0);
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.01 * k;
    auto z = linesAt(t, -1.2, 0.0);
    if (k % 10 == 0) z = linesAt(t, -0.8, 0.3);
    good.step(t, hoverImu(t), &z);
  }
  EXPECT_EQ(good.reinitializations(), 0u);
  EXPECT_GE(good.lineCounters().count(Outcome::kGated), 20u);
}

TEST(HorizontalEkfReinit, PersistentlyGatedImuAttitudeIsReanchoredToTheImu) {
  // Pitch 0.27 rad off with a tight covariance (what one corrupted 27 rad/s derived rate did in
  // the SIL without the IMU gate): the eq. 19 update is gated; after 0.25 s the attitude is
  // reset to the IMU's and the update is accepted again.
  for (double reanchor_s : {0.0, 0.25}) {
    estimation::HorizontalEkfParams p;
    p.reanchor_attitude_after_gated_s = reanchor_s;
    HorizontalEkf ekf(p);
    HorizontalEkf::State x0;
    x0 << -1.2, 0, 0, 0, 0, -0.27, 0, 0;
    ekf.initialize(0.0, x0, HorizontalEkf::Covariance::Identity() * 1e-6);
    for (int k = 1; k <= 60; ++k) ekf.step(0.01 * k, hoverImu(0.01 * k), nullptr);
    if (reanchor_s > 0.0) {
      EXPECT_EQ(ekf.attitudeReanchors(), 1u);
      EXPECT_NEAR(ekf.state()[HorizontalEkf::kPitch], 0.0, 0.005);
      EXPECT_GT(ekf.attitudeCounters().count(Outcome::kAccepted), 30u);
    } else {
      EXPECT_EQ(ekf.attitudeReanchors(), 0u);
      EXPECT_LT(ekf.state()[HorizontalEkf::kPitch], -0.2) << "gated for good without it";
      EXPECT_EQ(ekf.attitudeCounters().count(Outcome::kGated), 60u);
    }
  }
}

TEST(AltitudeKfImuGate, CorruptedVerticalAccelerationIsRefusedAndTheHeightHolds) {
  for (bool enabled : {false, true}) {
    estimation::AltitudeKfParams p;
    p.imu_gate.enabled = enabled;
    estimation::AltitudeKf kf(p);
    ASSERT_TRUE(kf.initializeFromSonar(0.0, 1.0, 0.0, 0.0));
    double worst = 0.0;
    for (int k = 1; k <= 120; ++k) {
      const double t = 0.0163 * k;
      ImuSample s = hoverImu(t);
      if (k == 30) s.specific_force_mps2.z() = -35.0;  // 3.6 g up: corrupted, within 4 g
      if (k == 31 || k == 32) continue;                // the next two frames lost
      kf.predict(t, s, 0.0, 0.0);
      if (k % 3 == 0) kf.updateSonar(t, 1.0, 0.0, 0.0);  // the 20 Hz sonar
      worst = std::max(worst, std::abs(-kf.state()[0] - 1.0));
    }
    if (enabled) {
      EXPECT_LT(worst, 0.005);
      EXPECT_EQ(kf.imuCounters().count(Outcome::kGated), 1u);
      EXPECT_EQ(kf.sonarCounters().count(Outcome::kGated), 0u);
    } else {
      EXPECT_GT(worst, 0.02) << "the spike should matter without the gate";
    }
  }
}
