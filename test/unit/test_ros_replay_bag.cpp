// replay_flight on a bag of simulated sensor data written with the rosbag C++ API (rendered
// images, IMU, sonar, exact truth): the replay is bit-identical run to run, replaying the
// re-tracked lines gives the same states as re-tracking, the estimates follow the truth,
// and evaluate_flight judges the replayed bag.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/geometry/rotations.h"
#include "pole_quad/sim/closed_loop_sim.h"
#include "pole_quad/sim/lens_distortion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/sensor_models.h"
#include "test_sway_trajectory.h"

namespace sim = pole_quad::sim;
using sway_test::stateAt;

namespace {

const double kStart = 50.0, kDuration = 4.0;

void writeSensorBag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const sim::ClosedLoopConfig cfg;
  sim::SensorModels sensors(cfg.imu, cfg.sonar, cfg.plant.battery, cfg.plant.gravity_mps2, 11);
  sim::PoleRenderer renderer(cfg.camera, cfg.pole, cfg.render, 3);
  std::mt19937 rng(5);
  const int steps = static_cast<int>(kDuration * 1000);
  for (int k = 0; k < steps; ++k) {  // 1 ms ticks: camera 100 Hz, IMU ~70 Hz, sonar 20 Hz
    const double t = k * 0.001;
    const ros::Time stamp(kStart + t);
    const sim::PlantState s = stateAt(t);
    if (k % 14 == 0) {
      const pole_quad::estimation::ImuSample imu = sensors.imu(s);
      sensor_msgs::Imu m;
      m.header.stamp = stamp;
      m.header.frame_id = "mk_body_frd";
      const Eigen::Quaterniond q(pole_quad::geometry::worldFromBody(
          imu.attitude_rad.x(), imu.attitude_rad.y(), imu.attitude_rad.z()));
      m.orientation.w = q.w();
      m.orientation.x = q.x();
      m.orientation.y = q.y();
      m.orientation.z = q.z();
      m.angular_velocity.x = imu.body_rates_radps.x();
      m.angular_velocity.y = imu.body_rates_radps.y();
      m.angular_velocity.z = imu.body_rates_radps.z();
      m.linear_acceleration.x = imu.specific_force_mps2.x();
      m.linear_acceleration.y = imu.specific_force_mps2.y();
      m.linear_acceleration.z = imu.specific_force_mps2.z();
      bag.write("/mikrokopter/imu", stamp, m);
    }
    if (k % 50 == 7) {
      sensor_msgs::Range r;
      r.header.stamp = stamp;
      r.range = static_cast<float>(sensors.sonarRaw(s));
      bag.write("/mikrokopter/sonar", stamp, r);
    }
    if (k % 10 == 3) {
      sim::RenderedFrame f;
      renderer.render(sim::PoleRenderer::cameraPoseFromVehicle(s.position_m.x(), s.position_m.y(),
                                                               s.position_m.z(), 0.0, 0.0, 0.0),
                      rng, &f);
      sensor_msgs::Image im;
      im.header.stamp = stamp;
      im.header.frame_id = "camera_optical";
      im.height = f.image.rows;
      im.width = f.image.cols;
      im.encoding = "mono8";
      im.step = f.image.cols;
      im.data.assign(f.image.data, f.image.data + f.image.total());
      bag.write("/camera/image_raw", stamp, im);
      nav_msgs::Odometry g;  // exact truth, REP-103 (level: orientation identity)
      g.header.stamp = stamp;
      g.header.frame_id = "pole";
      g.pose.pose.position.x = s.position_m.x();
      g.pose.pose.position.y = -s.position_m.y();
      g.pose.pose.position.z = -s.position_m.z();
      g.pose.pose.orientation.w = 1.0;
      g.twist.twist.linear.x = s.velocity_mps.x();
      g.twist.twist.linear.y = -s.velocity_mps.y();
      g.twist.twist.linear.z = -s.velocity_mps.z();
      bag.write("/sim/ground_truth", stamp, g);
    }
  }
  bag.close();
}

