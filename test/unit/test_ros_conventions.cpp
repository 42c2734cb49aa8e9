// The frame conversion between the paper's z-down W/B and REP-103's z-up frames
// (src/ros_adapters/ros_conventions.h): S = Rx(pi), the IMU message in both
// conventions, Odometry and tf from a paper-frame state, and refused malformed messages.
#include <gtest/gtest.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <cmath>
#include <limits>
#include <random>

#include "pole_quad/geometry/rotations.h"
#include "ros_adapters/ros_conventions.h"

namespace rc = pole_quad::ros_conventions;
namespace geo = pole_quad::geometry;

namespace {

sensor_msgs::Imu imuMsg(const Eigen::Matrix3d& r, const Eigen::Vector3d& w,
                        const Eigen::Vector3d& f) {
  sensor_msgs::Imu m;
  m.header.stamp = ros::Time(12.5);
  const Eigen::Quaterniond q(r);
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  m.angular_velocity.x = w.x();
  m.angular_velocity.y = w.y();
  m.angular_velocity.z = w.z();
  m.linear_acceleration.x = f.x();
  m.linear_acceleration.y = f.y();
  m.linear_acceleration.z = f.z();
  return m;
}

void rpyOf(const geometry_msgs::Quaternion& q, double* r, double* p, double* y) {
  tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(*r, *p, *y);
}

}  // namespace

TEST(RosConventions, SIsRotationByPiAboutXAndItsOwnInverse) {
  EXPECT_LT((rc::paperToRep() - geo::rotX(M_PI)).norm(), 1e-15);
  EXPECT_LT((rc::paperToRep() * rc::paperToRep() - Eigen::Matrix3d::Identity()).norm(),
            0.0 + 1e-15);
  EXPECT_DOUBLE_EQ(rc::paperToRep().determinant(), 1.0);
  // A hover 0.6 m above the ground (paper z = -0.6) is +0.6 m in the z-up pole frame; y flips.
  const Eigen::Vector3d p = rc::vectorToRep(Eigen::Vector3d(-1.2, 0.3, -0.6));
  EXPECT_DOUBLE_EQ(p.x(), -1.2);
  EXPECT_DOUBLE_EQ(p.y(), -0.3);
  EXPECT_DOUBLE_EQ(p.z(), 0.6);
}

TEST(RosConventions, RotationMapFlipsPitchAndYawKeepsRoll) {
  // S Rx(r) Ry(p) Rz(y) S = Rx(r) Ry(-p) Rz(-y).
  const double r = 0.1, p = -0.05, y = 0.7;
  const Eigen::Matrix3d rep = rc::rotationToRep(geo::worldFromBody(r, p, y));
  EXPECT_LT((rep - geo::rotX(r) * geo::rotY(-p) * geo::rotZ(-y)).norm(), 1e-12);
  // Single axes as tf2 reads them: paper pitch up (+) is FLU pitch -.
  double rr, pp, yy;
  rc::PaperPose pose;
  pose.attitude_rad = Eigen::Vector3d(0.0, 0.1, 0.0);
  nav_msgs::Odometry odom;
  rc::fillOdometry(pose, &odom);
  rpyOf(odom.pose.pose.orientation, &rr, &pp, &yy);
  EXPECT_NEAR(rr, 0.0, 1e-12);
  EXPECT_NEAR(pp, -0.1, 1e-12);
  EXPECT_NEAR(yy, 0.0, 1e-12);
  pose.attitude_rad = Eigen::Vector3d(0.2, 0.0, 0.0);
  rc::fillOdometry(pose, &odom);
  rpyOf(odom.pose.pose.orientation, &rr, &pp, &yy);
  EXPECT_NEAR(rr, 0.2, 1e-12);
}

TEST(RosConventions, EulerInverseOfEq1) {
  for (double r : {-0.4, 0.0, 0.3}) {
    for (double p : {-0.5, 0.0, 0.2}) {
      for (double y : {-3.0, -0.1, 0.0, 1.0, 3.1}) {
        const Eigen::Vector3d a = rc::eulerFromWorldFromBody(geo::worldFromBody(r, p, y));
        EXPECT_NEAR(a.x(), r, 1e-12);
        EXPECT_NEAR(a.y(), p, 1e-12);
        EXPECT_NEAR(a.z(), y, 1e-12);
      }
    }
  }
}

TEST(RosConventions, ImuInPaperFrdIsTakenAsIs) {
  const Eigen::Vector3d w(0.01, -0.02, 0.03), f(0.5, -0.2, -9.7);
  const sensor_msgs::Imu m = imuMsg(geo::worldFromBody(0.05, -0.03, 0.4), w, f);
  pole_quad::estimation::ImuSample s;
  ASSERT_TRUE(rc::imuSampleFromMsg(m, rc::ImuFrame::kPaperFrd, &s));
  EXPECT_DOUBLE_EQ(s.stamp_s, 12.5);
  EXPECT_NEAR(s.attitude_rad.x(), 0.05, 1e-12);
  EXPECT_NEAR(s.attitude_rad.y(), -0.03, 1e-12);
  EXPECT_NEAR(s.attitude_rad.z(), 0.4, 1e-12);
  EXPECT_LT((s.body_rates_radps - w).norm(), 1e-15);
  EXPECT_LT((s.specific_force_mps2 - f).norm(), 1e-15);
}

