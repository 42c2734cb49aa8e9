// onboard_tracking.test: PoleTrackerNodelet + HorizontalEkfNodelet + AltitudeKfNodelet on
// rendered images, a consistent IMU stream and sonar echoes: the lines keep the image's header,
// the filters converge to the truth, the predicted search keeps the track, a bad image is
// answered and counted. The test node is the camera: it publishes camera/camera_info with each
// image from a camera_info_manager (as the driver does), whose set_camera_info service changes
// the calibration in flight (second test); before the first camera_info the tracker publishes
// LOST lines only. Third test: pole_tracker/debug_image at its rate while subscribed, none drawn
// while nobody is.
#include <camera_info_manager/camera_info_manager.h>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <sensor_msgs/SetCameraInfo.h>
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
#include <unistd.h>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/sim/lens_distortion.h"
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
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 10);
    // A scratch URL: set_camera_info saves there, never into config/.
    camera_nh_ = ros::NodeHandle("/camera");
    cinfo_ = std::make_unique<camera_info_manager::CameraInfoManager>(
        camera_nh_, "ps3eye",
        "file:///tmp/pole_quad_onboard_tracking_" + std::to_string(::getpid()) + ".yaml");
    cinfo_->setCameraInfo(nominalInfo());
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>("/mikrokopter/imu", 10);
    sonar_pub_ = nh_.advertise<sensor_msgs::Range>("/mikrokopter/sonar", 10);
  }

  bool connected(double timeout_s) {
    return ros_test::waitFor(timeout_s, [this] {
      return image_pub_.getNumSubscribers() > 0 && imu_pub_.getNumSubscribers() > 0 &&
             info_pub_.getNumSubscribers() > 0 &&  // the manager (tracker and EKF share it)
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

  static sensor_msgs::CameraInfo nominalInfo() { return ros_test::nominalCameraInfo(); }

  void publishInfo() {
    sensor_msgs::CameraInfo info = cinfo_->getCameraInfo();
    info.header.stamp = ros::Time::now();
    info.header.frame_id = "camera_optical";
    info_pub_.publish(info);
  }

  ros::Time publishImage(const cv::Mat& image,
                         const std::string& encoding = sensor_msgs::image_encodings::MONO8) {
    cv_bridge::CvImage img;
    img.header.stamp = ros::Time::now();
    img.header.frame_id = "camera_optical";
    if (with_camera_info_) {
      // As image_transport's CameraPublisher: the manager's calibration with the image's header.
      sensor_msgs::CameraInfo info = cinfo_->getCameraInfo();
      info.header = img.header;
      info_pub_.publish(info);
    }
    img.encoding = encoding;
    img.image = image;
    std::lock_guard<std::mutex> l(mutex_);
    image_stamps_.insert(img.header.stamp.toSec());
    image_pub_.publish(img.toImageMsg());
    return img.header.stamp;
  }

  std::mutex mutex_;
  bool with_camera_info_ = true;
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
  ros::Publisher image_pub_, imu_pub_, sonar_pub_, info_pub_;
  ros::NodeHandle camera_nh_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> cinfo_;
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

  // Before the first camera_info: images are answered, LOST (no silent default camera).
  h.with_camera_info_ = false;
  std::set<double> before_info;
  for (int i = 0; i < 5; ++i) {
    before_info.insert(h.publishImage(frames[i]).toSec());
    ros::WallDuration(0.02).sleep();
  }
  ros::WallDuration(0.3).sleep();
  h.with_camera_info_ = true;
  // The calibration ahead of the stream: a camera_info and its image travel on two connections,
  // so the first streamed image could otherwise overtake it.
  h.publishInfo();
  ros::WallDuration(0.2).sleep();
  {
    std::lock_guard<std::mutex> l(h.mutex_);
    int answered = 0;
    for (const auto& m : h.lines_) {
      if (!before_info.count(m.header.stamp.toSec())) continue;
      ++answered;
      EXPECT_EQ(m.status, pole_quad::PoleLines::STATUS_LOST) << "lines without a calibration";
    }
    EXPECT_EQ(answered, 5);
  }

  const double phase1_s = 2.5, phase2_s = 1.5;
  h.stream(frames, phase1_s);
  // Switch the tracker to the EKF-predicted search (rebuilds the core tracker).
  ASSERT_TRUE(ros_test::setParameter("/pole_tracker", "use_prediction", true));
  // And the controller on: its commands must carry the stamps of the images they come from.
  // Asked as an operator asks: the pre-flight tracking check refuses until the rebuilt tracker
  // has published edges within keep_out/lines_timeout_s (0.1 s), which a loaded machine delays.
  std_srvs::SetBool enable;
  enable.request.data = true;
  for (int i = 0; i < 30; ++i) {
    h.stream(frames, 0.1);
    ASSERT_TRUE(ros::service::call("/pole_controller/enable", enable));
    if (enable.response.success) break;
  }
  ASSERT_TRUE(enable.response.success) << enable.response.message;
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
    if (before_info.count(m.header.stamp.toSec())) continue;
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
  EXPECT_GE(valid, 0.95 * (h.lines_.size() - 1 - before_info.size()))
      << "frames with the pole tracked";
  EXPECT_LT(max_beta_err, 1.0) << "px";
  EXPECT_LT(max_alpha_err, 0.02) << "rad";

  ASSERT_GT(h.states_.size(), 0.8 * published);
  for (const auto& s : h.states_) {
    EXPECT_TRUE(h.image_stamps_.count(s.header.stamp.toSec())) << "a state stamp is no image's";
  }
  const pole_quad::FilterState& last = h.states_.back();
  ASSERT_EQ(last.state.size(),
            static_cast<std::size_t>(pole_quad::estimation::HorizontalEkf::kStateSize));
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
  EXPECT_EQ(tracker->at("frames_without_camera_info"), "5");
  EXPECT_EQ(tracker->at("camera_infos_applied"), "1");
  EXPECT_EQ(tracker->at("debug_images"), "0") << "drawn while nobody subscribed";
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

// A new calibration through the camera's set_camera_info (what cameracalibrator.py's COMMIT
// does): a wider lens, k1 = -0.3, fx 285, principal point moved. The test renders through that
// lens from the call on; the tracker's lines of the frames after it must be the new camera's
// ideal lines (the old calibration is pixels off) and the EKF's position must still be the truth
// (with the old fx it would be 5% off).
TEST(OnboardTracking, ACalibrationSetThroughSetCameraInfoReachesTheNextFrames) {
  Harness h;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ASSERT_TRUE(h.connected(15.0));
  std::vector<cv::Mat> nominal_frames;
  ASSERT_NO_FATAL_FAILURE(ros_test::renderHoverFrames(kX, kY, kZ, 9, 4, &nominal_frames));
  h.stream(nominal_frames, 1.0);

  pole_quad::geometry::CameraIntrinsics wide;
  wide.fx = wide.fy = 285.0;
  wide.u0 = 158.0;
  wide.v0 = 121.0;
  wide.distortion.k1 = -0.3;
  const pole_quad::sim::LensPostProcess lens(wide);
  pole_quad::sim::PoleRenderer renderer(lens.renderCamera(), pole_quad::geometry::PoleParams(),
                                        pole_quad::sim::RenderParams(), 3);
  std::mt19937 rng(4);
  std::vector<cv::Mat> wide_frames;
  pole_quad::sim::RenderedFrame f;
  const auto pose = pole_quad::sim::PoleRenderer::cameraPoseFromVehicle(kX, kY, kZ, 0, 0, 0);
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(pole_quad::sim::renderThroughLens(renderer, lens, pose, rng, &f));
    wide_frames.push_back(f.image.clone());
  }
  const std::array<pole_quad::geometry::ImageLine, 2> truth = f.truth;

  sensor_msgs::SetCameraInfo srv;
  srv.request.camera_info = Harness::nominalInfo();
  srv.request.camera_info.K = {285, 0, 158, 0, 285, 121, 0, 0, 1};
  srv.request.camera_info.P = {285, 0, 158, 0, 0, 285, 121, 0, 0, 0, 1, 0};
  srv.request.camera_info.D = {-0.3, 0, 0, 0, 0};
  ASSERT_TRUE(ros::service::call("/camera/set_camera_info", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.status_message;
  const ros::Time changed = ros::Time::now();
  h.stream(wide_frames, 2.0);
  ros::WallDuration(1.0).sleep();  // diagnostics
  spinner.stop();

  std::lock_guard<std::mutex> l(h.mutex_);
  // From the second frame on (the first one's camera_info may be overtaken by its image on
  // another connection): every frame tracked with the new lens.
  int after = 0, tracked = 0;
  double worst_px = 0.0;
  for (const auto& m : h.lines_) {
    if (m.header.stamp < changed + ros::Duration(1.5 / kImageRateHz)) continue;
    ++after;
    if (m.status == pole_quad::PoleLines::STATUS_LOST) continue;
    ++tracked;
    pole_quad::geometry::ImageLine got[2];
    got[0].alpha = m.left.alpha;
    got[0].beta = m.left.beta;
    got[1].alpha = m.right.alpha;
    got[1].beta = m.right.beta;
    for (int i = 0; i < 2; ++i) {
      for (double v : {0.0, 239.0}) {
        worst_px = std::max(worst_px,
                            std::fabs(got[i].columnAt(v, wide.v0) - truth[i].columnAt(v, wide.v0)));
      }
    }
  }
  ASSERT_GT(after, 0.8 * 2.0 * kImageRateHz);
  EXPECT_GE(tracked, after - 3) << "frames lost after the calibration changed";
  EXPECT_LT(worst_px, 0.3) << "px from the new camera's ideal lines";
  ASSERT_FALSE(h.states_.empty());
  const pole_quad::FilterState& last = h.states_.back();
  EXPECT_NEAR(last.state[0], kX, 0.03);
  EXPECT_NEAR(last.state[1], kY, 0.03);
  const auto* tracker = findStatus(h.diag_, "Pole tracker");
  ASSERT_NE(tracker, nullptr);
  EXPECT_EQ(tracker->at("camera_infos_applied"), "2");
  EXPECT_EQ(std::stod(tracker->at("camera_k1")), -0.3);
  EXPECT_EQ(std::stod(tracker->at("camera_fx")), 285.0);
  EXPECT_EQ(tracker->at("camera_info_refused"), "0");
  std::printf(
      "after set_camera_info (k1 -0.3, fx 285): %d of %d frames tracked, worst line "
      "error %.3f px; EKF x %.4f m, y %.4f m (truth %.2f, %.2f)\n",
      tracked, after, worst_px, last.state[0], last.state[1], kX, kY);
}

// The debug image: present at ~debug_image_rate_hz (10) while subscribed, bgr8 of the frame's
// size, stamped as an image; none drawn without a subscriber (first test).
TEST(OnboardTracking, DebugImageAtItsRateWhileSubscribed) {
  Harness h;
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<sensor_msgs::Image> debug;
  ros::Subscriber sub = nh.subscribe<sensor_msgs::Image>(
      "/pole_tracker/debug_image", 50, [&](const sensor_msgs::Image::ConstPtr& im) {
        std::lock_guard<std::mutex> l(m);
        debug.push_back(*im);
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ASSERT_TRUE(h.connected(15.0));
  ASSERT_TRUE(ros_test::waitFor(5.0, [&] { return sub.getNumPublishers() > 0; }));
  std::vector<cv::Mat> frames;
  ASSERT_NO_FATAL_FAILURE(ros_test::renderHoverFrames(kX, kY, kZ, 9, 4, &frames));
  const double duration_s = 3.0;
  h.stream(frames, duration_s);
  spinner.stop();
  std::lock_guard<std::mutex> l(m);
  std::lock_guard<std::mutex> l2(h.mutex_);
  ASSERT_GE(debug.size(), 2u);
  const double span_s = (debug.back().header.stamp - debug.front().header.stamp).toSec();
  const double rate = (debug.size() - 1) / span_s;
  EXPECT_NEAR(rate, 10.0, 1.0) << debug.size() << " debug images over " << span_s << " s";
  for (const auto& im : debug) {
    EXPECT_EQ(im.encoding, "bgr8");
    EXPECT_EQ(im.width, 320u);
    EXPECT_EQ(im.height, 240u);
    EXPECT_TRUE(h.image_stamps_.count(im.header.stamp.toSec())) << "a debug stamp is no image's";
  }
  std::printf("debug image: %zu at %.2f Hz over %.2f s (asked 10 Hz, images at %.0f Hz)\n",
              debug.size(), rate, span_s, kImageRateHz);
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_tracking_test");
}
