// Altitude KF (eq. 21-22): tracking from 20 Hz sonar and 70 Hz IMU, and every unusable
// echo refused and counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "pole_quad/estimation/altitude_kf.h"

using namespace pole_quad::estimation;

namespace {

constexpr double kG = 9.81;

ImuSample levelImu(double t, double accel_down) {
  ImuSample s;
  s.stamp_s = t;
  s.specific_force_mps2 = Eigen::Vector3d(0, 0, accel_down - kG);
  return s;
}

AltitudeKf startedAt(double height) {
  AltitudeKf kf;
  EXPECT_TRUE(kf.initializeFromSonar(0.0, height, 0.0, 0.0));
  return kf;
}

struct TrackResult {
  double rms_z = 0, rms_vz = 0;
};

// 60 s of a 0.2 m, 0.2 Hz vertical oscillation about 0.6 m, IMU at 70 Hz with the
// paper's "large acceleration noise" of 0.5 m/s^2 per sample (section V-A), sonar at 20 Hz
// with 1 cm noise and a 2% dropout rate.
TrackResult track(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  const double w = 2 * M_PI * 0.2;
  auto z = [&](double t) { return -0.6 - 0.2 * std::sin(w * t); };
  auto vz = [&](double t) { return -0.2 * w * std::cos(w * t); };
  auto az = [&](double t) { return 0.2 * w * w * std::sin(w * t); };
  AltitudeKf kf;
  Eigen::Matrix2d P0 = Eigen::Vector2d(1e-4, 0.01).asDiagonal();
  kf.initialize(0.0, AltitudeKf::State(z(0), vz(0)), P0);
  const double imu_dt = 1.0 / 70, sonar_dt = 0.05, accel_sigma = 0.5;
  int next_imu = 1, next_sonar = 1;
  double sz = 0, sv = 0;
  int count = 0;
  while (true) {
    const double ti = next_imu * imu_dt, ts = next_sonar * sonar_dt;
    if (std::min(ti, ts) > 60.0) break;
    if (ti <= ts) {
      kf.predict(ti, levelImu(ti, az(ti) + accel_sigma * n(rng)), 0.0, 0.0);
      ++next_imu;
      if (ti > 5.0) {  // after the start-up transient
        sz += std::pow(kf.state()[0] - z(ti), 2);
        sv += std::pow(kf.state()[1] - vz(ti), 2);
        ++count;
      }
    } else {
      const double r = u(rng) < 0.02 ? 0.0 : -z(ts) + 0.01 * n(rng);
      kf.updateSonar(ts, r, 0.0, 0.0);
      ++next_sonar;
    }
  }
  return {std::sqrt(sz / count), std::sqrt(sv / count)};
}

}  // namespace

TEST(AltitudeKf, TracksAClimbAndDescentAsWellAsThePaper) {
  // Paper, Table I (70 Hz column): z RMS 0.0089 m, vz RMS 0.0586 m/s against Vicon.
  // Over 20 seeds here the worst case was 0.0071 m and 0.036 m/s; the bounds are the
  // paper's figures, which this simulated sensor set must meet on every seed.
  double worst_z = 0, worst_vz = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const TrackResult r = track(seed);
    EXPECT_LT(r.rms_z, 0.0089) << "seed " << seed;
    EXPECT_LT(r.rms_vz, 0.0586) << "seed " << seed;
    worst_z = std::max(worst_z, r.rms_z);
    worst_vz = std::max(worst_vz, r.rms_vz);
  }
  std::printf("worst of 20 seeds: z RMS %.4f m, vz RMS %.4f m/s\n", worst_z, worst_vz);
}

TEST(AltitudeKf, WorldAccelerationRemovesGravityAndTilt) {
  AltitudeKf kf;
  ImuSample s;
  // At rest, tilted 0.2 rad in roll: specific force along -z_W rotated into B.
  s.specific_force_mps2 = Eigen::Vector3d(0, -kG * std::sin(0.2), -kG * std::cos(0.2));
  EXPECT_NEAR(kf.worldAccelZ(s, 0.2, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(kf.heightFromSonar(1.0, 0.2, 0.0), std::cos(0.2), 1e-12);
}

TEST(AltitudeKf, UnusableEchoesAreRefusedAndCountedByReason) {
  AltitudeKf kf = startedAt(0.6);
  ASSERT_EQ(kf.predict(0.05, levelImu(0.0, 0.0), 0, 0), Outcome::kAccepted);
  EXPECT_EQ(kf.updateSonar(0.05, 2.5, 0, 0), Outcome::kOutOfRange);    // beyond the 2 m range
  EXPECT_EQ(kf.updateSonar(0.05, 0.0, 0, 0), Outcome::kOutOfRange);    // dropout reads 0
  EXPECT_EQ(kf.updateSonar(0.05, 0.6, 0.7, 0), Outcome::kOutOfRange);  // tilted off the ground
  EXPECT_EQ(kf.updateSonar(0.05, NAN, 0, 0), Outcome::kNonFinite);
  EXPECT_EQ(kf.updateSonar(0.05, 1.1, 0, 0), Outcome::kGated);  // 0.5 m multipath echo
  EXPECT_EQ(kf.updateSonar(0.01, 0.6, 0, 0), Outcome::kStale);  // older than the state
  EXPECT_EQ(kf.updateSonar(0.05, 0.605, 0, 0), Outcome::kAccepted);
  const OutcomeCounters& c = kf.sonarCounters();
  EXPECT_EQ(c.count(Outcome::kOutOfRange), 3u);
  EXPECT_EQ(c.count(Outcome::kNonFinite), 1u);
  EXPECT_EQ(c.count(Outcome::kGated), 1u);
  EXPECT_EQ(c.count(Outcome::kStale), 1u);
  EXPECT_EQ(c.count(Outcome::kAccepted), 2u);  // the initialising echo and the last one
  EXPECT_NEAR(kf.state()[0], -0.6, 0.01);
  EXPECT_TRUE(kf.covariance().allFinite());
}

TEST(AltitudeKf, BadImuAndNoInitialisationAreRefused) {
  AltitudeKf fresh;
  EXPECT_EQ(fresh.predict(0.1, 0.0), Outcome::kNotInitialized);
  EXPECT_EQ(fresh.updateSonar(0.1, 0.6, 0, 0), Outcome::kNotInitialized);
  EXPECT_FALSE(fresh.initializeFromSonar(0.0, 3.0, 0, 0));  // first echo out of range
  AltitudeKf kf = startedAt(0.6);
  ImuSample bad = levelImu(0.0, 0.0);
  bad.specific_force_mps2.z() = INFINITY;
  EXPECT_EQ(kf.predict(0.01, bad, 0, 0), Outcome::kNonFinite);
  EXPECT_EQ(kf.predict(5.0, 0.0), Outcome::kOutOfRange);  // 5 s gap
  EXPECT_TRUE(kf.state().allFinite());
}
