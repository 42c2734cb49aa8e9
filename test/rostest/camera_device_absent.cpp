// The standalone camera driver with no camera: the absent device is an ERROR diagnostic that
// names the device and the cause, retries are counted, no image is published, and the node
// keeps running (diagnostics keep arriving).
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

TEST(CameraDeviceAbsent, ReportedRetriedAndSurvived) {
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses;
  int images = 0;
  ros::Subscriber diag = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
        std::lock_guard<std::mutex> lock(m);
        for (const auto& s : a->status) {
          if (s.name.find("camera stream") != std::string::npos) statuses.push_back(s);
        }
      });
  ros::Subscriber img = nh.subscribe<sensor_msgs::Image>("camera/image_raw", 1,
                                                         [&](const sensor_msgs::ImageConstPtr&) {
                                                           std::lock_guard<std::mutex> lock(m);
                                                           ++images;
                                                         });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (statuses.size() >= 4) break;
    }
    ros::WallDuration(0.1).sleep();
  }
  std::lock_guard<std::mutex> lock(m);
  ASSERT_GE(statuses.size(), 4u) << "the driver stopped reporting: did it die?";
  const auto& s = statuses.back();
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::ERROR, s.level) << s.message;
  EXPECT_NE(std::string::npos, s.message.find("device absent")) << s.message;
  EXPECT_NE(std::string::npos, s.message.find("/dev/video_pole_quad_absent")) << s.message;
  EXPECT_EQ("/dev/video_pole_quad_absent", s.hardware_id);
  long failures = -1;
  for (const auto& kv : s.values) {
    if (kv.key == "open failures") failures = std::stol(kv.value);
  }
  // Retries every 0.3 s over at least 3 s of diagnostics.
  EXPECT_GE(failures, 5);
  EXPECT_EQ(0, images);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "camera_device_absent_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
