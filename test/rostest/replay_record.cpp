// replay_record.test: launch/record.launch records what replay_flight and evaluate_flight
// need, splits by size, and leaves bags that rosbag check accepts.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/String.h>
#include <sys/wait.h>

#include <boost/filesystem.hpp>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"

namespace fs = boost::filesystem;

namespace {

std::vector<std::string> bagsWithPrefix(const std::string& prefix, bool* active) {
  std::vector<std::string> out;
  *active = false;
  const fs::path dir = fs::path(prefix).parent_path();
  const std::string stem = fs::path(prefix).filename().string();
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(stem + "_", 0) != 0) continue;
    if (e.path().extension() == ".active") *active = true;
    if (e.path().extension() == ".bag") out.push_back(e.path().string());
  }
  return out;
}

}  // namespace

TEST(ReplayRecord, RecordsEveryTopicSplitAndChecked) {
  ros::NodeHandle nh, pnh("~");
  std::string prefix;
  ASSERT_TRUE(pnh.getParam("prefix", prefix));
  ros::Publisher image = nh.advertise<sensor_msgs::Image>("camera/image_raw", 50);
  ros::Publisher imu = nh.advertise<sensor_msgs::Imu>("mikrokopter/imu", 50);
  ros::Publisher sonar = nh.advertise<sensor_msgs::Range>("mikrokopter/sonar", 50);
  ros::Publisher lines = nh.advertise<pole_quad::PoleLines>("pole/lines", 50);
  ros::Publisher horizontal = nh.advertise<pole_quad::FilterState>("estimation/horizontal", 50);
  ros::Publisher altitude = nh.advertise<pole_quad::FilterState>("estimation/altitude", 50);
  ros::Publisher setpoint = nh.advertise<geometry_msgs::PointStamped>("control/setpoint", 5);
  ros::Publisher mode = nh.advertise<std_msgs::String>("control/mode", 1, true);
  ros::Publisher vicon =
      nh.advertise<geometry_msgs::TransformStamped>("/vicon/pole_quad/pole_quad", 50);
  const std::vector<ros::Publisher*> all = {&image,    &imu,      &sonar, &lines, &horizontal,
                                            &altitude, &setpoint, &mode,  &vicon};
  // rosbag record subscribes once it has seen each topic advertised.
  const ros::WallTime t0 = ros::WallTime::now();
  bool connected = false;
  while (!connected && (ros::WallTime::now() - t0).toSec() < 30.0) {
    connected = true;
    for (ros::Publisher* p : all) connected &= p->getNumSubscribers() > 0;
    ros::WallDuration(0.1).sleep();
  }
  ASSERT_TRUE(connected) << "the recorder did not subscribe to every topic";
  std_msgs::String m;
  m.data = "servoing";
  mode.publish(m);
  geometry_msgs::PointStamped sp;
  sp.header.stamp = ros::Time::now();
  sp.header.frame_id = "pole";
  sp.point.x = -1.2;
  sp.point.z = 1.0;
  setpoint.publish(sp);
  std::mt19937 rng(3);
  for (int k = 0; k < 40; ++k) {
    const ros::Time now = ros::Time::now();
    sensor_msgs::Image im;
    im.header.stamp = now;
    im.height = 240;
    im.width = 320;
    im.encoding = "mono8";
    im.step = 320;
    im.data.resize(320 * 240);  // noise: lz4 must not shrink it below the split size
    for (auto& px : im.data) px = static_cast<uint8_t>(rng());
    image.publish(im);
    sensor_msgs::Imu i;
    i.header.stamp = now;
    i.orientation.w = 1.0;
    imu.publish(i);
    sensor_msgs::Range r;
    r.header.stamp = now;
    r.range = 1.0;
    sonar.publish(r);
    pole_quad::PoleLines l;
    l.header.stamp = now;
    l.status = pole_quad::PoleLines::STATUS_TRACKING;
    lines.publish(l);
    pole_quad::FilterState h;
    h.header.stamp = now;
    h.state = {-1.2, 0.0, 0.0, 0.0, 0.0, 0.0};
    h.covariance.assign(36, 0.0);
    for (int d = 0; d < 6; ++d) h.covariance[7 * d] = 1e-4;
    horizontal.publish(h);
    pole_quad::FilterState a;
    a.header.stamp = now;
    a.state = {-1.0, 0.0};
    a.covariance = {1e-4, 0.0, 0.0, 1e-4};
    altitude.publish(a);
    geometry_msgs::TransformStamped v;
    v.header.stamp = now;
    v.header.frame_id = "vicon_world";
    v.transform.rotation.w = 1.0;
    vicon.publish(v);
    ros::WallDuration(0.02).sleep();
  }
  ros::WallDuration(1.0).sleep();  // let the recorder write the last messages
  ASSERT_EQ(std::system("rosnode kill /flight_recorder > /dev/null 2>&1"), 0);
  std::vector<std::string> bags;
  bool active = true;
  const ros::WallTime t1 = ros::WallTime::now();
  while ((ros::WallTime::now() - t1).toSec() < 20.0) {
    bags = bagsWithPrefix(prefix, &active);
    if (!active && !bags.empty()) break;
    ros::WallDuration(0.2).sleep();
  }
  ASSERT_FALSE(active) << "the recorder left a .active bag";
  EXPECT_GE(bags.size(), 2u) << "3 MB of images split at 1 MB";
  std::map<std::string, int> counts;
  for (const std::string& b : bags) {
    EXPECT_EQ(std::system(("rosbag check " + b + " > /dev/null 2>&1").c_str()), 0) << b;
    rosbag::Bag bag(b, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& mi : rosbag::View(bag)) {
      std::string t = mi.getTopic();
      if (!t.empty() && t[0] == '/') t = t.substr(1);
      ++counts[t];
    }
  }
  for (const char* t :
       {"camera/image_raw", "mikrokopter/imu", "mikrokopter/sonar", "pole/lines",
        "estimation/horizontal", "estimation/altitude", "vicon/pole_quad/pole_quad"}) {
    EXPECT_EQ(counts[t], 40) << t;
  }
  EXPECT_EQ(counts["control/setpoint"], 1);
  EXPECT_GE(counts["control/mode"], 1);
  for (const std::string& b : bags) fs::remove(b);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "replay_record_test");
  return RUN_ALL_TESTS();
}