// 2 s of images only (a k1 = -0.3 lens, the pole 14 deg off the image centre so that the lens
// moves its edges by pixels), and IMU and sonar for the replay; with_info: the driver's
// camera/camera_info with that D beside every image. *truth: the ideal image's lines by stamp.
void writeLensBag(const std::string& path, bool with_info,
                  std::map<double, std::array<pole_quad::geometry::ImageLine, 2>>* truth) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const sim::ClosedLoopConfig cfg;
  pole_quad::geometry::CameraIntrinsics camera = cfg.camera;
  camera.distortion.k1 = -0.3;
  const sim::LensPostProcess lens(camera);
  sim::SensorModels sensors(cfg.imu, cfg.sonar, cfg.plant.battery, cfg.plant.gravity_mps2, 11);
  sim::PoleRenderer renderer(lens.renderCamera(), cfg.pole, cfg.render, 3);
  std::mt19937 rng(5);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.001;
    const ros::Time stamp(kStart + t);
    sim::PlantState s = stateAt(t);
    if (k % 14 == 0) {
      const pole_quad::estimation::ImuSample imu = sensors.imu(s);
      sensor_msgs::Imu m;
      m.header.stamp = stamp;
      m.header.frame_id = "mk_body_frd";
      m.orientation.w = 1.0;
      m.linear_acceleration.z = imu.specific_force_mps2.z();
      bag.write("/mikrokopter/imu", stamp, m);
    }
    if (k % 50 == 7) {
      sensor_msgs::Range r;
      r.header.stamp = stamp;
      r.range = static_cast<float>(sensors.sonarRaw(s));
      bag.write("/mikrokopter/sonar", stamp, r);
    }
    if (k % 10 == 3) {
      sim::RenderedFrame f;
      sim::renderThroughLens(
          renderer, lens,
          sim::PoleRenderer::cameraPoseFromVehicle(s.position_m.x(), s.position_m.y(),
                                                   s.position_m.z(), 0.0, 0.0, 0.25),
          rng, &f);
      (*truth)[stamp.toSec()] = f.truth;
      sensor_msgs::Image im;
      im.header.stamp = stamp;
      im.header.frame_id = "camera_optical";
      im.height = f.image.rows;
      im.width = f.image.cols;
      im.encoding = "mono8";
      im.step = f.image.cols;
      im.data.assign(f.image.data, f.image.data + f.image.total());
      bag.write("/camera/image_raw", stamp, im);
      if (with_info) {
        sensor_msgs::CameraInfo ci;
        ci.header = im.header;
        ci.width = camera.width;
        ci.height = camera.height;
        ci.distortion_model = "plumb_bob";
        ci.D = {camera.distortion.k1, 0.0, 0.0, 0.0, 0.0};
        ci.K = {camera.fx, 0.0, camera.u0, 0.0, camera.fy, camera.v0, 0.0, 0.0, 1.0};
        bag.write("/camera/camera_info", stamp, ci);
      }
    }
  }
  bag.close();
}

int run(const std::string& tool, const std::string& args, std::string* output) {
  const std::string log = ::testing::TempDir() + "/" + tool + ".log";
  const std::string cmd =
      std::string(POLE_QUAD_TOOL_DIR) + "/" + tool + " " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  *output = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<pole_quad::FilterState> states(const std::string& path, const std::string& topic) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::vector<pole_quad::FilterState> out;
  for (const rosbag::MessageInstance& mi : view) {
    const auto m = mi.instantiate<pole_quad::FilterState>();
    if (m) out.push_back(*m);
  }
  return out;
}

class ReplayBag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ::testing::TempDir() + "/replay_bag";
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
    writeSensorBag(dir_ + "/sensors.bag");
    config_ = std::string(POLE_QUAD_SOURCE_DIR) + "/config";
  }
  static std::string dir_, config_;
};
std::string ReplayBag::dir_, ReplayBag::config_;

}  // namespace

