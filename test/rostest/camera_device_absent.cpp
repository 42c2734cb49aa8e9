// The standalone camera driver with no camera: the absent device is an ERROR diagnostic that
// names the device and the cause, retries are counted, no image is published, and the node
// keeps running (diagnostics keep arriving). A source that appears later is picked up by the
// same retry path that resumes a replugged camera, with its calibration scaled to the image.
#include <sys/stat.h>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <ros/topic.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "ros_test_helpers.h"

namespace {

class Watcher {
 public:
  explicit Watcher(const std::string& hardware_id, const std::string& image_topic)
      : hardware_id_(hardware_id) {
    ros::NodeHandle nh;
    diag_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 20, [this](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
          std::lock_guard<std::mutex> lock(mutex);
          for (const auto& s : a->status) {
            if (s.hardware_id == hardware_id_ &&
                s.name.find("camera stream") != std::string::npos) {
              statuses.push_back(s);
            }
          }
        });
    image_ =
        nh.subscribe<sensor_msgs::Image>(image_topic, 1, [this](const sensor_msgs::ImageConstPtr&) {
          std::lock_guard<std::mutex> lock(mutex);
          ++images;
        });
  }
  // Waits until pred() holds (checked under the lock) or timeout_s passes.
  template <typename Pred>
  bool waitFor(double timeout_s, Pred pred) {
    return ros_test::waitForLocked(mutex, timeout_s, pred);
  }
  std::mutex mutex;
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses;
  int images = 0;

 private:
  std::string hardware_id_;
  ros::Subscriber diag_, image_;
};

long valueOf(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values) {
    if (kv.key == key) return std::stol(kv.value);
  }
  return -1;
}

}  // namespace

TEST(CameraDeviceAbsent, ReportedRetriedAndSurvived) {
  Watcher w("/dev/video_pole_quad_absent", "camera/image_raw");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(w.waitFor(20.0, [&] { return w.statuses.size() >= 4; }))
      << "the driver stopped reporting: did it die?";
  std::lock_guard<std::mutex> lock(w.mutex);
  const auto& s = w.statuses.back();
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::ERROR, s.level) << s.message;
  EXPECT_NE(std::string::npos, s.message.find("device absent")) << s.message;
  EXPECT_NE(std::string::npos, s.message.find("/dev/video_pole_quad_absent")) << s.message;
  EXPECT_NE(std::string::npos, s.message.find("plugged in")) << s.message;
  // Retries every 0.3 s over at least 3 s of diagnostics.
  EXPECT_GE(valueOf(s, "open failures"), 5);
  EXPECT_EQ(0, w.images);
}

TEST(CameraDeviceAbsent, SourceThatAppearsLaterIsPickedUp) {
  ros::NodeHandle pnh("~");
  std::string late_dir, footage_dir;
  ASSERT_TRUE(pnh.getParam("late_dir", late_dir));
  ASSERT_TRUE(pnh.getParam("footage_dir", footage_dir));
  Watcher w(late_dir + "/image.%04d.pgm", "late/camera/image_raw");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(w.waitFor(20.0, [&] {
    return !w.statuses.empty() &&
           w.statuses.back().level == diagnostic_msgs::DiagnosticStatus::ERROR;
  })) << "no error while the footage is missing";
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    EXPECT_NE(std::string::npos, w.statuses.back().message.find("file source error"))
        << w.statuses.back().message;
    EXPECT_EQ(0, w.images);
  }
  // The footage "is plugged in".
  ASSERT_EQ(0, std::system(("mkdir -p '" + late_dir + "' && cp '" + footage_dir +
                            "'/image.*.pgm '" + late_dir + "'/")
                               .c_str()));
  EXPECT_TRUE(w.waitFor(10.0, [&] { return w.images >= 50; })) << "not resumed";
  // The 640x480 calibration, scaled to the 320x240 footage: K must describe this image.
  const auto info = ros::topic::waitForMessage<sensor_msgs::CameraInfo>("late/camera/camera_info",
                                                                        ros::Duration(5.0));
  ASSERT_TRUE(info != nullptr);
  EXPECT_EQ(320u, info->width);
  EXPECT_EQ(240u, info->height);
  EXPECT_DOUBLE_EQ(270.0, info->K[0]);
  EXPECT_DOUBLE_EQ(160.0, info->K[2]);
  EXPECT_DOUBLE_EQ(270.0, info->K[4]);
  EXPECT_DOUBLE_EQ(120.0, info->K[5]);
  EXPECT_DOUBLE_EQ(270.0, info->P[0]);
  EXPECT_DOUBLE_EQ(120.0, info->P[6]);
  EXPECT_TRUE(w.waitFor(5.0, [&] {
    return w.statuses.back().level == diagnostic_msgs::DiagnosticStatus::OK;
  })) << w.statuses.back().message;
  std::system(("rm -rf '" + late_dir + "'").c_str());
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "camera_device_absent_test");
}
