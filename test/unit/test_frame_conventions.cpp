// The paper-to-REP-103 frame map S = Rx(pi) and eq. 1's inverse (geometry/frame_conventions.h):
// the one definition every layer uses, so its numbers are pinned here without ROS.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"

using namespace pole_quad::geometry;

namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

TEST(FrameConventions, SIsExactlyDiag1MinusOneMinusOneAndItsOwnInverse) {
  const Eigen::Matrix3d s = paperToRep();
  // Exact entries: no cos(pi) = -1 + 1e-16 round-off leaks into the frames.
  EXPECT_EQ(s(0, 0), 1.0);
  EXPECT_EQ(s(1, 1), -1.0);
  EXPECT_EQ(s(2, 2), -1.0);
  EXPECT_EQ((s - Eigen::Matrix3d(s.diagonal().asDiagonal())).norm(), 0.0);
  EXPECT_EQ((s * s - Eigen::Matrix3d::Identity()).norm(), 0.0);
  EXPECT_EQ((s - s.transpose()).norm(), 0.0);
  EXPECT_EQ(s.determinant(), 1.0);  // a rotation, not a reflection
  EXPECT_LT((s - rotX(M_PI)).norm(), 1e-15);
  // Round trips are exact.
  const Eigen::Vector3d v(-1.2, 0.3, -0.6);
  EXPECT_EQ(vectorToPaper(vectorToRep(v)), v);
  const Eigen::Matrix3d r = worldFromBody(0.1, -0.2, 0.3);
  EXPECT_EQ(rotationToPaper(rotationToRep(r)), r);
}

TEST(FrameConventions, VectorMapFlipsYAndZ) {
  // A hover 0.6 m above the ground 1.2 m before the pole (paper z = -0.6) is z = +0.6 in the
  // z-up pole frame; y (right in the paper, left in REP-103) flips.
  const Eigen::Vector3d p = vectorToRep(Eigen::Vector3d(-1.2, 0.3, -0.6));
  EXPECT_EQ(p, Eigen::Vector3d(-1.2, -0.3, 0.6));
  EXPECT_EQ(vectorToPaper(Eigen::Vector3d(0.0, 0.0, 9.81)), Eigen::Vector3d(0.0, 0.0, -9.81));
}

