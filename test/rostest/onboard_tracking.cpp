// onboard_tracking.test: PoleTrackerNodelet + HorizontalEkfNodelet + AltitudeKfNodelet on
// rendered images, a consistent IMU stream and sonar echoes: the lines keep the image's header,
// the filters converge to the truth, the predicted search keeps the track, a bad image is
// answered and counted.
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <std_srvs/SetBool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "ros_test_helpers.h"

namespace {

constexpr double kX = -1.2, kY = 0.1, kZ = -0.6;  // truth in the paper's W [m]
constexpr double kImageRateHz = 50.0, kImuRateHz = 70.0, kSonarRateHz = 20.0;

class Harness {
 public:
  Harness() {
    lines_sub_ = collect("/pole/lines", &lines_);
    state_sub_ = collect("/estimation/horizontal", &states_);
    alt_sub_ = collect("/estimation/altitude", &altitude_);
    odom_sub_ = collect("/estimation/horizontal/odometry", &odom_);
    diag_sub_ = nh_.subscribe("/diagnostics", 100, &Harness::onDiag, this);
    cmd_sub_ = nh_.subscribe("/mikrokopter/attitude_thrust_command", 500, &Harness::onCommand, this,
                             ros::TransportHints().tcpNoDelay());
    image_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/image_raw", 10);
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>("/mikrokopter/imu", 10);
    sonar_pub_ = nh_.advertise<sensor_msgs::Range>("/mikrokopter/sonar", 10);
  }

  bool connected(double timeout_s) {
    return ros_test::waitFor(timeout_s, [this] {
      return image_pub_.getNumSubscribers() > 0 && imu_pub_.getNumSubscribers() > 0 &&
             sonar_pub_.getNumSubscribers() > 0 && lines_sub_.getNumPublishers() > 0 &&
             state_sub_.getNumPublishers() > 0 && alt_sub_.getNumPublishers() > 0;
    });
  }

  // Streams the sensors for duration_s; images cycle through frames.
  void stream(const std::vector<cv::Mat>& frames, double duration_s) {
    const ros::WallTime start = ros::WallTime::now();
    double next_image = 0.0, next_imu = 0.0, next_sonar = 0.0;
    while (true) {
      const double t = (ros::WallTime::now() - start).toSec();
      if (t > duration_s) break;
      if (t >= next_imu) {
        sensor_msgs::Imu m;
        m.header.stamp = ros::Time::now();
        m.header.frame_id = "mk_body_frd";
        m.orientation.w = 1.0;  // level, yaw 0: WRB = I (eq. 1)
        m.linear_acceleration.z = -9.81;
        imu_pub_.publish(m);
        next_imu += 1.0 / kImuRateHz;
      }
      if (t >= next_sonar) {
        sensor_msgs::Range r;
        r.header.stamp = ros::Time::now();
        r.range = static_cast<float>(-kZ);
        sonar_pub_.publish(r);
        next_sonar += 1.0 / kSonarRateHz;
      }
      if (t >= next_image) {
        publishImage(frames[frame_++ % frames.size()]);
        next_image += 1.0 / kImageRateHz;
      }
      ros::WallDuration(0.0005).sleep();
    }
    stream_end_ = ros::Time::now();
    ros::WallDuration(0.2).sleep();  // let the last messages arrive
  }

  ros::Time publishImage(const cv::Mat& image,
                         const std::string& encoding = sensor_msgs::image_encodings::MONO8) {
    cv_bridge::CvImage img;
    img.header.stamp = ros::Time::now();
    img.header.frame_id = "camera_optical";
    img.encoding = encoding;
    img.image = image;
    std::lock_guard<std::mutex> l(mutex_);
    image_stamps_.insert(img.header.stamp.toSec());
    image_pub_.publish(img.toImageMsg());
    return img.header.stamp;
  }

  std::mutex mutex_;
  std::set<double> image_stamps_;
  std::vector<pole_quad::PoleLines> lines_;
  std::vector<pole_quad::FilterState> states_, altitude_;
  std::vector<nav_msgs::Odometry> odom_;
  ros_test::Diagnostics diag_;
  std::vector<std::pair<ros::Time, ros::Time>> commands_;  // stamp, reception
  ros::Time stream_end_;

 private:
  // Keeps every message of a topic in *to.
  template <typename M>
  ros::Subscriber collect(const std::string& topic, std::vector<M>* to) {
    return nh_.subscribe<M>(topic, 500, [this, to](const typename M::ConstPtr& m) {
      std::lock_guard<std::mutex> l(mutex_);
      to->push_back(*m);
    });
  }
  void onCommand(const pole_quad::AttitudeThrustCommand::ConstPtr& m) {
    const ros::Time rx = ros::Time::now();
    std::lock_guard<std::mutex> l(mutex_);
    commands_.emplace_back(m->header.stamp, rx);
  }
  void onDiag(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    ros_test::storeDiagnostics(*m, &diag_, "_message");
  }

