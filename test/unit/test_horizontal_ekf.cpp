// Horizontal EKF (eq. 10-20): convergence, bootstrap initialisation, every bad input
// counted by reason, and covariance health over a 10-minute run.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/geometry/pole_projection.h"
#include "test_estimation_inputs.h"

using namespace pole_quad;
using estimation::HorizontalEkf;
using estimation::Outcome;
using estimation_test::hoverImu;
using estimation_test::kG;
using estimation_test::linesAt;

namespace {

// The tracker's sub-pixel noise rather than the paper's simulated 1 deg / 4 px.
constexpr double kAlphaSigma = 0.0035, kBetaSigma = 0.5;

HorizontalEkf hoveringFilter(double x = -1.2, double y = 0.0) {
  estimation::HorizontalEkfParams p;
  p.line_alpha_sigma_rad = kAlphaSigma;
  p.line_beta_sigma_px = kBetaSigma;
  HorizontalEkf ekf(p);
  HorizontalEkf::State x0;
  x0 << x, y, 0, 0, 0, 0, 0, 0;
  HorizontalEkf::Covariance P0 = HorizontalEkf::Covariance::Identity() * 1e-4;
  ekf.initialize(0.0, x0, P0);
  return ekf;
}

}  // namespace

TEST(HorizontalEkf, InitialisesFromTwoLinesByPinholeModel) {
  HorizontalEkf ekf;
  estimation::ImuSample imu = hoverImu(0.0);
  imu.attitude_rad = Eigen::Vector3d(0.05, -0.04, 0.1);
  const auto z = linesAt(0.0, -1.35, 0.22, 0.05, -0.04);
  // The lines were made with yaw 0 but the IMU says 0.1 rad: re-project with that yaw.
  geometry::PoleView view;
  ASSERT_TRUE(geometry::projectPoleEdges(geometry::CameraIntrinsics(), geometry::PoleParams(),
                                         -1.35, 0.22, 0.05, -0.04, 0.1, &view));
  estimation::LineMeasurement zy = z;
  zy.lines = view.lines;
  ASSERT_TRUE(ekf.initializeFromLines(zy, imu));
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kX], -1.35, 1e-6);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kY], 0.22, 1e-6);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kRoll], 0.05, 1e-12);
}

TEST(HorizontalEkf, InitialisationRefusesImpossibleLinePairs) {
  HorizontalEkf ekf;
  auto z = linesAt(0.0, -1.2, 0.0);
  std::swap(z.lines[0], z.lines[1]);  // right edge left of the left one: no pole width
  EXPECT_FALSE(ekf.initializeFromLines(z, hoverImu(0.0)));
  z = linesAt(0.0, -1.2, 0.0);
  z.valid[1] = false;  // one edge only
  EXPECT_FALSE(ekf.initializeFromLines(z, hoverImu(0.0)));
  EXPECT_FALSE(ekf.initialized());
}

TEST(HorizontalEkf, ConvergesToTheTruePositionFromAWrongStart) {
  HorizontalEkf ekf = hoveringFilter(-1.1, 0.05);
  HorizontalEkf::Covariance P0 = HorizontalEkf::Covariance::Zero();
  P0.diagonal() << 0.01, 0.01, 0.01, 0.01, 1e-3, 1e-3, 1e-4, 1e-4;
  ekf.initialize(0.0, ekf.state(), P0);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.01 * k;
    auto z = linesAt(t, -1.2, 0.0);
    for (auto& l : z.lines) {
      l.alpha += kAlphaSigma * n(rng);
      l.beta += kBetaSigma * n(rng);
    }
    ekf.step(t, hoverImu(t - 0.01), &z);
  }
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kX], -1.2, 0.02);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kY], 0.0, 0.005);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kVx], 0.0, 0.05);
  EXPECT_EQ(ekf.lineCounters().count(Outcome::kAccepted), 600u);
}

TEST(HorizontalEkf, NonFiniteLineIsRejectedAndCountedNeverAbsorbed) {
  HorizontalEkf ekf = hoveringFilter();
  auto z = linesAt(0.01, -1.2, 0.0);
  z.lines[0].beta = NAN;  // a tracker bug upstream
  z.lines[1].alpha = INFINITY;
  const auto out = ekf.updateLines(z, 0.0);
  EXPECT_EQ(out[0], Outcome::kNonFinite);
  EXPECT_EQ(out[1], Outcome::kNonFinite);
  EXPECT_EQ(ekf.lineCounters().count(Outcome::kNonFinite), 2u);
  EXPECT_TRUE(ekf.state().allFinite());
  EXPECT_TRUE(ekf.covariance().allFinite());
  // NaN yaw: refused for both edges.
  EXPECT_EQ(ekf.updateLines(linesAt(0.02, -1.2, 0.0), NAN)[0], Outcome::kNonFinite);
}