TEST(FrameConventions, ConjugationKeepsRollAndFlipsPitchAndYaw) {
  // S Rx(r) Ry(p) Rz(y) S = Rx(r) Ry(-p) Rz(-y), for any angles.
  for (double r : {-0.4, 0.0, 0.25})
    for (double p : {-0.3, 0.0, 0.1})
      for (double y : {-2.0, 0.0, 0.7}) {
        const Eigen::Matrix3d rep = rotationToRep(worldFromBody(r, p, y));
        EXPECT_LT((rep - worldFromBody(r, -p, -y)).norm(), 1e-15) << r << " " << p << " " << y;
      }
  // A known one by hand: yaw +90 deg in the paper (z down: x turns to +y, the right) is yaw
  // -90 deg about REP's z up, and still sends forward to the vehicle's right, now -y.
  const Eigen::Matrix3d rep = rotationToRep(rotZ(M_PI / 2));
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  EXPECT_LT((rep - expected).norm(), 1e-15);
  EXPECT_LT((rep * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  // Conjugation is a change of frame: it commutes with products and keeps rotations
  // rotations.
  const Eigen::Matrix3d a = worldFromBody(0.2, 0.1, -0.5), b = worldFromBody(-0.1, 0.4, 1.0);
  EXPECT_LT((rotationToRep(a * b) - rotationToRep(a) * rotationToRep(b)).norm(), 1e-15);
  EXPECT_NEAR(rotationToRep(a).determinant(), 1.0, 1e-15);
}

TEST(FrameConventions, CovarianceFollowsTheVectorMap) {
  // Cov(S x) = S Cov(x) S: variances unchanged, cross terms with exactly one of y, z flip.
  Eigen::Matrix3d p;
  p << 4, 1, 2, 1, 9, 3, 2, 3, 16;
  const Eigen::Matrix3d q = covarianceToRep(p);
  Eigen::Matrix3d expected;
  expected << 4, -1, -2, -1, 9, 3, -2, 3, 16;
  EXPECT_EQ(q, expected);
  EXPECT_EQ(covarianceToPaper(q), p);
  // The same as the sample covariance of mapped samples.
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Matrix3d l = p.llt().matrixL();
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = vectorToRep(l * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
    sum += x * x.transpose();
  }
  EXPECT_LT(((sum / n) - expected).cwiseAbs().maxCoeff(), 0.5);  // ~3 sigma of the estimate
}

TEST(FrameConventions, EulerInverseRoundTrip) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double r = M_PI * u(rng), p = 0.5 * M_PI * 0.999 * u(rng), y = M_PI * u(rng);
    const Eigen::Vector3d a = eulerFromWorldFromBody(worldFromBody(r, p, y));
    EXPECT_NEAR(a.x(), r, 1e-12) << r << " " << p << " " << y;
    EXPECT_NEAR(a.y(), p, 1e-12);
    EXPECT_NEAR(a.z(), y, 1e-12);
  }
  // Ranges: pitch in [-pi/2, pi/2]; a pitch past 90 deg comes back as the equivalent
  // (roll + pi, pi - pitch, yaw + pi), the same rotation.
  const Eigen::Matrix3d over = worldFromBody(0.1, 100 * kDeg, 0.2);
  const Eigen::Vector3d a = eulerFromWorldFromBody(over);
  EXPECT_NEAR(a.y(), 80 * kDeg, 1e-12);
  EXPECT_NEAR(a.x(), 0.1 - M_PI, 1e-12);
  EXPECT_NEAR(a.z(), 0.2 - M_PI, 1e-12);
  EXPECT_LT((worldFromBody(a.x(), a.y(), a.z()) - over).norm(), 1e-12);
}

TEST(FrameConventions, EulerInverseNearNinetyDegreesPitch) {
  // 1e-6 rad short of +-90 deg: pitch keeps full precision (atan2 of the third column;
  // asin(R02) would be off by ~1e-10 here), roll and yaw lose digits as rounding / cos(pitch).
  for (double sign : {1.0, -1.0}) {
    const double p = sign * (M_PI / 2 - 1e-6);
    const Eigen::Vector3d a = eulerFromWorldFromBody(worldFromBody(0.3, p, -0.4));
    EXPECT_NEAR(a.y(), p, 1e-15);
    EXPECT_NEAR(a.x(), 0.3, 1e-9);
    EXPECT_NEAR(a.z(), -0.4, 1e-9);
    // Through a quaternion (as an IMU message delivers it) the entries carry ~1e-16 of
    // rounding: roll and yaw within ~1e-16 / 1e-6 = 1e-10.
    const Eigen::Matrix3d q =
        Eigen::Quaterniond(worldFromBody(0.3, p, -0.4)).normalized().toRotationMatrix();
    const Eigen::Vector3d b = eulerFromWorldFromBody(q);
    EXPECT_NEAR(b.y(), p, 1e-12);
    EXPECT_NEAR(b.x(), 0.3, 1e-9);
    EXPECT_NEAR(b.z(), -0.4, 1e-9);
  }
}

