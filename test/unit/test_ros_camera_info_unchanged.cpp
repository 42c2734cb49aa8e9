// The repeat check the tracker's and the EKF's camera_info callbacks run before converting a
// calibration (src/ros_adapters/camera_info_unchanged.h): the same message again is a repeat;
// a change in any field the conversion or the tracker's checks read is not, nor is a NaN.
#include <gtest/gtest.h>

#include <boost/make_shared.hpp>
#include <functional>
#include <limits>
#include <vector>

#include "ros_adapters/camera_info_unchanged.h"

namespace nr = pole_quad::nodelets_ros;

namespace {

sensor_msgs::CameraInfo nominal() {
  sensor_msgs::CameraInfo m;
  m.header.frame_id = "camera";
  m.width = 320;
  m.height = 240;
  m.distortion_model = "plumb_bob";
  m.D = {0, 0, 0, 0, 0};
  m.K = {270, 0, 160, 0, 270, 120, 0, 0, 1};
  m.P = {270, 0, 160, 0, 0, 270, 120, 0, 0, 0, 1, 0};
  return m;
}

}  // namespace

TEST(CameraInfoUnchanged, TheSameCalibrationAgainIsARepeatWhateverItsStamp) {
  const auto held = boost::make_shared<const sensor_msgs::CameraInfo>(nominal());
  sensor_msgs::CameraInfo again = nominal();
  again.header.stamp = ros::Time(12.5);
  again.header.seq = 7;
  EXPECT_TRUE(nr::repeatsCalibration(held, again));
  EXPECT_FALSE(nr::repeatsCalibration(nullptr, again)) << "nothing held yet";
}

TEST(CameraInfoUnchanged, EveryFieldTheConversionReadsIsCompared) {
  const auto held = boost::make_shared<const sensor_msgs::CameraInfo>(nominal());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::function<void(sensor_msgs::CameraInfo*)>> changes = {
      [](sensor_msgs::CameraInfo* m) { m->width = 640; },
      [](sensor_msgs::CameraInfo* m) { m->height = 480; },
      [](sensor_msgs::CameraInfo* m) { m->distortion_model = "equidistant"; },
      [](sensor_msgs::CameraInfo* m) { m->D[0] = -0.3; },
      [](sensor_msgs::CameraInfo* m) { m->D[4] = 1e-9; },
      [](sensor_msgs::CameraInfo* m) { m->D.push_back(0.0); },  // rational_polynomial's length
      [](sensor_msgs::CameraInfo* m) { m->K[0] = 285; },         // fx
      [](sensor_msgs::CameraInfo* m) { m->K[1] = 0.5; },         // skew (refused by the conversion)
      [](sensor_msgs::CameraInfo* m) { m->K[5] = 121; },         // v0
      [nan](sensor_msgs::CameraInfo* m) { m->K[2] = nan; },      // never a repeat
      [](sensor_msgs::CameraInfo* m) { m->binning_x = 2; },
      [](sensor_msgs::CameraInfo* m) { m->binning_y = 2; },
      [](sensor_msgs::CameraInfo* m) { m->roi.width = 160; },
      [](sensor_msgs::CameraInfo* m) { m->roi.x_offset = 8; },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    sensor_msgs::CameraInfo m = nominal();
    changes[i](&m);
    EXPECT_FALSE(nr::repeatsCalibration(held, m)) << "change " << i;
  }
  // A NaN held is never repeated either: such a message was refused, and is again.
  sensor_msgs::CameraInfo bad = nominal();
  bad.K[0] = nan;
  const auto held_bad = boost::make_shared<const sensor_msgs::CameraInfo>(bad);
  EXPECT_FALSE(nr::repeatsCalibration(held_bad, bad));
}