TEST(HorizontalEkf, NonFiniteImuIsRefusedByPredictAndAttitudeUpdate) {
  HorizontalEkf ekf = hoveringFilter();
  estimation::ImuSample bad = hoverImu(0.0);
  bad.specific_force_mps2.x() = NAN;  // a corrupted serial frame decoded as NaN
  EXPECT_EQ(ekf.predict(0.01, bad), Outcome::kNonFinite);
  EXPECT_EQ(ekf.updateAttitude(0.0, NAN, 0.0), Outcome::kNonFinite);
  EXPECT_EQ(ekf.predictCounters().count(Outcome::kNonFinite), 1u);
  EXPECT_EQ(ekf.attitudeCounters().count(Outcome::kNonFinite), 1u);
  EXPECT_DOUBLE_EQ(ekf.time(), 0.0);
  EXPECT_TRUE(ekf.state().allFinite());
}

TEST(HorizontalEkf, StaleFrameIsRefusedNotAppliedAsCurrent) {
  HorizontalEkf ekf = hoveringFilter();
  ASSERT_EQ(ekf.predict(0.10, hoverImu(0.09)), Outcome::kAccepted);
  const HorizontalEkf::State before = ekf.state();
  // A frame from 30 ms ago, arriving late (it would pull x towards -1.0 if applied).
  const auto out = ekf.updateLines(linesAt(0.07, -1.0, 0.0), 0.0);
  EXPECT_EQ(out[0], Outcome::kStale);
  EXPECT_EQ(out[1], Outcome::kStale);
  EXPECT_EQ(ekf.lineCounters().count(Outcome::kStale), 2u);
  EXPECT_TRUE(ekf.state().isApprox(before));
  // Prediction backwards in time is refused too.
  EXPECT_EQ(ekf.predict(0.05, hoverImu(0.05)), Outcome::kStale);
}

TEST(HorizontalEkf, OutlierLineIsGatedAndTheOtherEdgeStillFused) {
  HorizontalEkf ekf = hoveringFilter();
  auto z = linesAt(0.01, -1.2, 0.0);
  z.lines[0].beta += 60.0;  // locked on a background edge 60 px away
  const auto out = ekf.updateLines(z, 0.0);
  EXPECT_EQ(out[0], Outcome::kGated);
  EXPECT_EQ(out[1], Outcome::kAccepted);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kY], 0.0, 1e-3);
}

TEST(HorizontalEkf, MissingFrameRunsAnImuOnlyCycleWithGrowingUncertainty) {
  HorizontalEkf ekf = hoveringFilter();
  const double var_before = ekf.covariance()(0, 0);
  estimation::ImuSample imu = hoverImu(0.0);
  imu.specific_force_mps2.x() = 1.0;  // 1 m/s^2 forward, level
  const auto r = ekf.step(0.01, imu, nullptr);
  EXPECT_EQ(r.predict, Outcome::kAccepted);
  EXPECT_EQ(r.attitude, Outcome::kAccepted);
  EXPECT_GT(ekf.covariance()(0, 0), var_before);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kVx], 0.01, 1e-9);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kX], -1.2 + 0.5 * 1e-4, 1e-9);
}

TEST(HorizontalEkf, HoverSpecificForceGivesNoAccelerationAtAnyAttitude) {
  // Eq. 12: a level-equivalent hover (thrust along body -z balancing gravity) at a tilt
  // accelerates the vehicle; the IMU reading of a vehicle at rest does not.
  HorizontalEkf ekf = hoveringFilter();
  HorizontalEkf::State x0 = ekf.state();
  x0[HorizontalEkf::kRoll] = 0.1;
  x0[HorizontalEkf::kPitch] = -0.15;
  ekf.initialize(0.0, x0, ekf.covariance());
  estimation::ImuSample rest = hoverImu(0.0);
  rest.attitude_rad = Eigen::Vector3d(0.1, -0.15, 0.3);
  const Eigen::Matrix3d wrb = (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
  rest.specific_force_mps2 = wrb.transpose() * Eigen::Vector3d(0, 0, -kG);
  ASSERT_EQ(ekf.predict(0.5, rest), Outcome::kAccepted);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kVx], 0.0, 1e-9);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kVy], 0.0, 1e-9);
}