TEST(FrameConventions, EulerInverseAtGimbalLockReturnsYawZeroAndTheSameRotation) {
  // At pitch +-90 deg only roll + yaw (at +90) or roll - yaw (at -90) is defined; the
  // inverse puts it all into roll, so the rotation is reproduced.
  for (double sign : {1.0, -1.0}) {
    const double r = 0.3, y = -0.5;
    const Eigen::Matrix3d m = worldFromBody(r, sign * M_PI / 2, y);
    const Eigen::Vector3d a = eulerFromWorldFromBody(m);
    EXPECT_NEAR(a.y(), sign * M_PI / 2, 1e-15);
    EXPECT_EQ(a.z(), 0.0);
    EXPECT_NEAR(a.x(), r + sign * y, 1e-12);
    EXPECT_LT((worldFromBody(a.x(), a.y(), a.z()) - m).norm(), 1e-12);
    // Within the 1e-8 rad band around +-90 deg too: the rotation to ~1e-8.
    const Eigen::Matrix3d near = worldFromBody(r, sign * (M_PI / 2 - 1e-9), y);
    const Eigen::Vector3d b = eulerFromWorldFromBody(near);
    EXPECT_EQ(b.z(), 0.0);
    EXPECT_LT((worldFromBody(b.x(), b.y(), b.z()) - near).norm(), 1e-8);
  }
  // A quaternion at the lock (rounded entries, not exact zeros) gives the same answer.
  const Eigen::Matrix3d q =
      Eigen::Quaterniond(worldFromBody(0.2, M_PI / 2, 0.1)).normalized().toRotationMatrix();
  const Eigen::Vector3d c = eulerFromWorldFromBody(q);
  EXPECT_NEAR(c.x(), 0.3, 1e-7);
  EXPECT_EQ(c.z(), 0.0);
}

TEST(FrameConventions, FlightAttitudesAgreeWithTheSimpleFormula) {
  // Within the flight envelope (+-80 deg) the result is the textbook (atan2(-R12, R22),
  // asin(R02), atan2(-R01, R00)) to rounding: replacing asin by atan2 changed nothing in flight.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d m = worldFromBody(0.6 * u(rng), 80 * kDeg * u(rng), M_PI * u(rng));
    const Eigen::Vector3d a = eulerFromWorldFromBody(m);
    EXPECT_NEAR(a.x(), std::atan2(-m(1, 2), m(2, 2)), 1e-15);
    EXPECT_NEAR(a.y(), std::asin(m(0, 2)), 1e-14);
    EXPECT_NEAR(a.z(), std::atan2(-m(0, 1), m(0, 0)), 1e-15);
  }
}

TEST(FrameConventions, TiltAndHeadingInvertsItsCompositionAndAgreesWithEq1AtHeadingZero) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> tilt(-0.7, 0.7), heading(-M_PI + 1e-6, M_PI - 1e-6);
  for (int i = 0; i < 200; ++i) {
    const double r = tilt(rng), p = tilt(rng), h = heading(rng);
    const Eigen::Vector3d back = tiltAndHeadingFromWorldFromBody(worldFromTiltAndHeading(r, p, h));
    EXPECT_NEAR(back.x(), r, 1e-12);
    EXPECT_NEAR(back.y(), p, 1e-12);
    EXPECT_NEAR(back.z(), h, 1e-12);
    // Heading 0: eq. 1 with yaw 0, so the two decompositions agree.
    const Eigen::Vector3d eq1 = eulerFromWorldFromBody(worldFromBody(r, p, 0.0));
    const Eigen::Vector3d th = tiltAndHeadingFromWorldFromBody(worldFromBody(r, p, 0.0));
    EXPECT_LT((eq1 - th).norm(), 1e-12);
  }
  // A 0.1 rad roll at a 90 deg heading is a roll, not a pitch (eq. 1's inverse swaps them).
  const Eigen::Matrix3d rolled_at_90 = rotZ(M_PI / 2) * rotX(0.1);
  EXPECT_NEAR(tiltAndHeadingFromWorldFromBody(rolled_at_90).x(), 0.1, 1e-12);
  EXPECT_NEAR(tiltAndHeadingFromWorldFromBody(rolled_at_90).y(), 0.0, 1e-12);
  EXPECT_GT(std::abs(eulerFromWorldFromBody(rolled_at_90).y()), 0.09);
}
