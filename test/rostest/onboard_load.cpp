// onboard_load.test: each onboard nodelet loaded in the manager of launch/onboard.launch and
// as a standalone node advertises its topics and services; the controller starts idle.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <set>
#include <string>
#include <vector>

namespace {

std::set<std::string> advertised() {
  ros::master::V_TopicInfo topics;
  std::set<std::string> names;
  if (ros::master::getTopics(topics)) {
    for (const auto& t : topics) names.insert(t.name);
  }
  return names;
}

// Waits up to timeout_s for all names; returns those still missing.
std::vector<std::string> waitForTopics(const std::vector<std::string>& wanted, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  std::vector<std::string> missing = wanted;
  while (ros::WallTime::now() < end) {
    const std::set<std::string> have = advertised();
    missing.clear();
    for (const auto& w : wanted) {
      if (!have.count(w)) missing.push_back(w);
    }
    if (missing.empty()) break;
    ros::WallDuration(0.1).sleep();
  }
  return missing;
}

std::vector<std::string> outputs(const std::string& ns, bool with_bridge) {
  std::vector<std::string> t = {
      ns + "/pole/lines",
      ns + "/estimation/horizontal",
      ns + "/estimation/horizontal/odometry",
      ns + "/estimation/altitude",
      ns + "/estimation/altitude/odometry",
      ns + "/mikrokopter/attitude_thrust_command",
      ns + "/control/mode",
      ns + "/pole_tracker/parameter_descriptions",
      ns + "/horizontal_ekf/parameter_descriptions",
      ns + "/altitude_kf/parameter_descriptions",
      ns + "/pole_controller/parameter_descriptions",
  };
  if (with_bridge) {
    t.push_back(ns + "/mikrokopter/imu");
    t.push_back(ns + "/mikrokopter/sonar");
    t.push_back(ns + "/mikrokopter/battery");
  }
  return t;
}

void expectAll(const std::vector<std::string>& missing) {
  std::string list;
  for (const auto& m : missing) list += " " + m;
  EXPECT_TRUE(missing.empty()) << "not advertised:" << list;
}

}  // namespace

TEST(OnboardLoad, NodeletsInTheManagerAdvertiseTheirTopics) {
  expectAll(waitForTopics(outputs("", true), 20.0));
  for (const char* s :
       {"/pole_controller/enable", "/pole_controller/set_parameters",
        "/pole_tracker/set_parameters", "/horizontal_ekf/set_parameters",
        "/altitude_kf/set_parameters", "/mikrokopter/mikrokopter_bridge/enable_external_control"}) {
    EXPECT_TRUE(ros::service::waitForService(s, ros::Duration(5.0))) << s;
  }
}

TEST(OnboardLoad, StandaloneNodesAdvertiseTheirTopics) {
  expectAll(waitForTopics(outputs("/standalone", false), 20.0));
  EXPECT_TRUE(
      ros::service::waitForService("/standalone/pole_controller/enable", ros::Duration(5.0)));
}

TEST(OnboardLoad, ControllerStartsIdle) {
  ros::NodeHandle nh;
  std::string mode;
  ros::Subscriber sub = nh.subscribe<std_msgs::String>(
      "/control/mode", 1, [&mode](const std_msgs::String::ConstPtr& m) { mode = m->data; });
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (mode.empty() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }
  EXPECT_EQ(mode, "idle");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "onboard_load_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