TEST(HorizontalEkf, TooLongAGapIsRefusedAndTooFarBehindThePoleIsNoView) {
  HorizontalEkf ekf = hoveringFilter();
  EXPECT_EQ(ekf.predict(2.0, hoverImu(0.0)), Outcome::kOutOfRange);  // 2 s without IMU
  EXPECT_EQ(ekf.predictCounters().count(Outcome::kOutOfRange), 1u);
  // State inside the pole (a diverged filter): the line model cannot predict anything.
  HorizontalEkf inside = hoveringFilter(-0.01, 0.0);
  EXPECT_EQ(inside.updateLines(linesAt(0.0, -1.2, 0.0), 0.0)[0], Outcome::kNoView);
  // Not initialised: everything is refused and counted as such.
  HorizontalEkf fresh;
  EXPECT_EQ(fresh.predict(0.1, hoverImu(0.0)), Outcome::kNotInitialized);
  EXPECT_EQ(fresh.updateLines(linesAt(0.0, -1.2, 0.0), 0.0)[0], Outcome::kNotInitialized);
}

TEST(HorizontalEkf, ImuAttitudeUpdateCorrectsRollAndPitch) {
  // Eq. 20 as printed: the FC's attitude error white (no bias states).
  HorizontalEkf ekf = hoveringFilter();
  estimation::HorizontalEkfParams white = ekf.params();
  white.fc_attitude_bias_sigma_rad = 0.0;
  ekf.setParams(white);
  HorizontalEkf::Covariance P0 = HorizontalEkf::Covariance::Identity() * 1e-4;
  P0.bottomRightCorner<2, 2>().setZero();
  ekf.initialize(0.0, ekf.state(), P0);
  ASSERT_EQ(ekf.updateAttitude(0.0, 0.02, -0.01), Outcome::kAccepted);
  // Prior sigma 0.01 rad, IMU sigma 0.0087 rad: the estimate moves more than halfway.
  EXPECT_GT(ekf.state()[HorizontalEkf::kRoll], 0.011);
  EXPECT_LT(ekf.state()[HorizontalEkf::kPitch], -0.0055);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kVy], 0.0, 1e-12);  // eq. 20 touches only the angles
}

TEST(HorizontalEkf, CovarianceStaysSymmetricPositiveDefiniteOverTenMinutes) {
  HorizontalEkf ekf = hoveringFilter();
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, 1);
  double min_eig = 1e9;
  double max_asym = 0.0;
  for (int k = 1; k <= 60000; ++k) {  // 10 min at 100 Hz
    const double t = 0.01 * k;
    estimation::ImuSample imu = hoverImu(t - 0.01);
    for (int i = 0; i < 3; ++i) {
      imu.specific_force_mps2[i] += 0.5 * n(rng);
      imu.body_rates_radps[i] += 0.1 * n(rng);
      if (i < 2) imu.attitude_rad[i] += 0.0087 * n(rng);
    }
    auto z = linesAt(t, -1.2, 0.0);
    for (auto& l : z.lines) {
      l.alpha += kAlphaSigma * n(rng);
      l.beta += kBetaSigma * n(rng);
    }
    // Every 10th frame missing (IMU-only cycles), as with a flaky USB camera.
    ekf.step(t, imu, k % 10 == 0 ? nullptr : &z);
    if (k % 1000 == 0) {
      const auto& P = ekf.covariance();
      max_asym = std::max(max_asym, (P - P.transpose()).cwiseAbs().maxCoeff());
      Eigen::SelfAdjointEigenSolver<HorizontalEkf::Covariance> es(P);
      min_eig = std::min(min_eig, es.eigenvalues().minCoeff());
    }
  }
  EXPECT_GT(min_eig, 0.0);
  // Exactly: P is symmetrised as 0.5 (A + A^T) of a copy, and a + b == b + a in floating point.
  EXPECT_EQ(max_asym, 0.0);
  EXPECT_TRUE(ekf.state().allFinite());
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kX], -1.2, 0.05);
  // The filter keeps accepting: well under 1% of the lines gated over 10 minutes.
  EXPECT_LT(ekf.lineCounters().count(Outcome::kGated),
            0.01 * ekf.lineCounters().count(Outcome::kAccepted));
}

