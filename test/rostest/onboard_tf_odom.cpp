// onboard_tf_odom.test: with ~tf_mode odom_child the horizontal EKF hangs the pole frame under
// another source's odom (odom -> pole) instead of parenting base_link, so that the stack
// coexists with an autopilot's or a VIO's odom -> base_link; without that source's transform it
// broadcasts nothing and counts it.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Imu.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>

#include "pole_quad/PoleLines.h"
#include "ros_test_helpers.h"

namespace {

class EkfInputs {
 public:
  EkfInputs() {
    lines_pub_ = nh_.advertise<pole_quad::PoleLines>("/pole/lines", 10);
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>("/mikrokopter/imu", 10);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 1);
    odom_sub_ = nh_.subscribe("/estimation/horizontal/odometry", 100, &EkfInputs::odometry, this);
    tf_sub_ = nh_.subscribe("/tf", 100, &EkfInputs::tf, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 50, &EkfInputs::diagnostics, this);
  }

  bool connected(double timeout_s) {
    return ros_test::waitFor(timeout_s, [this] {
      return lines_pub_.getNumSubscribers() > 0 && imu_pub_.getNumSubscribers() > 0 &&
             info_pub_.getNumSubscribers() > 0 && odom_sub_.getNumPublishers() > 0;
    });
  }

  // 100 Hz: camera_info, a level IMU sample (the paper's FRD: at rest (0, 0, -g)) and the
  // edges seen from W (-1.2, 0.1), each stamped now.
  void stream(double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      const ros::Time stamp = ros::Time::now();
      sensor_msgs::CameraInfo info = ros_test::nominalCameraInfo();
      info.header.stamp = stamp;
      info.header.frame_id = "camera_optical";
      info_pub_.publish(info);
      sensor_msgs::Imu imu;
      imu.header.stamp = stamp;
      imu.header.frame_id = "mk_body_frd";
      imu.orientation.w = 1.0;
      imu.linear_acceleration.z = -9.81;
      imu_pub_.publish(imu);
      pole_quad::PoleLines lines;
      if (ros_test::poleLinesSeenFrom(-1.2, 0.1, stamp, &lines)) lines_pub_.publish(lines);
      ros::WallDuration(0.01).sleep();
    }
    ros::WallDuration(0.2).sleep();  // the last messages arrive
  }

  nav_msgs::Odometry lastOdometry() {
    std::lock_guard<std::mutex> l(mutex_);
    return last_odom_;
  }
  int odometries() {
    std::lock_guard<std::mutex> l(mutex_);
    return odometries_;
  }
  // Transforms on /tf sent by the EKF, by child frame.
  int poleTransforms() {
    std::lock_guard<std::mutex> l(mutex_);
    return pole_tfs_;
  }
  int baseTransforms() {
    std::lock_guard<std::mutex> l(mutex_);
    return base_tfs_;
  }
  std::string poleParent() {
    std::lock_guard<std::mutex> l(mutex_);
    return pole_parent_;
  }
  std::string diagnostic(const std::string& key) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& s : diagnostics_) {
      if (s.first.find("horizontal_ekf") == std::string::npos) continue;
      const auto v = s.second.find(key);
      if (v != s.second.end()) return v->second;
    }
    return "";
  }

 private:
  void odometry(const nav_msgs::Odometry& m) {
    std::lock_guard<std::mutex> l(mutex_);
    last_odom_ = m;
    ++odometries_;
  }
  void tf(const tf2_msgs::TFMessage& m) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& t : m.transforms) {
      if (t.child_frame_id == "pole") {
        ++pole_tfs_;
        pole_parent_ = t.header.frame_id;
      }
      if (t.child_frame_id == "base_link") ++base_tfs_;
    }
  }
  void diagnostics(const diagnostic_msgs::DiagnosticArray& a) {
    std::lock_guard<std::mutex> l(mutex_);
    ros_test::storeDiagnostics(a, &diagnostics_);
  }

  ros::NodeHandle nh_;
  ros::Publisher lines_pub_, imu_pub_, info_pub_;
  ros::Subscriber odom_sub_, tf_sub_, diag_sub_;
  std::mutex mutex_;
  nav_msgs::Odometry last_odom_;
  int odometries_ = 0, pole_tfs_ = 0, base_tfs_ = 0;
  std::string pole_parent_;
  ros_test::Diagnostics diagnostics_;
};