TEST(RosConventions, ImuInRep103FluGivesTheSamePaperSample) {
  // Level at rest a REP-103 IMU reads +g up; the paper's specific force is (0, 0, -g).
  const double r = -0.08, p = 0.12, y = 0.0;
  const Eigen::Vector3d w_frd(0.1, 0.2, -0.3);
  const Eigen::Vector3d f_frd(9.81 * std::sin(p), -9.81 * std::sin(r) * std::cos(p),
                              -9.81 * std::cos(r) * std::cos(p));
  const sensor_msgs::Imu flu = imuMsg(rc::rotationToRep(geo::worldFromBody(r, p, y)),
                                      rc::vectorToRep(w_frd), rc::vectorToRep(f_frd));
  EXPECT_GT(flu.linear_acceleration.z, 9.0);
  pole_quad::estimation::ImuSample s;
  ASSERT_TRUE(rc::imuSampleFromMsg(flu, rc::ImuFrame::kRep103Flu, &s));
  EXPECT_NEAR(s.attitude_rad.x(), r, 1e-12);
  EXPECT_NEAR(s.attitude_rad.y(), p, 1e-12);
  EXPECT_NEAR(s.attitude_rad.z(), y, 1e-12);
  EXPECT_LT((s.body_rates_radps - w_frd).norm(), 1e-12);
  EXPECT_LT((s.specific_force_mps2 - f_frd).norm(), 1e-12);
}

TEST(RosConventions, Rep103ImuTiltIsRelativeToTheHeadingAtEveryHeading) {
  // An autopilot's IMU in ENU/FLU at headings 0, 90, 180 and -135 deg, built as a ROS user builds
  // it (tf2's setRPY: Rz(yaw) Ry(pitch) Rx(roll) in the z-up frames). The filters need the tilt
  // relative to the heading, in the paper's signs (roll kept, pitch and yaw flipped). A single-axis
  // tilt is exact in any Euler order; a combined one differs from setRPY's by the order of the two
  // tilts (second order: |roll * pitch| / 2 at most), and reproduces our own composition exactly.
  const double headings_deg[] = {0.0, 90.0, 180.0, -135.0};
  const double tilts[][2] = {{0.1, 0.0}, {0.0, 0.1}, {-0.08, 0.12}, {0.15, -0.05}};
  for (double h_deg : headings_deg) {
    const double h = h_deg * M_PI / 180.0;
    for (const auto& t : tilts) {
      const double roll = t[0], pitch = t[1];
      SCOPED_TRACE("heading " + std::to_string(h_deg) + " deg, roll " + std::to_string(roll) +
                   ", pitch " + std::to_string(pitch));
      const Eigen::Matrix3d enu_from_flu = (Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()) *
                                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                               .toRotationMatrix();
      // At rest the accelerometer reads +g along the world's up, in the body.
      const Eigen::Vector3d f_flu = enu_from_flu.transpose() * Eigen::Vector3d(0, 0, 9.81);
      const sensor_msgs::Imu m = imuMsg(enu_from_flu, Eigen::Vector3d::Zero(), f_flu);
      pole_quad::estimation::ImuSample s;
      ASSERT_TRUE(rc::imuSampleFromMsg(m, rc::ImuFrame::kRep103Flu, &s));
      const double order_error = std::abs(roll * pitch) / 2 + 1e-12;
      EXPECT_NEAR(s.attitude_rad.x(), roll, order_error);
      EXPECT_NEAR(s.attitude_rad.y(), -pitch, order_error);
      // The heading of the two orders differs by about roll * pitch.
      EXPECT_NEAR(std::remainder(s.attitude_rad.z() + h, 2 * M_PI), 0.0, 1.05 * 2 * order_error);
      // The specific force is heading-free: the same as a heading-0 vehicle with this tilt.
      const Eigen::Vector3d f_expected =
          geo::worldFromBody(s.attitude_rad.x(), s.attitude_rad.y(), 0.0).transpose() *
          Eigen::Vector3d(0, 0, -9.81);
      EXPECT_LT((s.specific_force_mps2 - f_expected).norm(), 1e-9);
      // Composed the way the adapter decomposes, the tilt comes back exactly.
      const Eigen::Matrix3d paper = geo::worldFromTiltAndHeading(roll, -pitch, -h);
      const sensor_msgs::Imu exact =
          imuMsg(rc::rotationToRep(paper), Eigen::Vector3d::Zero(),
                 rc::vectorToRep(paper.transpose() * Eigen::Vector3d(0, 0, -9.81)));
      ASSERT_TRUE(rc::imuSampleFromMsg(exact, rc::ImuFrame::kRep103Flu, &s));
      EXPECT_NEAR(s.attitude_rad.x(), roll, 1e-12);
      EXPECT_NEAR(s.attitude_rad.y(), -pitch, 1e-12);
    }
  }
}