namespace {

// One frame's update from a filter that knows x and y to 10 cm, with the configured yaw
// uncertainty (config/horizontal_ekf.yaml: 0.005 rad, the tracker's 0.2 px per edge).
HorizontalEkf afterOneFrame(double yaw_sigma_rad, const estimation::LineMeasurement& z,
                            bool shared = true) {
  estimation::HorizontalEkfParams p;
  p.yaw_error_shared_by_edges = shared;
  p.line_alpha_sigma_rad = 0.002;
  p.line_beta_sigma_px = 0.2;
  p.yaw_sigma_rad = yaw_sigma_rad;
  HorizontalEkf ekf(p);
  HorizontalEkf::State x0;
  x0 << -1.5, 0.0, 0, 0, 0, 0, 0, 0;
  HorizontalEkf::Covariance P0 = HorizontalEkf::Covariance::Zero();
  P0.diagonal() << 0.01, 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4, 1e-4;
  ekf.initialize(z.stamp_s, x0, P0);
  const auto out = ekf.updateLines(z, 0.0);
  EXPECT_EQ(out[0], Outcome::kAccepted);
  EXPECT_EQ(out[1], Outcome::kAccepted);
  return ekf;
}

}  // namespace

TEST(HorizontalEkf, YawErrorBlursTheBearingButNotTheRange) {
  // The heading is not estimated: its error shifts both edges together (fx * 0.005 rad =
  // 1.35 px), i.e. moves the bearing y; the range x lives in the edges' separation, which
  // yaw leaves alone. So the posterior sigma of x must stay close to the yaw-free one
  // (bound 15%: the residual is yaw's small second-order effect on the separation), while y
  // must be visibly blurred (factor > 2). Treating the 1.35 px as independent per edge (the
  // default, yaw_error_shared_by_edges false) widens sigma x by a factor of about 5.
  const auto z = linesAt(0.0, -1.5, 0.0);
  const HorizontalEkf exact = afterOneFrame(0.0, z);
  const HorizontalEkf blurred = afterOneFrame(0.005, z);
  const double sx0 = std::sqrt(exact.covariance()(0, 0)),
               sx = std::sqrt(blurred.covariance()(0, 0));
  const double sy0 = std::sqrt(exact.covariance()(1, 1)),
               sy = std::sqrt(blurred.covariance()(1, 1));
  EXPECT_LT(sx, 1.15 * sx0) << "sigma x " << sx << " m against " << sx0 << " m without yaw error";
  EXPECT_GT(sy, 2.0 * sy0) << "sigma y " << sy << " m against " << sy0 << " m without yaw error";

  // The same frame with the 1.35 px added to each edge as independent noise, by hand.
  estimation::HorizontalEkfParams p;
  geometry::PoleView view;
  ASSERT_TRUE(geometry::projectPoleEdges(p.camera, p.pole, -1.5, 0.0, 0.0, 0.0, 0.0, &view));
  Eigen::Matrix<double, 4, 6> H = Eigen::Matrix<double, 4, 6>::Zero();
  H.leftCols<2>() = view.jacobian.leftCols<2>();
  H.rightCols<2>() = view.jacobian.rightCols<2>();
  const double yaw_px = p.camera.fx * 0.005;
  Eigen::Vector4d r_diag(0.002 * 0.002, 0.04 + yaw_px * yaw_px, 0.002 * 0.002,
                         0.04 + yaw_px * yaw_px);
  Eigen::Matrix<double, 6, 6> P0 = Eigen::Matrix<double, 6, 6>::Zero();
  P0.diagonal() << 0.01, 0.01, 0.01, 0.01, 1e-4, 1e-4;
  const Eigen::Matrix<double, 6, 6> P_indep =
      (P0.inverse() + H.transpose() * r_diag.cwiseInverse().asDiagonal() * H).inverse();
  EXPECT_GT(std::sqrt(P_indep(0, 0)), 3.0 * sx) << "the independent model is not the blur claimed";
  // ... which is what the filter does with yaw_error_shared_by_edges false (the default).
  const HorizontalEkf independent = afterOneFrame(0.005, z, false);
  EXPECT_NEAR(std::sqrt(independent.covariance()(0, 0)), std::sqrt(P_indep(0, 0)),
              1e-3 * std::sqrt(P_indep(0, 0)));
}