TEST_F(ReplayBag, RetrackingIsBitIdenticalAndFollowsTheTruth) {
  std::string out;
  ASSERT_EQ(
      run("replay_flight",
          dir_ + "/sensors.bag --retrack --config " + config_ + " --out " + dir_ + "/a.bag", &out),
      0)
      << out;
  EXPECT_NE(out.find("with re-tracking"), std::string::npos) << out;
  ASSERT_EQ(
      run("replay_flight",
          dir_ + "/sensors.bag --retrack --config " + config_ + " --out " + dir_ + "/b.bag", &out),
      0)
      << out;
  const auto a = states(dir_ + "/a.bag", "/estimation/horizontal");
  const auto b = states(dir_ + "/b.bag", "/estimation/horizontal");
  ASSERT_GT(a.size(), 380u);  // 400 frames, the first ones before the filter starts
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].header.stamp, b[i].header.stamp) << i;
    ASSERT_EQ(a[i].state, b[i].state) << i;  // exact, not approximate
    ASSERT_EQ(a[i].covariance, b[i].covariance) << i;
  }
  // The last estimate against the truth of the synthetic sway.
  const pole_quad::FilterState& last = a.back();
  const sim::PlantState s = stateAt(last.header.stamp.toSec() - kStart);
  EXPECT_NEAR(last.state[0], s.position_m.x(), 0.03);
  EXPECT_NEAR(last.state[1], s.position_m.y(), 0.03);
  const auto alt = states(dir_ + "/a.bag", "/estimation/altitude");
  ASSERT_GT(alt.size(), 200u);
  EXPECT_NEAR(alt.back().state[0], -1.0, 0.03);
  // Images are not copied by default; the replayed lines are there.
  rosbag::Bag bag(dir_ + "/a.bag", rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery("/camera/image_raw")).size(), 0u);
  EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery("/pole/lines")).size(), 400u);
}

TEST_F(ReplayBag, RecordedLinesGiveTheSameStatesAsRetracking) {
  std::string out;
  ASSERT_EQ(
      run("replay_flight",
          dir_ + "/sensors.bag --retrack --config " + config_ + " --out " + dir_ + "/c.bag", &out),
      0)
      << out;
  // c.bag holds the re-tracked lines but no images: replay them as recorded lines.
  ASSERT_EQ(
      run("replay_flight", dir_ + "/c.bag --config " + config_ + " --out " + dir_ + "/", &out), 0)
      << out;
  const auto a = states(dir_ + "/c.bag", "/estimation/horizontal");
  const auto b = states(dir_ + "/c_replay.bag", "/estimation/horizontal");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].state, b[i].state) << i;
  // The states c.bag carried are kept apart under recorded/.
  EXPECT_EQ(states(dir_ + "/c_replay.bag", "/recorded/estimation/horizontal").size(), a.size());
}

