// replay_flight on a bag of simulated sensor data written with the rosbag C++ API (rendered
// images, IMU, sonar, exact truth): the replay is bit-identical run to run, replaying the
// re-tracked lines gives the same states as re-tracking, the estimates follow the truth,
// and evaluate_flight judges the replayed bag.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/geometry/rotations.h"
#include "pole_quad/sim/closed_loop_sim.h"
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
