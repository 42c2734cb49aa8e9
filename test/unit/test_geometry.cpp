// Core geometry (eq. 1-9): frames, Plucker projection, the (alpha, beta) line form, the
// cylinder silhouette and the analytic line Jacobian.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <random>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"
#include "pole_quad/geometry/lens_model.h"
#include "pole_quad/geometry/plucker_line.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/geometry/rotations.h"

using namespace pole_quad::geometry;

namespace {

CameraPose poseAt(double x, double y, double z, double roll, double pitch, double yaw) {
  CameraPose p;
  p.position_m = Eigen::Vector3d(x, y, z);
  p.world_from_camera = worldFromCamera(roll, pitch, yaw);
  return p;
}

ImageLine toAlphaBeta(const Eigen::Vector3d& l, double v0) {
  ImageLine out;
  EXPECT_TRUE(imageLineFromHomogeneous(l, v0, &out));
  return out;
}

}  // namespace

TEST(Rotations, CameraMountPointsOpticalAxisForwardAndImageRowsDown) {
  const Eigen::Matrix3d brc = bodyFromCamera();
  EXPECT_TRUE(brc.isApprox(rotY(M_PI / 2) * rotZ(M_PI / 2), 1e-12));  // eq. 2
  EXPECT_TRUE((brc * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((brc * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((brc * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d r = worldFromBody(0.3, -0.2, 1.1);
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(Rotations, DerivativesMatchCentralDifferences) {
  const double a = 0.37, h = 1e-6;
  EXPECT_TRUE(rotXDerivative(a).isApprox((rotX(a + h) - rotX(a - h)) / (2 * h), 1e-8));
  EXPECT_TRUE(rotYDerivative(a).isApprox((rotY(a + h) - rotY(a - h)) / (2 * h), 1e-8));
}

TEST(Rotations, EulerRatesIdentityWhenLevelAndCouplingWhenBanked) {
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  EXPECT_TRUE(eulerRatesFromBodyRates(0, 0, w).isApprox(w));
  // Banked 90 deg in roll, a body-z rate turns into pitch rate (eq. 4, row 2: -sin(roll)).
  const Eigen::Vector3d banked = eulerRatesFromBodyRates(M_PI / 2, 0, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(banked[1], -1.0, 1e-12);
  // The inverse map (the simulators' gyro model) undoes it at a general attitude.
  const Eigen::Vector3d w2(0.3, -0.1, 0.2);
  EXPECT_TRUE(bodyRatesFromEulerRates(0.2, -0.3, eulerRatesFromBodyRates(0.2, -0.3, w2))
                  .isApprox(w2, 1e-12));
}

TEST(CameraModel, DefaultsAreAValid320x240Camera) {
  CameraIntrinsics c;
  EXPECT_TRUE(c.valid());
  EXPECT_EQ(c.width, 320);
  EXPECT_NEAR(2 * std::atan(c.width / (2 * c.fx)) * 180 / M_PI, 61.3, 0.5);
  c.fx = -1;
  EXPECT_FALSE(c.valid());
  const CameraIntrinsics big = CameraIntrinsics().scaled(640, 480);
  EXPECT_DOUBLE_EQ(big.fx, 540.0);
  EXPECT_DOUBLE_EQ(big.v0, 240.0);
}

TEST(Plucker, MatrixProjectionOfEq7EqualsVectorForm) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const CameraIntrinsics cam;
  for (int i = 0; i < 200; ++i) {
    const CameraPose pose = poseAt(-1.2 + 0.3 * u(rng), 0.4 * u(rng), -1 + 0.3 * u(rng),
                                   0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    const Eigen::Vector3d a(0.3 * u(rng), 0.3 * u(rng), 0.5 * u(rng));
    const Eigen::Vector3d b = a + Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 1.0);
    const Eigen::Vector3d l7 =
        projectPluckerMatrix(cameraMatrix(cam, pose), PluckerLine::matrixFromPoints(a, b));
    const Eigen::Vector3d lv = projectPluckerLine(cam, pose, PluckerLine::fromPoints(a, b));
    const ImageLine p7 = toAlphaBeta(l7, cam.v0), pv = toAlphaBeta(lv, cam.v0);
    EXPECT_NEAR(p7.alpha, pv.alpha, 1e-9);
    EXPECT_NEAR(p7.beta, pv.beta, 1e-7);
    // Both points of the line project onto it (eq. 8).
    Eigen::Vector2d pa, pb;
    ASSERT_TRUE(projectPoint(cam, pose, a, &pa));
    ASSERT_TRUE(projectPoint(cam, pose, b, &pb));
    EXPECT_NEAR(pv.columnAt(pa.y(), cam.v0), pa.x(), 1e-7);
    EXPECT_NEAR(pv.columnAt(pb.y(), cam.v0), pb.x(), 1e-7);
  }
}

TEST(ImageLine, RoundTripAndHorizontalLineRejected) {
  const ImageLine l{0.2, 143.5};
  ImageLine back;
  ASSERT_TRUE(imageLineFromHomogeneous(-3.0 * l.homogeneous(120.0), 120.0, &back));
  EXPECT_NEAR(back.alpha, 0.2, 1e-12);
  EXPECT_NEAR(back.beta, 143.5, 1e-12);
  EXPECT_FALSE(imageLineFromHomogeneous(Eigen::Vector3d(0, 1, -50), 120.0, &back));
  EXPECT_FALSE(imageLineFromHomogeneous(Eigen::Vector3d(NAN, 1, -50), 120.0, &back));
}

TEST(PoleModel, SilhouetteIsTangentAndDiffersFromFixedLinesByAThirtiethOfAPixel) {
  PoleParams pole;  // 0.15 m
  const double r = 0.5 * pole.diameter_m;
  std::array<PluckerLine, 2> lines;
  ASSERT_TRUE(poleEdgeLines(pole, -1.2, 0.3, &lines));
  for (const auto& l : lines) {
    // Closest point of the generator to the axis is at radius r, and the viewing ray
    // from the camera to it is perpendicular to the radius there.
    const Eigen::Vector3d p = l.direction.cross(l.moment) / l.direction.squaredNorm();
    EXPECT_NEAR(p.head<2>().norm(), r, 1e-12);
    EXPECT_NEAR((p.head<2>() - Eigen::Vector2d(-1.2, 0.3)).dot(p.head<2>()), 0.0, 1e-12);
  }
  const CameraIntrinsics cam;
  PoleView exact, fixed;
  ASSERT_TRUE(projectPoleEdges(cam, pole, -1.2, 0, 0, 0, 0, &exact));
  pole.edge_model = EdgeModel::kFixedSideLines;
  ASSERT_TRUE(projectPoleEdges(cam, pole, -1.2, 0, 0, 0, 0, &fixed));
  // Right edge at u0 + fx tan(asin(r/d)) vs u0 + fx r/d.
  const double expected = cam.fx * (std::tan(std::asin(r / 1.2)) - r / 1.2);
  EXPECT_NEAR(exact.lines[1].beta - fixed.lines[1].beta, expected, 1e-9);
  EXPECT_NEAR(expected, 0.033, 0.002);
  EXPECT_NEAR(fixed.lines[0].beta - fixed.lines[1].beta + exact.lines[1].beta - exact.lines[0].beta,
              2 * expected, 1e-9);
  EXPECT_LT(exact.lines[0].beta, exact.lines[1].beta);  // index 0 is the left edge
  // Pole width in the image at 1.2 m: about 34 px.
  EXPECT_NEAR(exact.lines[1].beta - exact.lines[0].beta, 33.8, 0.2);
}

TEST(PoleModel, NoSilhouetteFromInsideThePoleOrForBadDiameter) {
  PoleParams pole;
  std::array<EdgePlane, 2> planes;
  EXPECT_FALSE(poleEdgePlanes(pole, 0.05, 0.0, &planes));
  pole.diameter_m = 0.0;
  EXPECT_FALSE(poleEdgePlanes(pole, -1.2, 0.0, &planes));
  pole.diameter_m = -0.1;
  EXPECT_FALSE(poleEdgePlanes(pole, -1.2, 0.0, &planes));
  PoleView view;
  EXPECT_FALSE(projectPoleEdges(CameraIntrinsics(), PoleParams(), NAN, 0, 0, 0, 0, &view));
  // Facing away from the pole: edges behind the camera give no view.
  EXPECT_FALSE(projectPoleEdges(CameraIntrinsics(), PoleParams(), -1.2, 0, 0, 0, M_PI / 2, &view));
}

TEST(PoleProjection, AgreesWithPluckerProjectionOfTheEdgeLines) {
  const CameraIntrinsics cam;
  for (EdgeModel m : {EdgeModel::kExactSilhouette, EdgeModel::kFixedSideLines}) {
    PoleParams pole;
    pole.edge_model = m;
    const double x = -1.1, y = 0.2, roll = 0.1, pitch = -0.08, yaw = 0.05;
    PoleView view;
    ASSERT_TRUE(projectPoleEdges(cam, pole, x, y, roll, pitch, yaw, &view));
    std::array<PluckerLine, 2> lines;
    ASSERT_TRUE(poleEdgeLines(pole, x, y, &lines));
    for (int i = 0; i < 2; ++i) {
      const ImageLine l = toAlphaBeta(
          projectPluckerLine(cam, poseAt(x, y, -1.0, roll, pitch, yaw), lines[i]), cam.v0);
      EXPECT_NEAR(view.lines[i].alpha, l.alpha, 1e-10);
      EXPECT_NEAR(view.lines[i].beta, l.beta, 1e-8);
    }
  }
}

TEST(PoleProjection, AnalyticJacobianMatchesCentralDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const CameraIntrinsics cam;
  for (EdgeModel m : {EdgeModel::kExactSilhouette, EdgeModel::kFixedSideLines}) {
    PoleParams pole;
    pole.edge_model = m;
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::Vector4d s(-1.2 + 0.4 * u(rng), 0.3 * u(rng), 0.25 * u(rng), 0.25 * u(rng));
      const double yaw = 0.1 * u(rng);
      PoleView view;
      ASSERT_TRUE(projectPoleEdges(cam, pole, s[0], s[1], s[2], s[3], yaw, &view));
      Eigen::Matrix4d numeric;
      const double h = 1e-6;
      for (int j = 0; j < 4; ++j) {
        Eigen::Vector4d sp = s, sm = s;
        sp[j] += h;
        sm[j] -= h;
        PoleView vp, vm;
        ASSERT_TRUE(projectPoleEdges(cam, pole, sp[0], sp[1], sp[2], sp[3], yaw, &vp));
        ASSERT_TRUE(projectPoleEdges(cam, pole, sm[0], sm[1], sm[2], sm[3], yaw, &vm));
        for (int i = 0; i < 2; ++i) {
          numeric(2 * i, j) = (vp.lines[i].alpha - vm.lines[i].alpha) / (2 * h);
          numeric(2 * i + 1, j) = (vp.lines[i].beta - vm.lines[i].beta) / (2 * h);
        }
      }
      // Relative to the column scale: beta derivatives reach ~1e3 px/m.
      for (int r = 0; r < 4; ++r) {
        const double scale = std::max(1.0, numeric.row(r).cwiseAbs().maxCoeff());
        EXPECT_LT((view.jacobian.row(r) - numeric.row(r)).cwiseAbs().maxCoeff() / scale, 1e-6)
            << "row " << r << "\nanalytic " << view.jacobian.row(r) << "\nnumeric "
            << numeric.row(r);
      }
    }
  }
}

// The lens model against OpenCV's own plumb_bob implementation (projectPoints forward,
// undistortPoints backward), on a PS3-Eye-like wide lens with all five coefficients.
TEST(LensModel, MatchesOpenCvBothWaysAndRoundTripsToAMicroPixel) {
  CameraIntrinsics c;
  c.distortion.k1 = -0.3;
  c.distortion.k2 = 0.08;
  c.distortion.p1 = 0.001;
  c.distortion.p2 = -0.0015;
  c.distortion.k3 = 0.0;
  const cv::Matx33d k(c.fx, 0, c.u0, 0, c.fy, c.v0, 0, 0, 1);
  const cv::Vec<double, 5> d(c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2,
                             c.distortion.k3);
  double worst_forward = 0, worst_back = 0, worst_cv = 0;
  for (int v = 0; v < c.height; v += 7) {
    for (int u = 0; u < c.width; u += 9) {
      // Forward: an ideal pixel through OpenCV's projection of its normalised ray.
      const std::vector<cv::Point3d> ray{cv::Point3d((u - c.u0) / c.fx, (v - c.v0) / c.fy, 1.0)};
      std::vector<cv::Point2d> projected;
      cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, projected);
      const Eigen::Vector2d dp = distortPixel(c, Eigen::Vector2d(u, v));
      worst_forward =
          std::max(worst_forward, (dp - Eigen::Vector2d(projected[0].x, projected[0].y)).norm());
      // Backward: the distorted pixel (u, v) with ours and with undistortPoints (P = K).
      Eigen::Vector2d ideal;
      ASSERT_TRUE(undistortPixel(c, Eigen::Vector2d(u, v), &ideal)) << u << "," << v;
      worst_back = std::max(worst_back, (distortPixel(c, ideal) - Eigen::Vector2d(u, v)).norm());
      std::vector<cv::Point2d> in{cv::Point2d(u, v)}, out;
      cv::undistortPoints(in, out, k, d, cv::noArray(), k,
                          cv::TermCriteria(cv::TermCriteria::COUNT, 100, 0));
      worst_cv = std::max(worst_cv, (ideal - Eigen::Vector2d(out[0].x, out[0].y)).norm());
    }
  }
  EXPECT_LT(worst_forward, 1e-9);
  EXPECT_LT(worst_back, 1e-6);
  EXPECT_LT(worst_cv, 1e-3);  // OpenCV's fixed-point iteration converges more slowly
  // How much a pole edge at the image border bends: the point (5, 0) moves by pixels.
  Eigen::Vector2d corner;
  ASSERT_TRUE(undistortPixel(c, Eigen::Vector2d(5, 0), &corner));
  EXPECT_GT((corner - Eigen::Vector2d(5, 0)).norm(), 10.0);
}

// k1 = -0.3 alone at 320x240, fx = 270: the far corners lie beyond the model's fold (no ideal
// point maps there), which must be refused, not answered with the wrong root.
TEST(LensModel, StrongBarrelCornersBeyondTheFoldAreRefusedAndEdgesAreNot) {
  CameraIntrinsics c;
  c.distortion.k1 = -0.3;
  Eigen::Vector2d q(-1, -1);
  EXPECT_FALSE(undistortPixel(c, Eigen::Vector2d(0, 0), &q));
  EXPECT_EQ(q, Eigen::Vector2d(-1, -1));                        // unchanged
  ASSERT_TRUE(undistortPixel(c, Eigen::Vector2d(0, 120), &q));  // the left edge's middle
  EXPECT_NEAR(q.y(), 120.0, 1e-9);
  EXPECT_LT(q.x(), -20.0);  // 26 px further out than it appears
  EXPECT_NEAR(distortPixel(c, q).x(), 0.0, 1e-6);
  // No distortion: the identity, bit for bit.
  const CameraIntrinsics ideal;
  ASSERT_TRUE(undistortPixel(ideal, Eigen::Vector2d(3.25, 7.5), &q));
  EXPECT_EQ(q, Eigen::Vector2d(3.25, 7.5));
}

// The bootstrap's lines are found in the distorted image; the straight ideal line through the
// undistorted points of a straight ideal edge is recovered from its distorted chord.
TEST(LensModel, LineThroughDistortedCurveRecoversTheIdealLine) {
  CameraIntrinsics c;
  c.distortion.k1 = -0.3;
  ImageLine truth;
  truth.alpha = 0.05;
  truth.beta = 40.0;  // near the left border, where the curve bends most
  const std::vector<Eigen::Vector2d> curve = distortedLinePoints(c, truth);
  // The chord the Hough transform sees: through the curve's points at rows 0 and 239.
  Eigen::Vector2d top = curve.front(), bottom = curve.back();
  for (const auto& p : curve) {
    if (std::abs(p.y() - 0.0) < std::abs(top.y() - 0.0)) top = p;
    if (std::abs(p.y() - 239.0) < std::abs(bottom.y() - 239.0)) bottom = p;
  }
  ImageLine chord;
  ASSERT_TRUE(imageLineFromHomogeneous(
      Eigen::Vector3d(top.x(), top.y(), 1).cross(Eigen::Vector3d(bottom.x(), bottom.y(), 1)), c.v0,
      &chord));
  ImageLine back;
  ASSERT_TRUE(undistortLine(c, chord, &back));
  // The chord is not the ideal line by many pixels; its undistortion is a seed well inside the
  // tracker's +-12 px search (the chord's own bend from the curve stays in it).
  std::printf("chord beta error %.2f px, undistorted %.2f px\n", chord.beta - truth.beta,
              back.beta - truth.beta);
  EXPECT_GT(std::abs(chord.beta - truth.beta), 10.0);
  EXPECT_LT(std::abs(back.beta - truth.beta), 8.0);
  EXPECT_LT(std::abs(back.alpha - truth.alpha), 0.05);
}

TEST(LensModel, CameraFromCalibrationAcceptsPlumbBobAndRefusesTheRest) {
  const double k[9] = {300, 0, 158, 0, 301, 121, 0, 0, 1};
  CameraIntrinsics c;
  EXPECT_EQ(cameraFromCalibration(k, {-0.3, 0.1, 0.001, 0.002, 0.0}, "plumb_bob", 320, 240, &c),
            "");
  EXPECT_DOUBLE_EQ(c.fx, 300);
  EXPECT_DOUBLE_EQ(c.fy, 301);
  EXPECT_DOUBLE_EQ(c.u0, 158);
  EXPECT_DOUBLE_EQ(c.v0, 121);
  EXPECT_DOUBLE_EQ(c.distortion.k1, -0.3);
  EXPECT_DOUBLE_EQ(c.distortion.p2, 0.002);
  EXPECT_EQ(cameraFromCalibration(k, {}, "", 320, 240, &c), "");
  EXPECT_FALSE(c.distortion.any());
  // Refusals leave the camera as it was.
  c.fx = 123;
  EXPECT_NE(
      cameraFromCalibration(k, {0.1, 0, 0, 0, 0, 0, 0, 0}, "rational_polynomial", 320, 240, &c),
      "");
  EXPECT_NE(cameraFromCalibration(k, {0.1, 0.0}, "plumb_bob", 320, 240, &c), "");
  const double zero_f[9] = {0, 0, 158, 0, 301, 121, 0, 0, 1};
  EXPECT_NE(cameraFromCalibration(zero_f, {}, "plumb_bob", 320, 240, &c), "");
  EXPECT_NE(cameraFromCalibration(k, {NAN, 0, 0, 0, 0}, "plumb_bob", 320, 240, &c), "");
  EXPECT_DOUBLE_EQ(c.fx, 123);
}