TEST(OnboardTfOdom, ThePoleFrameHangsUnderTheOtherSourcesOdom) {
  ros::AsyncSpinner spinner(1);
  spinner.start();
  EkfInputs in;
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(in.connected(20.0));

  // No odom -> base_link yet: estimates, but no pole frame, each counted.
  in.stream(2.0);
  ASSERT_GT(in.odometries(), 50);
  EXPECT_EQ(in.poleTransforms(), 0);
  EXPECT_EQ(in.baseTransforms(), 0);
  ASSERT_TRUE(
      ros_test::waitFor(3.0, [&] { return !in.diagnostic("tf_odom_unavailable").empty(); }));
  EXPECT_GT(std::atoi(in.diagnostic("tf_odom_unavailable").c_str()), 50);

  // The other source: the vehicle 3 m east and 1 m north of where the autopilot started, 0.8 m
  // up, heading 0.4 rad (static: valid at every stamp).
  tf2_ros::StaticTransformBroadcaster source;
  geometry_msgs::TransformStamped odom_base;
  odom_base.header.stamp = ros::Time::now();
  odom_base.header.frame_id = "odom";
  odom_base.child_frame_id = "base_link";
  odom_base.transform.translation.x = 3.0;
  odom_base.transform.translation.y = 1.0;
  odom_base.transform.translation.z = 0.8;
  odom_base.transform.rotation.z = std::sin(0.2);
  odom_base.transform.rotation.w = std::cos(0.2);
  source.sendTransform(odom_base);
  ros::WallDuration(0.5).sleep();
  in.stream(3.0);

  EXPECT_GT(in.poleTransforms(), 100);
  EXPECT_EQ(in.poleParent(), "odom");
  EXPECT_EQ(in.baseTransforms(), 0) << "base_link must keep odom as its only parent";

  // pole -> base_link through odom is the EKF's own estimate at its stamp.
  const nav_msgs::Odometry o = in.lastOdometry();
  ASSERT_EQ(o.header.frame_id, "pole");
  ASSERT_EQ(o.child_frame_id, "base_link");
  std::string error;
  ASSERT_TRUE(buffer.canTransform("pole", "base_link", o.header.stamp, ros::Duration(2.0), &error))
      << error;
  const geometry_msgs::TransformStamped t =
      buffer.lookupTransform("pole", "base_link", o.header.stamp);
  // Double rounding through two transform products.
  EXPECT_NEAR(t.transform.translation.x, o.pose.pose.position.x, 1e-9);
  EXPECT_NEAR(t.transform.translation.y, o.pose.pose.position.y, 1e-9);
  EXPECT_NEAR(t.transform.translation.z, o.pose.pose.position.z, 1e-9);
  const double dot = t.transform.rotation.w * o.pose.pose.orientation.w +
                     t.transform.rotation.x * o.pose.pose.orientation.x +
                     t.transform.rotation.y * o.pose.pose.orientation.y +
                     t.transform.rotation.z * o.pose.pose.orientation.z;
  EXPECT_NEAR(std::abs(dot), 1.0, 1e-9);
  // ... and the estimate is the scene's: 1.2 m before the pole (REP-103 x = W x).
  EXPECT_NEAR(o.pose.pose.position.x, -1.2, 0.05);
  EXPECT_NEAR(o.pose.pose.position.y, -0.1, 0.05);
}

}  // namespace

int main(int argc, char** argv) { return ros_test::runAllTests(argc, argv, "onboard_tf_odom"); }
