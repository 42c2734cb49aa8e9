// onboard_odometry_input.test: the pole controller nodelet on nav_msgs/Odometry
// (~estimate_input odometry): it subscribes the odometry and not FilterState, servoes on it with
// the estimate's stamps, and refuses bad odometry (counted by kind in its diagnostics, no cycle,
// never a NaN command).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/PoleLines.h"
#include "ros_adapters/ros_conventions.h"
#include "ros_test_helpers.h"

namespace rc = pole_quad::ros_conventions;

namespace {

class OdometryFeeder {
 public:
  OdometryFeeder() {
    cmd_sub_ =
        nh_.subscribe("/mikrokopter/attitude_thrust_command", 1000, &OdometryFeeder::command, this);
    mode_sub_ = nh_.subscribe("/control/mode", 10, &OdometryFeeder::mode, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 50, &OdometryFeeder::diagnostics, this);
  }

  // One cycle: altitude odometry, the lines, then the horizontal odometry (spoiled by `spoil`
  // when given: no lines then, and the stamp is remembered as a bad one). W (-1.15, 0.02) 0.6 m
  // high, moving slowly, heading 0.7 rad, tilted 0.05 rad.
  void publish(void (*spoil)(nav_msgs::Odometry*) = nullptr) {
    const ros::Time stamp = ros::Time::now();
    rc::PaperPose p;
    p.position_m << -1.15, 0.02, -0.6;
    p.velocity_mps << 0.01, -0.02, 0.005;
    p.attitude_rad << 0.05, -0.03, 0.7;
    nav_msgs::Odometry a = message(stamp);
    rc::PaperPose pa = p;
    pa.attitude_rad.z() = 0.0;
    rc::fillOdometry(pa, &a);
    altitude_pub_.publish(a);
    nav_msgs::Odometry h = message(stamp);
    rc::fillOdometry(p, &h);
    if (spoil) {
      spoil(&h);
      std::lock_guard<std::mutex> l(mutex_);
      bad_stamps_.insert(stamp.toSec());
    } else {
      publishLines(stamp);
    }
    horizontal_pub_.publish(h);
  }

  void run(double seconds, void (*spoil)(nav_msgs::Odometry*) = nullptr, int every = 0,
           int* spoiled = nullptr) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    for (int k = 1; ros::WallTime::now() < end; ++k) {
      const bool bad = spoil && every > 0 && k % every == 0;
      publish(bad ? spoil : nullptr);
      if (bad && spoiled) ++*spoiled;
      ros::WallDuration(0.01).sleep();
    }
  }

  std::map<double, pole_quad::AttitudeThrustCommand> commands() {
    std::lock_guard<std::mutex> l(mutex_);
    return commands_;
  }
  std::set<double> badStamps() {
    std::lock_guard<std::mutex> l(mutex_);
    return bad_stamps_;
  }
  std::string lastMode() {
    std::lock_guard<std::mutex> l(mutex_);
    return mode_;
  }
  std::string diag(const std::string& key) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& st : diag_) {
      if (st.first.find("pole_controller") == std::string::npos) continue;
      const auto it = st.second.find(key);
      if (it != st.second.end()) return it->second;
    }
    return "";
  }
  long diagCount(const std::string& key) { return std::atol(diag(key).c_str()); }
  void clearDiagnostics() {
    std::lock_guard<std::mutex> l(mutex_);
    diag_.clear();
  }

  ros::NodeHandle nh_;
  ros::Publisher horizontal_pub_ =
      nh_.advertise<nav_msgs::Odometry>("/estimation/horizontal/odometry", 10);
  ros::Publisher altitude_pub_ =
      nh_.advertise<nav_msgs::Odometry>("/estimation/altitude/odometry", 10);
  ros::Publisher filter_state_pub_ =
      nh_.advertise<pole_quad::FilterState>("/estimation/horizontal", 10);
  ros::Publisher lines_pub_ = nh_.advertise<pole_quad::PoleLines>("/pole/lines", 10);

 private:
  static nav_msgs::Odometry message(const ros::Time& stamp) {
    nav_msgs::Odometry o;
    o.header.stamp = stamp;
    o.header.frame_id = "pole";
    o.child_frame_id = "base_link";
    return o;
  }
  // The edges seen from (-1.15, 0.02), level (the keep-out monitor and the pre-flight check
  // compare their range with the estimate's).
  void publishLines(const ros::Time& stamp) {
    pole_quad::PoleLines l;
    if (ros_test::poleLinesSeenFrom(-1.15, 0.02, stamp, &l)) lines_pub_.publish(l);
  }
  void command(const pole_quad::AttitudeThrustCommand::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    commands_[m->header.stamp.toSec()] = *m;
  }
  void mode(const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    mode_ = m->data;
  }
  void diagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    ros_test::storeDiagnostics(*m, &diag_);
  }

  ros::Subscriber cmd_sub_, mode_sub_, diag_sub_;
  std::mutex mutex_;
  std::map<double, pole_quad::AttitudeThrustCommand> commands_;
  std::set<double> bad_stamps_;
  std::string mode_;
  ros_test::Diagnostics diag_;
};