TEST(HorizontalEkf, TwoEdgeUpdateEqualsOneJointUpdateWithCorrelatedYawNoise) {
  // The filter updates edge by edge (each with its own gate) with the yaw error as a shared
  // nuisance; with both edges accepted that must be the textbook joint 4-D update whose
  // noise is R + sigma_yaw^2 g g^T, g = d(alpha1, beta1, alpha2, beta2)/d yaw. Computed here
  // in information form, independently of the filter's code; the frame is exact, so the
  // filter's re-linearisation between the edges changes nothing measurable.
  const auto z = linesAt(0.0, -1.5, 0.0);
  const HorizontalEkf ekf = afterOneFrame(0.005, z);
  estimation::HorizontalEkfParams p;
  geometry::PoleView view, ahead, behind;
  const double h = 1e-6;
  ASSERT_TRUE(geometry::projectPoleEdges(p.camera, p.pole, -1.5, 0.0, 0.0, 0.0, 0.0, &view));
  ASSERT_TRUE(geometry::projectPoleEdges(p.camera, p.pole, -1.5, 0.0, 0.0, 0.0, h, &ahead));
  ASSERT_TRUE(geometry::projectPoleEdges(p.camera, p.pole, -1.5, 0.0, 0.0, 0.0, -h, &behind));
  Eigen::Matrix<double, 4, 6> H = Eigen::Matrix<double, 4, 6>::Zero();
  H.leftCols<2>() = view.jacobian.leftCols<2>();
  H.rightCols<2>() = view.jacobian.rightCols<2>();
  Eigen::Vector4d g;
  for (int i = 0; i < 2; ++i) {
    g[2 * i] = (ahead.lines[i].alpha - behind.lines[i].alpha) / (2 * h);
    g[2 * i + 1] = (ahead.lines[i].beta - behind.lines[i].beta) / (2 * h);
  }
  EXPECT_GT(std::abs(g[1]), 0.9 * p.camera.fx) << "beta must move by about fx per radian of yaw";
  Eigen::Matrix4d R = Eigen::Vector4d(0.002 * 0.002, 0.04, 0.002 * 0.002, 0.04).asDiagonal();
  R += 0.005 * 0.005 * g * g.transpose();
  Eigen::Matrix<double, 6, 6> P0 = Eigen::Matrix<double, 6, 6>::Zero();
  P0.diagonal() << 0.01, 0.01, 0.01, 0.01, 1e-4, 1e-4;
  const Eigen::Matrix<double, 6, 6> P_joint =
      (P0.inverse() + H.transpose() * R.inverse() * H).inverse();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::sqrt(ekf.covariance()(i, i)), std::sqrt(P_joint(i, i)),
                1e-3 * std::sqrt(P_joint(i, i)))
        << "state " << i;
  }
}

// The FlightCtrl's attitude error b as filter states.
namespace {

constexpr double kDeg = M_PI / 180.0;

// A hover at (-1.2, 0), level and still, seen through noisy edges; the FC reports its angles
// with a constant error (roll_err, pitch_err) on the 61 Hz stamps, frames at 100 Hz.
struct OffsetRun {
  HorizontalEkf ekf;
  double max_abs_vx = 0.0;
};
OffsetRun hoverWithFcOffset(const estimation::HorizontalEkfParams& p, double roll_err,
                            double pitch_err, double seconds) {
  OffsetRun run{HorizontalEkf(p)};
  auto z0 = linesAt(0.0, -1.2, 0.0);
  estimation::ImuSample imu0 = hoverImu(0.0);
  imu0.attitude_rad = Eigen::Vector3d(roll_err, pitch_err, 0.0);
  EXPECT_TRUE(run.ekf.initializeFromLines(z0, imu0));
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  for (int k = 1; k <= static_cast<int>(seconds * 100); ++k) {
    const double t = 0.01 * k;
    estimation::ImuSample imu = hoverImu(std::floor(t * 61.0) / 61.0);
    imu.attitude_rad = Eigen::Vector3d(roll_err, pitch_err, 0.0);
    auto z = linesAt(t, -1.2, 0.0);
    for (auto& l : z.lines) {
      l.alpha += 0.002 * n(rng);
      l.beta += 0.2 * n(rng);
    }
    run.ekf.step(t, imu, &z);
    run.max_abs_vx = std::max(run.max_abs_vx, std::abs(run.ekf.state()[HorizontalEkf::kVx]));
  }
  return run;
}

estimation::HorizontalEkfParams trackerNoiseParams() {
  estimation::HorizontalEkfParams p;
  p.line_alpha_sigma_rad = 0.002;
  p.line_beta_sigma_px = 0.2;
  return p;
}

}  // namespace