  ros::NodeHandle nh_;
  ros::Subscriber lines_sub_, state_sub_, alt_sub_, odom_sub_, diag_sub_, cmd_sub_;
  ros::Publisher image_pub_, imu_pub_, sonar_pub_;
  size_t frame_ = 0;
};

// The first diagnostic status whose name contains part, or null.
const std::map<std::string, std::string>* findStatus(const ros_test::Diagnostics& d,
                                                     const std::string& part) {
  for (const auto& s : d) {
    if (s.first.find(part) != std::string::npos) return &s.second;
  }
  return nullptr;
}

}  // namespace

TEST(OnboardTracking, LinesKeepTheImageHeaderAndTheFiltersFindThePose) {
  Harness h;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // A few noisy frames of the hover, rendered once and cycled.
  std::vector<cv::Mat> frames;
  pole_quad::sim::RenderedFrame f;
  ASSERT_NO_FATAL_FAILURE(ros_test::renderHoverFrames(kX, kY, kZ, 7, 8, &frames, &f));
  ASSERT_TRUE(f.pole_in_view);
  const std::array<pole_quad::geometry::ImageLine, 2> truth = f.truth;  // same pose every frame
  ASSERT_TRUE(h.connected(15.0));

  const double phase1_s = 2.5, phase2_s = 1.5;
  h.stream(frames, phase1_s);
  // Switch the tracker to the EKF-predicted search (rebuilds the core tracker).
  ASSERT_TRUE(ros_test::setParameter("/pole_tracker", "use_prediction", true));
  // And the controller on: its commands must carry the stamps of the images they come from.
  std_srvs::SetBool enable;
  enable.request.data = true;
  ASSERT_TRUE(ros::service::call("/pole_controller/enable", enable));
  h.stream(frames, phase2_s);

  // A wrong-size image: answered LOST with the image's own stamp, counted as a bad image.
  const ros::Time bad_stamp = h.publishImage(cv::Mat(120, 160, CV_8UC1, cv::Scalar(128)));
  // A zero-area colour image: cv_bridge's conversion to mono8 throws cv::Exception (a fuzzing
  // finding), which must not escape the callback: answered LOST, counted as a bad image.
  ros::WallDuration(0.02).sleep();
  const ros::Time empty_stamp = h.publishImage(cv::Mat(0, 0, CV_8UC3), "bgr8");
  ros::WallDuration(1.2).sleep();  // two diagnostics periods
  spinner.stop();

  std::lock_guard<std::mutex> l(h.mutex_);
  const double published = static_cast<double>(h.image_stamps_.size());
  ASSERT_GT(published, 0.8 * kImageRateHz * (phase1_s + phase2_s));
  EXPECT_GE(h.lines_.size(), 0.9 * published) << "pole/lines per image";
  int valid = 0, bad_answered = 0;
  std::vector<double> processing_s;
  double max_beta_err = 0.0, max_alpha_err = 0.0;
  for (const auto& m : h.lines_) {
    EXPECT_EQ(m.header.frame_id, "camera_optical");
    EXPECT_TRUE(h.image_stamps_.count(m.header.stamp.toSec())) << "a lines stamp is no image's";
    if (m.header.stamp == bad_stamp || m.header.stamp == empty_stamp) {
      ++bad_answered;
      EXPECT_EQ(m.status, pole_quad::PoleLines::STATUS_LOST);
      continue;
    }
    if (m.status == pole_quad::PoleLines::STATUS_LOST) continue;
    ++valid;
    processing_s.push_back(m.processing_time_s);
    max_beta_err = std::max({max_beta_err, std::fabs(m.left.beta - truth[0].beta),
                             std::fabs(m.right.beta - truth[1].beta)});
    max_alpha_err = std::max({max_alpha_err, std::fabs(m.left.alpha - truth[0].alpha),
                              std::fabs(m.right.alpha - truth[1].alpha)});
  }
  EXPECT_EQ(bad_answered, 2);
  ASSERT_FALSE(processing_s.empty());
  std::sort(processing_s.begin(), processing_s.end());
  EXPECT_GE(valid, 0.95 * (h.lines_.size() - 1)) << "frames with the pole tracked";
  EXPECT_LT(max_beta_err, 1.0) << "px";
  EXPECT_LT(max_alpha_err, 0.02) << "rad";

  ASSERT_GT(h.states_.size(), 0.8 * published);
  for (const auto& s : h.states_) {
    EXPECT_TRUE(h.image_stamps_.count(s.header.stamp.toSec())) << "a state stamp is no image's";
  }
  const pole_quad::FilterState& last = h.states_.back();
  ASSERT_EQ(last.state.size(), 6u);
  EXPECT_EQ(last.header.frame_id, "pole_ned");
  EXPECT_NEAR(last.state[0], kX, 0.03);
  EXPECT_NEAR(last.state[1], kY, 0.03);
  EXPECT_NEAR(last.state[2], 0.0, 0.05);  // at rest
  EXPECT_NEAR(last.state[3], 0.0, 0.05);
  EXPECT_GT(last.updates, 0u);

  ASSERT_FALSE(h.altitude_.empty());
  const pole_quad::FilterState& alt = h.altitude_.back();
  ASSERT_EQ(alt.state.size(), 2u);
  EXPECT_NEAR(alt.state[0], kZ, 0.02);
  EXPECT_NEAR(alt.state[1], 0.0, 0.05);
  EXPECT_GT(alt.updates, 0u);

  // The same state as REP-103 odometry: y flips (pole frame y left), z up, level attitude.
  ASSERT_FALSE(h.odom_.empty());
  const nav_msgs::Odometry& o = h.odom_.back();
  EXPECT_EQ(o.header.frame_id, "pole");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_NEAR(o.pose.pose.position.x, kX, 0.03);
  EXPECT_NEAR(o.pose.pose.position.y, -kY, 0.03);
  EXPECT_NEAR(o.pose.pose.position.z, -kZ, 0.02);
  EXPECT_NEAR(o.pose.pose.orientation.w, 1.0, 1e-3);

  // Image -> lines -> state -> command: the stamp survives every stage.
  ASSERT_GT(h.commands_.size(), 0.8 * kImageRateHz * phase2_s);
  std::vector<double> latency_ms;
  for (const auto& c : h.commands_) {
    // Once the images stop, the controller's watchdog cycles on the altitude estimate (its
    // lost-vision policy) horizontal_timeout_s (0.5 s here) later: those commands carry an
    // IMU stamp, by design.
    if (c.second > h.stream_end_ + ros::Duration(0.45)) continue;
    EXPECT_TRUE(h.image_stamps_.count(c.first.toSec())) << "a command stamp is no image's";
    latency_ms.push_back(1e3 * (c.second - c.first).toSec());
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  std::printf(
      "image stamp -> command received by the test: median %.2f ms, p99 %.2f ms over %zu "
      "commands (tracker + EKF + controller in one manager, test node over TCP)\n",
      latency_ms[latency_ms.size() / 2], latency_ms[latency_ms.size() * 99 / 100],
      latency_ms.size());

  // The tf the EKF broadcasts is the odometry's pose.
  geometry_msgs::TransformStamped tf;
  ASSERT_NO_THROW(tf = tf_buffer.lookupTransform("pole", "base_link", ros::Time(0)));
  EXPECT_NEAR(tf.transform.translation.x, kX, 0.03);
  EXPECT_NEAR(tf.transform.translation.y, -kY, 0.03);
  EXPECT_NEAR(tf.transform.translation.z, -kZ, 0.02);

  const auto* tracker = findStatus(h.diag_, "Pole tracker");
  ASSERT_NE(tracker, nullptr);
  EXPECT_EQ(tracker->at("rejected_bad_image"), "2");
  EXPECT_GT(std::stoi(tracker->at("predicted_frames")), 0);
  const auto* ekf = findStatus(h.diag_, "Horizontal EKF");
  ASSERT_NE(ekf, nullptr);
  EXPECT_EQ(ekf->at("initialized"), "True");
  ASSERT_NE(findStatus(h.diag_, "Altitude KF"), nullptr);
  std::printf(
      "after %.1f s: EKF x %.4f m (truth %.2f), y %.4f m (truth %.2f), sigma_x %.4f m, "
      "sigma_y %.4f m; altitude z %.4f m (truth %.2f); %zu states, %zu lines messages, "
      "%d tracked, max line error %.3f px / %.4f rad; tracker median %.2f ms, max %.2f ms per "
      "frame; predicted frames %s\n",
      phase1_s + phase2_s, last.state[0], kX, last.state[1], kY, std::sqrt(last.covariance[0]),
      std::sqrt(last.covariance[7]), alt.state[0], kZ, h.states_.size(), h.lines_.size(), valid,
      max_beta_err, max_alpha_err, 1e3 * processing_s[processing_s.size() / 2],
      1e3 * processing_s.back(), tracker->at("predicted_frames").c_str());
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_tracking_test");
}