TEST_F(ReplayBag, EvaluateFlightJudgesTheReplay) {
  std::string out;
  ASSERT_EQ(
      run("replay_flight",
          dir_ + "/sensors.bag --retrack --config " + config_ + " --out " + dir_ + "/e.bag", &out),
      0)
      << out;
  const int rc =
      run("evaluate_flight",
          dir_ + "/e.bag --truth ground_truth --interval 1 4 --out " + dir_ + "/eval", &out);
  EXPECT_EQ(rc, 2) << out;  // judged, but no set-point, mode or Vicon: named
  EXPECT_NE(out.find("no control/setpoint"), std::string::npos) << out;
  cv::FileStorage fs(dir_ + "/eval/metrics.json",
                     cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  ASSERT_TRUE(fs.isOpened());
  const cv::FileNode t1 = fs["flights"][0]["table1"];
  EXPECT_LT(static_cast<double>(t1["x"]), 0.03);
  EXPECT_LT(static_cast<double>(t1["y"]), 0.03);
  EXPECT_LT(static_cast<double>(t1["z"]), 0.03);
}

// Re-tracking uses the bag's camera/camera_info, D included, as the tracker nodelet does:
// lines within 0.3 px of the ideal image's truth; a bag without it falls back to the config's
// K alone (an ideal lens), and the lines are pixels off or lost.
TEST_F(ReplayBag, RetrackingUsesTheBagsCameraInfoDistortion) {
  std::map<double, std::array<pole_quad::geometry::ImageLine, 2>> truth;
  writeLensBag(dir_ + "/lens.bag", true, &truth);
  writeLensBag(dir_ + "/lens_no_info.bag", false, &truth);
  double worst[2] = {0.0, 0.0};
  int valid[2] = {0, 0};
  const char* names[2] = {"lens", "lens_no_info"};
  for (int b = 0; b < 2; ++b) {
    std::string out;
    ASSERT_EQ(run("replay_flight",
                  dir_ + "/" + names[b] + ".bag --retrack --config " + config_ + " --out " + dir_ +
                      "/" + names[b] + "_r.bag",
                  &out),
              0)
        << out;
    EXPECT_NE(out.find(b == 0 ? "calibration: camera/camera_info 320x240" : "calibration: config"),
              std::string::npos)
        << out;
    if (b == 0) EXPECT_NE(out.find("D -0.3 0 0 0 0"), std::string::npos) << out;
    rosbag::Bag bag(dir_ + "/" + names[b] + "_r.bag", rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& mi : rosbag::View(bag, rosbag::TopicQuery("/pole/lines"))) {
      const auto m = mi.instantiate<pole_quad::PoleLines>();
      ASSERT_TRUE(m);
      if (m->status == pole_quad::PoleLines::STATUS_LOST) continue;
      const auto it = truth.find(m->header.stamp.toSec());
      ASSERT_NE(it, truth.end());
      ++valid[b];
      worst[b] = std::max({worst[b], std::abs(m->left.beta - it->second[0].beta),
                           std::abs(m->right.beta - it->second[1].beta)});
    }
  }
  EXPECT_EQ(valid[0], 200);
  EXPECT_LT(worst[0], 0.3);
  EXPECT_TRUE(valid[1] < 200 || worst[1] > 1.0) << "without D: worst " << worst[1] << " px";
}

TEST_F(ReplayBag, MissingInputsAreNamed) {
  std::string out;
  // Replaying without --retrack a bag that has images but no pole/lines: named, exit 2.
  EXPECT_EQ(
      run("replay_flight",
          dir_ + "/sensors.bag --config " + config_ + " --out " + dir_ + "/no_lines.bag", &out),
      2);
  EXPECT_NE(out.find("has no pole/lines"), std::string::npos) << out;
  EXPECT_EQ(run("replay_flight", dir_ + "/nothing.bag --out " + dir_ + "/x.bag", &out), 1);
  EXPECT_NE(out.find("cannot open bag"), std::string::npos) << out;
  {  // cut short: refused by the structural check, no crash inside rosbag
    std::ifstream in(dir_ + "/sensors.bag", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir_ + "/cut.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  EXPECT_EQ(run("replay_flight",
                dir_ + "/cut.bag --config " + config_ + " --out " + dir_ + "/x.bag", &out),
            1);
  EXPECT_NE(out.find("cannot open bag"), std::string::npos) << out;
  EXPECT_EQ(run("replay_flight",
                dir_ + "/sensors.bag --config /nonexistent --out " + dir_ + "/x.bag", &out),
            1);
  EXPECT_NE(out.find("cannot open /nonexistent/pole_tracker.yaml"), std::string::npos) << out;
  EXPECT_EQ(
      run("replay_flight", dir_ + "/sensors.bag --imu-frame enu --out " + dir_ + "/x.bag", &out),
      1);
}