TEST(HorizontalEkfBias, ConvergesUnderAConstantFcOffsetAndKeepsTheTrueAttitude) {
  // 1 deg roll and -1 deg pitch of FC error on a level vehicle. The edges hold roll tightly and
  // pitch weakly; what they cannot see the dynamics do (a pitch error is g*sin(error) of false
  // acceleration that the edges' positions contradict). With b the filter must put the offset
  // in b and keep the angles at the truth; the white model pulls pitch towards the FC's.
  // A constant offset is not the Gauss-Markov error the model expects: with rates from FC
  // angle differences every predicted decay of b moves the angle instead (1 deg / tau = 0.5
  // deg/s of push that only the edges and the dynamics resist), so that case settles further off
  // (0.41 deg with the default 1 deg sigma; the SIL's approach with this fault: 0.09-0.26 deg).
  estimation::HorizontalEkfParams white = trackerNoiseParams();
  white.fc_attitude_bias_sigma_rad = 0.0;
  const OffsetRun w = hoverWithFcOffset(white, 1.0 * kDeg, -1.0 * kDeg, 15.0);
  const double white_pitch = w.ekf.state()[HorizontalEkf::kPitch];
  EXPECT_LT(white_pitch, -0.4 * kDeg) << "the white model's failure";
  for (bool coupled : {true, false}) {
    estimation::HorizontalEkfParams p = trackerNoiseParams();
    p.euler_rates_from_fc_angles = coupled;
    const OffsetRun run = hoverWithFcOffset(p, 1.0 * kDeg, -1.0 * kDeg, 15.0);
    const HorizontalEkf::State& x = run.ekf.state();
    std::printf(
        "coupled %d: b_roll %.3f b_pitch %.3f roll %.3f pitch %.3f deg (white: pitch %.3f)\n",
        coupled, x[HorizontalEkf::kBiasRoll] / kDeg, x[HorizontalEkf::kBiasPitch] / kDeg,
        x[HorizontalEkf::kRoll] / kDeg, x[HorizontalEkf::kPitch] / kDeg, white_pitch / kDeg);
    const double tol = coupled ? 0.5 * kDeg : 0.25 * kDeg;
    EXPECT_NEAR(x[HorizontalEkf::kBiasRoll], 1.0 * kDeg, 0.1 * kDeg) << "coupled " << coupled;
    EXPECT_NEAR(x[HorizontalEkf::kBiasPitch], -1.0 * kDeg, tol) << "coupled " << coupled;
    EXPECT_NEAR(x[HorizontalEkf::kRoll], 0.0, 0.1 * kDeg) << "coupled " << coupled;
    EXPECT_NEAR(x[HorizontalEkf::kPitch], 0.0, tol) << "coupled " << coupled;
    EXPECT_LT(std::abs(x[HorizontalEkf::kPitch]), 0.6 * std::abs(white_pitch));
    EXPECT_LT(std::abs(x[HorizontalEkf::kVx]), 0.01) << "coupled " << coupled;
  }
}

TEST(HorizontalEkfBias, RestartsAndReanchorsPutBAtItsPrior) {
  estimation::HorizontalEkfParams p = trackerNoiseParams();
  OffsetRun run = hoverWithFcOffset(p, 1.0 * kDeg, -1.0 * kDeg, 5.0);
  ASSERT_GT(run.ekf.state()[HorizontalEkf::kBiasRoll], 0.5 * kDeg);
  const double sb2 = p.fc_attitude_bias_sigma_rad * p.fc_attitude_bias_sigma_rad;
  const double sa2 = p.initial_attitude_sigma_rad * p.initial_attitude_sigma_rad;
  // A restart from the lines: b zero with its prior, anti-correlated with the FC's angles taken
  // for roll and pitch.
  estimation::ImuSample imu = hoverImu(10.0);
  imu.attitude_rad = Eigen::Vector3d(0.01, -0.02, 0.0);
  ASSERT_TRUE(run.ekf.initializeFromLines(linesAt(10.0, -1.2, 0.0), imu));
  const HorizontalEkf::Covariance& P = run.ekf.covariance();
  for (int axis = 0; axis < 2; ++axis) {
    const int a = HorizontalEkf::kRoll + axis, b = HorizontalEkf::kBiasRoll + axis;
    EXPECT_EQ(run.ekf.state()[b], 0.0);
    EXPECT_DOUBLE_EQ(P(b, b), sb2);
    EXPECT_DOUBLE_EQ(P(a, b), -sb2);
    EXPECT_DOUBLE_EQ(P(a, a), sa2 + sb2);
    EXPECT_EQ(P(b, HorizontalEkf::kX), 0.0);
  }
  // Joining with the six states of eq. 10: b at its prior, uncorrelated.
  HorizontalEkf joined(p);
  joined.initializePhysical(0.0, HorizontalEkf::PhysicalState::Zero(),
                            HorizontalEkf::PhysicalCovariance::Identity() * 1e-4);
  EXPECT_DOUBLE_EQ(joined.covariance()(HorizontalEkf::kBiasPitch, HorizontalEkf::kBiasPitch), sb2);
  EXPECT_EQ(joined.covariance()(HorizontalEkf::kPitch, HorizontalEkf::kBiasPitch), 0.0);
  // A re-anchor to the FC's attitude after the attitude update stayed gated.
  p.reanchor_attitude_after_gated_s = 0.05;
  HorizontalEkf ekf(p);
  HorizontalEkf::State x0 = HorizontalEkf::State::Zero();
  x0 << -1.2, 0, 0, 0, 0, -0.27, 0.005, 0.005;
  ekf.initialize(0.0, x0, HorizontalEkf::Covariance::Identity() * 1e-6);
  bool reanchored = false;
  for (int k = 1; k <= 20 && !reanchored; ++k) {
    reanchored = ekf.step(0.01 * k, hoverImu(0.01 * k), nullptr).attitude_reanchored;
  }
  ASSERT_TRUE(reanchored);
  EXPECT_EQ(ekf.state()[HorizontalEkf::kBiasPitch], 0.0);
  EXPECT_DOUBLE_EQ(ekf.covariance()(HorizontalEkf::kBiasPitch, HorizontalEkf::kBiasPitch), sb2);
  EXPECT_DOUBLE_EQ(ekf.covariance()(HorizontalEkf::kPitch, HorizontalEkf::kBiasPitch), -sb2);
}

