// onboard_tracking.test: PoleTrackerNodelet + HorizontalEkfNodelet on rendered images and a
// consistent IMU stream; the lines keep the image's header and the EKF converges to the truth.
#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <mutex>
#include <random>
#include <set>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/sim/pole_renderer.h"

namespace {

constexpr double kX = -1.2, kY = 0.1, kZ = -0.6;  // truth in the paper's W [m]
constexpr double kImageRateHz = 50.0, kImuRateHz = 70.0, kDurationS = 4.0;

struct Collected {
  std::mutex mutex;
  std::vector<pole_quad::PoleLines> lines;
  std::vector<pole_quad::FilterState> states;
  std::vector<nav_msgs::Odometry> odom;
};

}  // namespace

TEST(OnboardTracking, LinesKeepTheImageHeaderAndTheEkfFindsThePose) {
  ros::NodeHandle nh;
  Collected c;
  ros::Subscriber lines_sub = nh.subscribe<pole_quad::PoleLines>(
      "/pole/lines", 500, [&c](const pole_quad::PoleLines::ConstPtr& m) {
        std::lock_guard<std::mutex> l(c.mutex);
        c.lines.push_back(*m);
      });
  ros::Subscriber state_sub = nh.subscribe<pole_quad::FilterState>(
      "/estimation/horizontal", 500, [&c](const pole_quad::FilterState::ConstPtr& m) {
        std::lock_guard<std::mutex> l(c.mutex);
        c.states.push_back(*m);
      });
  ros::Subscriber odom_sub = nh.subscribe<nav_msgs::Odometry>(
      "/estimation/horizontal/odometry", 500, [&c](const nav_msgs::Odometry::ConstPtr& m) {
        std::lock_guard<std::mutex> l(c.mutex);
        c.odom.push_back(*m);
      });
  ros::Publisher image_pub = nh.advertise<sensor_msgs::Image>("/camera/image_raw", 10);
  ros::Publisher imu_pub = nh.advertise<sensor_msgs::Imu>("/mikrokopter/imu", 10);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  // A few noisy frames of the hover, rendered once and cycled.
  const pole_quad::geometry::CameraIntrinsics cam;
  pole_quad::sim::PoleRenderer renderer(cam, pole_quad::geometry::PoleParams(),
                                        pole_quad::sim::RenderParams(), 3);
  const auto pose = pole_quad::sim::PoleRenderer::cameraPoseFromVehicle(kX, kY, kZ, 0, 0, 0);
  std::mt19937 rng(7);
  std::vector<pole_quad::sim::RenderedFrame> frames(8);
  for (auto& f : frames) ASSERT_TRUE(renderer.render(pose, rng, &f));
  ASSERT_TRUE(frames[0].pole_in_view);

  const ros::WallTime subscribers_deadline = ros::WallTime::now() + ros::WallDuration(15.0);
  while ((image_pub.getNumSubscribers() == 0 || imu_pub.getNumSubscribers() == 0 ||
          lines_sub.getNumPublishers() == 0 || state_sub.getNumPublishers() == 0) &&
         ros::WallTime::now() < subscribers_deadline) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(image_pub.getNumSubscribers(), 0u);
  ASSERT_GT(imu_pub.getNumSubscribers(), 0u);

  std::set<double> image_stamps;
  const ros::WallTime start = ros::WallTime::now();
  double next_image = 0.0, next_imu = 0.0;
  size_t frame = 0;
  uint32_t seq = 0;
  while (true) {
    const double t = (ros::WallTime::now() - start).toSec();
    if (t > kDurationS) break;
    if (t >= next_imu) {
      sensor_msgs::Imu m;
      m.header.stamp = ros::Time::now();
      m.header.frame_id = "mk_body_frd";
      m.orientation.w = 1.0;  // level, yaw 0: WRB = I (eq. 1)
      m.linear_acceleration.z = -9.81;
      imu_pub.publish(m);
      next_imu += 1.0 / kImuRateHz;
    }
    if (t >= next_image) {
      cv_bridge::CvImage img;
      img.header.stamp = ros::Time::now();
      img.header.frame_id = "camera_optical";
      img.header.seq = ++seq;
      img.encoding = sensor_msgs::image_encodings::MONO8;
      img.image = frames[frame++ % frames.size()].image;
      image_stamps.insert(img.header.stamp.toSec());
      image_pub.publish(img.toImageMsg());
      next_image += 1.0 / kImageRateHz;
    }
    ros::WallDuration(0.0005).sleep();
  }
  ros::WallDuration(0.3).sleep();  // let the last messages arrive
  spinner.stop();

  std::lock_guard<std::mutex> l(c.mutex);
  const double published = static_cast<double>(image_stamps.size());
  ASSERT_GT(published, 0.8 * kImageRateHz * kDurationS);
  EXPECT_GE(c.lines.size(), 0.9 * published) << "pole/lines per image";
  int valid = 0;
  double max_beta_err = 0.0, max_alpha_err = 0.0;
  for (const auto& m : c.lines) {
    EXPECT_EQ(m.header.frame_id, "camera_optical");
    EXPECT_TRUE(image_stamps.count(m.header.stamp.toSec())) << "a lines stamp is no image's";
    if (m.status == pole_quad::PoleLines::STATUS_LOST) continue;
    ++valid;
    const auto& truth = frames[0].truth;  // the same pose in every frame
    max_beta_err = std::max({max_beta_err, std::fabs(m.left.beta - truth[0].beta),
                             std::fabs(m.right.beta - truth[1].beta)});
    max_alpha_err = std::max({max_alpha_err, std::fabs(m.left.alpha - truth[0].alpha),
                              std::fabs(m.right.alpha - truth[1].alpha)});
  }
  EXPECT_GE(valid, 0.95 * c.lines.size()) << "frames with the pole tracked";
  EXPECT_LT(max_beta_err, 1.0) << "px";
  EXPECT_LT(max_alpha_err, 0.02) << "rad";

  ASSERT_GT(c.states.size(), 0.8 * published);
  for (const auto& s : c.states) {
    EXPECT_TRUE(image_stamps.count(s.header.stamp.toSec())) << "a state stamp is no image's";
  }
  const pole_quad::FilterState& last = c.states.back();
  ASSERT_EQ(last.state.size(), 6u);
  EXPECT_EQ(last.header.frame_id, "pole_ned");
  EXPECT_NEAR(last.state[0], kX, 0.03);
  EXPECT_NEAR(last.state[1], kY, 0.03);
  EXPECT_NEAR(last.state[2], 0.0, 0.05);  // at rest
  EXPECT_NEAR(last.state[3], 0.0, 0.05);
  EXPECT_GT(last.updates, 0u);
  std::printf(
      "EKF after %.1f s: x %.4f m (truth %.2f), y %.4f m (truth %.2f), sigma_x %.4f m, "
      "%zu states, %zu lines messages, %d tracked, max line error %.3f px / %.4f rad\n",
      kDurationS, last.state[0], kX, last.state[1], kY, std::sqrt(last.covariance[0]),
      c.states.size(), c.lines.size(), valid, max_beta_err, max_alpha_err);

  // The same state as REP-103 odometry: y flips (pole frame y left), level attitude.
  ASSERT_FALSE(c.odom.empty());
  const nav_msgs::Odometry& o = c.odom.back();
  EXPECT_EQ(o.header.frame_id, "pole");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_NEAR(o.pose.pose.position.x, kX, 0.03);
  EXPECT_NEAR(o.pose.pose.position.y, -kY, 0.03);
  EXPECT_NEAR(o.pose.pose.orientation.w, 1.0, 1e-3);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "onboard_tracking_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