TEST(RosConventions, MalformedImuIsRefusedAndLeavesTheSampleUntouched) {
  pole_quad::estimation::ImuSample s;
  s.stamp_s = 7.0;
  sensor_msgs::Imu zero_q =
      imuMsg(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  zero_q.orientation.w = 0.0;  // all-zero quaternion: "orientation unknown"
  EXPECT_FALSE(rc::imuSampleFromMsg(zero_q, rc::ImuFrame::kPaperFrd, &s));
  sensor_msgs::Imu nan_rate =
      imuMsg(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  nan_rate.angular_velocity.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(rc::imuSampleFromMsg(nan_rate, rc::ImuFrame::kPaperFrd, &s));
  sensor_msgs::Imu no_acc =
      imuMsg(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  no_acc.linear_acceleration_covariance[0] = -1.0;  // the bridge without accelerometers
  EXPECT_FALSE(rc::imuSampleFromMsg(no_acc, rc::ImuFrame::kPaperFrd, &s));
  EXPECT_DOUBLE_EQ(s.stamp_s, 7.0);
  rc::ImuFrame f = rc::ImuFrame::kPaperFrd;
  EXPECT_FALSE(rc::parseImuFrame("ned", &f));
  EXPECT_TRUE(rc::parseImuFrame("rep103_flu", &f));
  EXPECT_EQ(f, rc::ImuFrame::kRep103Flu);
}

TEST(RosConventions, OdometryAndTransformOfAHover) {
  rc::PaperPose p;
  p.position_m = Eigen::Vector3d(-1.2, 0.1, -0.6);
  p.velocity_mps = Eigen::Vector3d(0.2, 0.05, -0.1);  // paper: moving +x, +y (right), up
  p.attitude_rad = Eigen::Vector3d(0.0, 0.0, 0.0);
  p.position_cov = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
  p.position_cov(0, 1) = p.position_cov(1, 0) = 5e-5;
  nav_msgs::Odometry o;
  rc::fillOdometry(p, &o);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.z, 0.6);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.y, -0.1);
  // Level: base_link axes = pole axes; moving right in FRD is -y in FLU, up is +z.
  EXPECT_NEAR(o.twist.twist.linear.x, 0.2, 1e-12);
  EXPECT_NEAR(o.twist.twist.linear.y, -0.05, 1e-12);
  EXPECT_NEAR(o.twist.twist.linear.z, 0.1, 1e-12);
  EXPECT_NEAR(o.pose.covariance[1], -5e-5, 1e-18);  // xy correlation flips with y
  EXPECT_NEAR(o.pose.covariance[14], 9e-4, 1e-18);
  geometry_msgs::TransformStamped t;
  rc::fillTransform(p, &t);
  EXPECT_DOUBLE_EQ(t.transform.translation.z, 0.6);
  EXPECT_NEAR(t.transform.rotation.w, 1.0, 1e-12);
}

// ~tf_mode odom_child: odom -> pole joins another source's odom -> base_link and the filter's
// pole -> base_link. Checked with tf2's own transform algebra (an independent implementation):
// odom -> pole -> base_link must give back the source's odom -> base_link, at any pose.
TEST(RosConventions, ThePoleFrameUnderOdomReproducesTheOdomSourcesBaseLink) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const auto random = [&](const std::string& parent, const std::string& child) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time(12.5);
    t.header.frame_id = parent;
    t.child_frame_id = child;
    t.transform.translation.x = u(rng);
    t.transform.translation.y = u(rng);
    t.transform.translation.z = u(rng);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(u(rng), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(0.1 * u(rng), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(0.1 * u(rng), Eigen::Vector3d::UnitX());
    t.transform.rotation.w = q.w();
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    return t;
  };
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const geometry_msgs::TransformStamped odom_base = random("odom", "base_link");
    const geometry_msgs::TransformStamped pole_base = random("pole", "base_link");
    const geometry_msgs::TransformStamped odom_pole = rc::parentOfSibling(odom_base, pole_base);
    ASSERT_EQ(odom_pole.header.frame_id, "odom");
    ASSERT_EQ(odom_pole.child_frame_id, "pole");
    ASSERT_EQ(odom_pole.header.stamp, pole_base.header.stamp);
    tf2::Transform a, b, want;
    tf2::fromMsg(odom_pole.transform, a);
    tf2::fromMsg(pole_base.transform, b);
    tf2::fromMsg(odom_base.transform, want);
    const tf2::Transform got = a * b;
    worst = std::max(worst, (got.getOrigin() - want.getOrigin()).length());
    // The same rotation: q and -q are one.
    worst = std::max(worst, 1.0 - std::abs(got.getRotation().dot(want.getRotation())));
  }
  // Double rounding over a few products of magnitude-3 terms.
  EXPECT_LT(worst, 1e-12);
}