TEST(HorizontalEkfBias, TransitionJacobianMatchesFiniteDifferences) {
  // The prediction's mean against its Jacobian, with the coupling of b into the angles when the
  // rates are FC angle differences and without it for gyro rates: d roll'/d b_roll = 1 - phi.
  for (bool coupled : {true, false}) {
    estimation::HorizontalEkfParams p;
    p.euler_rates_from_fc_angles = coupled;
    HorizontalEkf::State x0;
    x0 << -1.3, 0.1, 0.2, -0.1, 0.05, -0.08, 0.01, -0.012;
    estimation::ImuSample imu = hoverImu(0.02);
    imu.body_rates_radps = Eigen::Vector3d(0.3, -0.2, 0.1);
    imu.specific_force_mps2 = Eigen::Vector3d(0.8, -0.5, -9.7);
    const double dt = 0.02;
    auto predicted = [&](const HorizontalEkf::State& x) {
      HorizontalEkf e(p);
      e.initialize(0.0, x, HorizontalEkf::Covariance::Identity() * 1e-4);
      EXPECT_EQ(e.predict(dt, imu), Outcome::kAccepted);
      return std::make_pair(e.state(), e.lastTransition());
    };
    const HorizontalEkf::Covariance F = predicted(x0).second;
    constexpr double h = 1e-6;
    for (int j = 0; j < HorizontalEkf::kStateSize; ++j) {
      HorizontalEkf::State xp = x0, xm = x0;
      xp[j] += h;
      xm[j] -= h;
      const HorizontalEkf::State col = (predicted(xp).first - predicted(xm).first) / (2 * h);
      for (int i = 0; i < HorizontalEkf::kStateSize; ++i) {
        EXPECT_NEAR(F(i, j), col[i], 1e-6) << "dF(" << i << "," << j << ") coupled " << coupled;
      }
    }
    const double phi = std::exp(-dt / p.fc_attitude_bias_tau_s);
    EXPECT_NEAR(F(HorizontalEkf::kRoll, HorizontalEkf::kBiasRoll), coupled ? 1.0 - phi : 0.0,
                1e-15);
    EXPECT_NEAR(F(HorizontalEkf::kBiasPitch, HorizontalEkf::kBiasPitch), phi, 1e-15);
    // The shared noise: from a known state, b's noise enters the angle with the opposite sign.
    HorizontalEkf e(p);
    e.initialize(0.0, x0, HorizontalEkf::Covariance::Zero());
    ASSERT_EQ(e.predict(dt, imu), Outcome::kAccepted);
    const double sb = p.fc_attitude_bias_sigma_rad, qb = sb * sb * (1.0 - phi * phi);
    EXPECT_NEAR(e.covariance()(HorizontalEkf::kPitch, HorizontalEkf::kBiasPitch),
                coupled ? -qb : 0.0, 1e-12 * qb);
    EXPECT_NEAR(e.covariance()(HorizontalEkf::kBiasPitch, HorizontalEkf::kBiasPitch), qb,
                1e-12 * qb);
  }
}

