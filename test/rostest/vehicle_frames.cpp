// vehicle_frames.test: every frame_id the stack stamps (the bridge's IMU and sonar, the camera,
// the estimate's z-down frame) is connected to base_link in one tf2 buffer, with the camera's
// optical axis along the vehicle's forward axis; a calibration file with a cycle is refused at
// start (exit status 2, the problem named).
#include <geometry_msgs/Vector3Stamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <unistd.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>

#include "pole_quad/camera/camera_params.h"
#include "pole_quad/params/node_settings.h"
#include "ros_test_helpers.h"

TEST(VehicleFrames, EveryStampedFrameIsConnectedToBaseLink) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const pole_quad::params::BridgeNodeSettings bridge;
  const pole_quad::params::HorizontalEkfNodeSettings ekf;
  // The horizontal EKF's part of the tree: the vehicle 1.2 m before the pole, 0.6 m up.
  tf2_ros::StaticTransformBroadcaster ekf_stand_in;
  geometry_msgs::TransformStamped pole_base;
  pole_base.header.stamp = ros::Time::now();
  pole_base.header.frame_id = ekf.pole_frame;
  pole_base.child_frame_id = ekf.base_frame;
  pole_base.transform.translation.x = -1.2;
  pole_base.transform.translation.z = 0.6;
  pole_base.transform.rotation.w = 1.0;
  ekf_stand_in.sendTransform(pole_base);
  const pole_quad::camera::CameraDriverParams camera;
  for (const std::string& frame :
       {bridge.frame_id, bridge.sonar_frame_id, camera.frame_id, ekf.paper_frame}) {
    std::string error;
    EXPECT_TRUE(
        buffer.canTransform(ekf.base_frame, frame, ros::Time(0), ros::Duration(10.0), &error))
        << frame << ": " << error;
  }
  // The optical axis (camera z) is the vehicle's forward axis (base_link x).
  geometry_msgs::Vector3Stamped axis;
  axis.header.frame_id = camera.frame_id;
  axis.vector.z = 1.0;
  const geometry_msgs::Vector3Stamped fwd = buffer.transform(axis, ekf.base_frame);
  EXPECT_NEAR(fwd.vector.x, 1.0, 1e-9);
  EXPECT_NEAR(fwd.vector.y, 0.0, 1e-9);
  EXPECT_NEAR(fwd.vector.z, 0.0, 1e-9);
  // The paper's W hangs under the pole frame with z down: the pole's up is its -z.
  geometry_msgs::Vector3Stamped up;
  up.header.frame_id = ekf.pole_frame;
  up.vector.z = 1.0;
  EXPECT_NEAR(buffer.transform(up, ekf.paper_frame).vector.z, -1.0, 1e-9);
}

TEST(VehicleFrames, ACalibrationFileWithACycleIsRefusedAtStart) {
  ros::NodeHandle pnh("~");
  std::string bad;
  ASSERT_TRUE(pnh.getParam("bad_file", bad));
  const std::string cmd = "timeout 20 " + ros_test::toolDir() +
                          "/vehicle_frames __name:=bad_frames _frames_file:=" + bad + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int s = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 2) << out;
  EXPECT_NE(out.find("cycle"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "vehicle_frames_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