void wrongFrame(nav_msgs::Odometry* m) { m->header.frame_id = "pole_ned"; }
void wrongChild(nav_msgs::Odometry* m) { m->child_frame_id = "odom"; }
void nanPosition(nav_msgs::Odometry* m) { m->pose.pose.position.x = std::nan(""); }
void zeroQuaternion(nav_msgs::Odometry* m) {
  m->pose.pose.orientation.w = m->pose.pose.orientation.x = 0.0;
  m->pose.pose.orientation.y = m->pose.pose.orientation.z = 0.0;
}
void longQuaternion(nav_msgs::Odometry* m) { m->pose.pose.orientation.w *= 1.5; }

}  // namespace

TEST(OnboardOdometryInput, ServoesOnOdometryAndCountsEachBadMessage) {
  OdometryFeeder f;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(ros::service::waitForService("/pole_controller/enable", ros::Duration(15.0)));
  ASSERT_TRUE(ros_test::waitFor(5.0, [&] {
    return f.horizontal_pub_.getNumSubscribers() > 0 && f.altitude_pub_.getNumSubscribers() > 0;
  })) << "the controller did not subscribe the odometry";
  EXPECT_EQ(f.filter_state_pub_.getNumSubscribers(), 0u) << "FilterState subscribed too";

  f.run(1.0);
  ASSERT_TRUE(ros_test::callSetBool("/pole_controller/enable", true));
  f.run(1.5);
  EXPECT_EQ(f.lastMode(), "servoing");
  const std::size_t good = f.commands().size();
  EXPECT_GT(good, 100u);  // 1.5 s at 100 Hz, whatever a loaded machine drops

  // Every 5th horizontal odometry spoiled, one kind after another.
  int frame = 0, non_finite = 0, quaternion = 0;
  f.run(0.6, wrongFrame, 5, &frame);
  f.run(0.6, wrongChild, 5, &frame);
  f.run(0.6, nanPosition, 5, &non_finite);
  f.run(0.6, zeroQuaternion, 5, &quaternion);
  f.run(0.6, longQuaternion, 5, &quaternion);
  f.clearDiagnostics();
  f.run(2.5);  // past a diagnostics period, still servoing
  EXPECT_EQ(f.lastMode(), "servoing");

  const std::map<double, pole_quad::AttitudeThrustCommand> commands = f.commands();
  const std::set<double> bad = f.badStamps();
  int at_bad = 0, non_finite_commands = 0;
  for (const auto& c : commands) {
    at_bad += bad.count(c.first) > 0;
    non_finite_commands += !(std::isfinite(c.second.roll) && std::isfinite(c.second.pitch) &&
                             std::isfinite(c.second.thrust));
  }
  EXPECT_EQ(at_bad, 0) << "a refused odometry ran a cycle";
  EXPECT_EQ(non_finite_commands, 0);
  EXPECT_GT(commands.size(), good + 300);

  ASSERT_TRUE(ros_test::waitFor(3.0, [&] { return !f.diag("odometry_refused_frame").empty(); }));
  std::printf(
      "sent bad: frame %d, non-finite %d, quaternion %d; counted %ld, %ld, %ld; %zu commands\n",
      frame, non_finite, quaternion, f.diagCount("odometry_refused_frame"),
      f.diagCount("odometry_refused_non_finite"), f.diagCount("odometry_refused_quaternion"),
      commands.size());
  EXPECT_EQ(f.diag("estimate_input"), "odometry");
  // Each message sent is counted once (the subscriber's queue of 5 does not overflow at 100 Hz).
  EXPECT_EQ(f.diagCount("odometry_refused_frame"), frame);
  EXPECT_EQ(f.diagCount("odometry_refused_non_finite"), non_finite);
  EXPECT_EQ(f.diagCount("odometry_refused_quaternion"), quaternion);
  EXPECT_GT(f.diagCount("odometry_vision_fixes"), 100);
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_odometry_input_test");
}