TEST(HorizontalEkfBias, EachFcSampleIsFusedOnce) {
  // 100 Hz frames, a 61 Hz FC: a frame whose sample was fused at the frame before must not fuse
  // it again. Checked against the same filter driven by hand with one attitude update.
  HorizontalEkf a = hoveringFilter(), b = hoveringFilter();
  estimation::ImuSample imu = hoverImu(0.005);
  imu.attitude_rad = Eigen::Vector3d(0.01, -0.01, 0.0);
  auto z1 = linesAt(0.01, -1.2, 0.0), z2 = linesAt(0.02, -1.2, 0.0);
  const auto r1 = a.step(0.01, imu, &z1);
  const auto r2 = a.step(0.02, imu, &z2);
  EXPECT_EQ(r1.attitude, Outcome::kAccepted);
  EXPECT_FALSE(r1.attitude_already_fused);
  EXPECT_TRUE(r2.attitude_already_fused);
  EXPECT_EQ(r2.attitude, Outcome::kNotInitialized);  // nothing offered
  EXPECT_EQ(a.attitudeCounters().count(Outcome::kAccepted), 1u);
  EXPECT_EQ(a.attitudeRepeats(), 1u);
  b.predict(0.01, imu);
  b.updateLines(z1, 0.0);
  b.updateAttitude(0.01, 0.01, -0.01);
  b.predict(0.02, imu);
  b.updateLines(z2, 0.0);
  EXPECT_LT((a.state() - b.state()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((a.covariance() - b.covariance()).cwiseAbs().maxCoeff(), 1e-18);
  // The next sample is fused.
  auto z3 = linesAt(0.03, -1.2, 0.0);
  EXPECT_EQ(a.step(0.03, hoverImu(0.021), &z3).attitude, Outcome::kAccepted);
  EXPECT_EQ(a.attitudeCounters().count(Outcome::kAccepted), 2u);
}

TEST(HorizontalEkfBias, BIsHeldWhileNoEdgeIsFused) {
  // Without the lines nothing tells b from the angle: the attitude update must leave b alone
  // (PX4's EKF2 pauses an unobservable bias the same way), and learn it again with the lines.
  HorizontalEkf ekf = hoveringFilter();
  for (int k = 1; k <= 50; ++k) {
    estimation::ImuSample imu = hoverImu(0.01 * k);
    imu.attitude_rad = Eigen::Vector3d(0.02, 0.0, 0.0);
    ekf.step(0.01 * k, imu, nullptr);
  }
  EXPECT_GT(ekf.biasHeldUpdates(), 25u);
  // Before the hold (0.2 s) b took part; since, it only decays (phi over the remaining 0.3 s).
  const double b_held = ekf.state()[HorizontalEkf::kBiasRoll];
  for (int k = 51; k <= 60; ++k) {
    estimation::ImuSample imu = hoverImu(0.01 * k);
    imu.attitude_rad = Eigen::Vector3d(0.02, 0.0, 0.0);
    ekf.step(0.01 * k, imu, nullptr);
  }
  EXPECT_LE(std::abs(ekf.state()[HorizontalEkf::kBiasRoll]), std::abs(b_held) + 1e-12);
  // Lines back: the roll the edges see (0) and the FC's 0.02 rad put the difference in b.
  for (int k = 61; k <= 400; ++k) {
    estimation::ImuSample imu = hoverImu(0.01 * k);
    imu.attitude_rad = Eigen::Vector3d(0.02, 0.0, 0.0);
    auto z = linesAt(0.01 * k, -1.2, 0.0);
    ekf.step(0.01 * k, imu, &z);
  }
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kBiasRoll], 0.02, 0.002);
  EXPECT_NEAR(ekf.state()[HorizontalEkf::kRoll], 0.0, 0.002);
}

TEST(HorizontalEkfBias, StateNamesCarryUnitsInIndexOrder) {
  const auto& n = HorizontalEkf::stateNames();
  ASSERT_EQ(n.size(), static_cast<std::size_t>(HorizontalEkf::kStateSize));
  EXPECT_EQ(n[HorizontalEkf::kPitch], "pitch_rad");
  EXPECT_EQ(n[HorizontalEkf::kBiasRoll], "b_roll_rad");
  EXPECT_EQ(n[HorizontalEkf::kBiasPitch], "b_pitch_rad");
}
