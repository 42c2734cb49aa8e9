// The camera driver nodelet playing the committed footage (test/data/camera, 8 frames of
// 320x240, looping at 100 Hz): stamps strictly increasing and exactly 1/rate apart,
// camera_info matching the image and the shipped calibration, frames in order, a rate change
// through dynamic_reconfigure, and the diagnostics of the stream.
#include <cmath>
#include <mutex>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "ros_test_helpers.h"

namespace {

struct Frame {
  ros::Time stamp, info_stamp;
  uint32_t width, height, info_width, info_height;
  std::string encoding, frame_id;
  uint8_t marker, pole;
  double fx, fy, cx, cy;
  ros::Time received;
};

// The driver's image + camera_info pairs, collected on a spinner thread while it lives.
class Collector {
 public:
  Collector() {
    sub_ = it_.subscribeCamera("camera/image_raw", 50, &Collector::onFrame, this);
    spinner_.start();
  }
  void onFrame(const sensor_msgs::ImageConstPtr& image,
               const sensor_msgs::CameraInfoConstPtr& info) {
    Frame f;
    f.stamp = image->header.stamp;
    f.info_stamp = info->header.stamp;
    f.width = image->width;
    f.height = image->height;
    f.info_width = info->width;
    f.info_height = info->height;
    f.encoding = image->encoding;
    f.frame_id = image->header.frame_id;
    f.marker = image->data.empty() ? 255 : image->data[0];
    f.pole = image->data.size() > 120 * image->step ? image->data[120 * image->step + 150] : 0;
    f.fx = info->K[0];
    f.fy = info->K[4];
    f.cx = info->K[2];
    f.cy = info->K[5];
    f.received = ros::Time::now();
    std::lock_guard<std::mutex> lock(mutex);
    frames.push_back(f);
  }
  std::vector<Frame> take() {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<Frame> out;
    out.swap(frames);
    return out;
  }
  std::mutex mutex;
  std::vector<Frame> frames;

 private:
  ros::NodeHandle nh_;
  image_transport::ImageTransport it_{nh_};
  image_transport::CameraSubscriber sub_;
  ros::AsyncSpinner spinner_{1};  // last: stops first
};

std::vector<Frame> collect(Collector* c, double seconds) {
  c->take();
  ros::WallDuration(seconds).sleep();
  return c->take();
}

void checkStream(const std::vector<Frame>& frames, double rate_hz) {
  ASSERT_GT(frames.size(), 20u);
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    EXPECT_EQ(320u, f.width);
    EXPECT_EQ(240u, f.height);
    EXPECT_EQ("mono8", f.encoding);
    EXPECT_EQ("camera_optical", f.frame_id);
    EXPECT_EQ(f.stamp, f.info_stamp);
    EXPECT_EQ(f.width, f.info_width) << "camera_info does not match the image size";
    EXPECT_EQ(f.height, f.info_height);
    EXPECT_DOUBLE_EQ(270.0, f.fx);
    EXPECT_DOUBLE_EQ(270.0, f.fy);
    EXPECT_DOUBLE_EQ(160.0, f.cx);
    EXPECT_DOUBLE_EQ(120.0, f.cy);
    // Stamps are capture-side (start + n / rate), not publish time; publishing is paced to
    // them, so a stamp is never far from its receipt.
    EXPECT_LT(std::abs((f.received - f.stamp).toSec()), 0.5) << "frame " << i;
    if (i == 0) continue;
    const Frame& p = frames[i - 1];
    const double dt = (f.stamp - p.stamp).toSec();
    const long steps = std::lround(dt * rate_hz);
    EXPECT_GE(steps, 1) << "stamps not strictly increasing at frame " << i;
    // The frame interval is exact to the nanosecond rounding of ros::Time.
    EXPECT_NEAR(static_cast<double>(steps) / rate_hz, dt, 2e-9) << "frame " << i;
    // The footage's index marker advances with the stamp (8 frames, looping).
    EXPECT_EQ((p.marker + steps) % 8, f.marker) << "frame " << i;
  }
}

}  // namespace

TEST(CameraFileSource, StreamsFootageWithConsistentStampsAndCalibration) {
  Collector c;
  ros_test::waitForLocked(c.mutex, 15.0, [&] { return c.frames.size() >= 5; });
  ASSERT_GE(c.frames.size(), 5u) << "no frames on camera/image_raw";
  const std::vector<Frame> frames = collect(&c, 2.0);
  checkStream(frames, 100.0);
  // 2 s at 100 Hz, allowing for a loaded machine.
  EXPECT_GT(frames.size(), 150u);
  for (const Frame& f : frames) {
    // The pole (intensity 40) sits at column 150 + 2 k in frame k; column 150 is inside it
    // in every frame.
    EXPECT_EQ(40, f.pole);
  }
}

TEST(CameraFileSource, RateChangeThroughReconfigureRestartsThePlayback) {
  Collector c;
  ASSERT_TRUE(ros::service::waitForService("camera_driver/set_parameters", 10000));
  ASSERT_TRUE(ros_test::setParameter("camera_driver", "frame_rate", 50.0));
  ros::WallDuration(0.5).sleep();  // the restart happens at the capture thread's next cycle
  const std::vector<Frame> frames = collect(&c, 2.0);
  checkStream(frames, 50.0);
  EXPECT_GT(frames.size(), 75u);
  EXPECT_LT(frames.size(), 125u) << "still playing at the old rate";
  // Back to 100 Hz so that the rest of the suite sees the default.
  ASSERT_TRUE(ros_test::setParameter("camera_driver", "frame_rate", 100.0));
}

TEST(CameraFileSource, DiagnosticsReportTheStream) {
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses;
  ros::Subscriber sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
        std::lock_guard<std::mutex> lock(m);
        for (const auto& s : a->status) {
          if (s.name.find("camera stream") != std::string::npos) statuses.push_back(s);
        }
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros_test::waitForLocked(
      m, 10.0, [&] { return statuses.size() >= 2; }, 0.1);
  std::lock_guard<std::mutex> lock(m);
  ASSERT_GE(statuses.size(), 2u) << "no camera diagnostics";
  const auto& s = statuses.back();
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::OK, s.level) << s.message;
  EXPECT_NE(std::string::npos, s.message.find("image sequence")) << s.message;
  bool have_published = false;
  for (const auto& kv : s.values) {
    if (kv.key == "frames published") {
      have_published = true;
      EXPECT_GT(std::stoll(kv.value), 100);
    }
    if (kv.key == "frames dropped (sequence gaps)") {
      EXPECT_EQ("0", kv.value);
    }
  }
  EXPECT_TRUE(have_published);
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "camera_file_source_test");
}
