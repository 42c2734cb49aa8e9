// onboard_config_check.test: nodelets with a wrong value refuse to start (nothing advertised);
// the standalone shells exit with status 2 and name the parameter and its value.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>
#include "pole_quad/PoleLines.h"
#include "ros_test_helpers.h"

namespace {

struct Outcome {
  int status = -1;
  std::string output;
};

// Runs one of the package's executables with a time limit, stdout and stderr together.
Outcome run(const std::string& command) {
  Outcome r;
  FILE* p = ::popen(("timeout 20 " + ros_test::toolDir() + "/" + command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int s = ::pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

// A shell refusing its configuration: exit status 2, and the output names the value.
void expectRefused(const std::string& command, const std::string& message) {
  SCOPED_TRACE(command);
  const Outcome r = run(command);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
}

bool advertised(const std::string& topic) {
  ros::master::V_TopicInfo topics;
  ros::master::getTopics(topics);
  for (const auto& t : topics) {
    if (t.name == topic) return true;
  }
  return false;
}

std::string configDir() {
  std::string d;
  ros::NodeHandle("~").param<std::string>("config_dir", d, "");
  return d;
}

std::string findingsDir() {
  std::string d;
  ros::NodeHandle("~").param<std::string>("findings_dir", d, "");
  return d;
}

void ignore(const pole_quad::PoleLines::ConstPtr&) {}

}  // namespace

TEST(OnboardConfigCheck, NodeletsWithAWrongValueAdvertiseNothing) {
  // The good altitude KF beside them comes up: the manager ran the loads.
  ASSERT_TRUE(ros_test::waitFor(
      20.0, [] { return advertised("/bad/estimation/altitude"); }, 0.1))
      << "the valid nodelet did not start";
  ros::WallDuration(1.0).sleep();  // the others were loaded at the same time
  EXPECT_FALSE(advertised("/bad/pole/lines")) << "tracker with pole_diameter_m = -0.15";
  EXPECT_FALSE(advertised("/bad/mikrokopter/attitude_thrust_command"))
      << "controller with position_kp = -1";
  EXPECT_FALSE(ros::service::exists("/bad/pole_controller/enable", false));
  EXPECT_FALSE(advertised("/bad/mikrokopter/imu")) << "bridge with baud = 57601";
  EXPECT_FALSE(ros::service::exists("/bad/mikrokopter_bridge/enable_external_control", false));
  EXPECT_FALSE(advertised("/bad/camera/image_raw"))
      << "camera driver with a calibration whose camera_matrix has 2 rows";
  // That calibration aborted the whole manager before the check: the good nodelet is still up.
  ros::WallDuration(1.0).sleep();
  EXPECT_TRUE(advertised("/bad/estimation/altitude")) << "the manager went down";
}

TEST(OnboardConfigCheck, StandaloneShellsExitWithStatusTwoAndNameTheValue) {
  const std::string cfg = configDir();
  ASSERT_FALSE(cfg.empty());
  // A zero pole diameter (the EKF's range comes from it).
  expectRefused(
      "horizontal_ekf __name:=bad_ekf _pole_diameter_m:=0.0 "
      "_camera/fx:=270.0 _camera/fy:=270.0 _camera/u0:=160.0 _camera/v0:=120.0 "
      "_camera/width:=320 _camera/height:=240",
      "pole_diameter_m = 0 (");
  // A tracker without its pole (its calibration comes from camera/camera_info; until then it
  // publishes no lines: onboard_tracking).
  expectRefused("pole_tracker __name:=bad_tracker", "/bad_tracker/pole_diameter_m is not set");
  // A gain beyond its reconfigure range.
  expectRefused("pole_controller __name:=bad_controller _velocity_kp:=25.0",
                "velocity_kp = 25 (must be in [0, 20])");
  // The live camera streaming 640x480 with the shipped 320x240 calibration, and with none.
  expectRefused(
      "camera_driver __name:=bad_camera _device:=/dev/pole_quad_none "
      "_width:=640 _height:=480",
      "calibrated for 320x240, but width x height = 640x480");
  expectRefused(
      "camera_driver __name:=bad_camera2 _device:=/dev/pole_quad_none "
      "_camera_info_url:=file:///nonexistent/pole_quad_camera.yaml",
      "(no calibration");
  // Calibrations whose matrix shapes make camera_calibration_parsers abort (a ROS_ASSERT on
  // "rows: 2") or allocate 11 GB: refused before that parser reads them, for the live camera
  // and for recorded footage alike (status 2, not the abort's 134 or a bad_alloc).
  const std::string findings = findingsDir();
  ASSERT_FALSE(findings.empty());
  expectRefused(
      "camera_driver __name:=bad_camera3 _device:=/dev/pole_quad_none "
      "_camera_info_url:=file://" +
          findings + "/calibration_rows_assert.yaml",
      "camera_matrix: rows = 2 (must be 3)");
  expectRefused(
      "camera_driver __name:=bad_camera4 _source:=file _file_path:=/nonexistent/%04d.pgm "
      "_camera_info_url:=file://" +
          findings + "/calibration_distortion_11GB.yaml",
      "distortion_coefficients: rows = 100000 (must be 1)");
  // A baud rate no serial port takes.
  expectRefused(
      "mikrokopter_bridge __name:=bad_bridge _device:=/dev/pole_quad_none "
      "_baud:=57601",
      "baud = 57601 (");
}

TEST(OnboardConfigCheck, TheTrackerSubscribesToImagesOnlyWhileItsLinesAreListenedTo) {
  ros::NodeHandle nh;
  ros::Publisher images = nh.advertise<sensor_msgs::Image>("/lazy/camera/image_raw", 1);
  auto waitFor = [&](unsigned n) {
    ros_test::waitFor(10.0, [&] { return images.getNumSubscribers() == n; });
    return images.getNumSubscribers();
  };
  // The tracker is up (its lines advertised) but nobody listens: no image subscription.
  ASSERT_TRUE(ros_test::waitFor(
      15.0, [] { return advertised("/lazy/pole/lines"); }, 0.1));
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(images.getNumSubscribers(), 0u);
  {
    ros::Subscriber lines = nh.subscribe("/lazy/pole/lines", 1, &ignore);
    EXPECT_EQ(waitFor(1), 1u) << "no image subscription while pole/lines is listened to";
  }
  EXPECT_EQ(waitFor(0), 0u) << "the image subscription outlived the last lines subscriber";
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_config_check_test");
}
