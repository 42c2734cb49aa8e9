// onboard_joystick.test: the joystick shared-autonomy mode of PoleControllerNodelet.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>

#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "ros_test_helpers.h"

namespace {

class Harness {
 public:
  Harness() {
    joy_pub_ = nh_.advertise<sensor_msgs::Joy>("/joy", 10);
    setpoint_pub_ = nh_.advertise<geometry_msgs::PointStamped>("/control/setpoint", 2);
    mode_sub_ = nh_.subscribe("/control/mode", 10, &Harness::onMode, this);
    cmd_sub_ =
        nh_.subscribe("/mikrokopter/attitude_thrust_command", 100, &Harness::onCommand, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 50, &Harness::onDiag, this);
    joy_.axes.assign(8, 0.0f);
    joy_.buttons.assign(11, 0);
  }
  ~Harness() { stop(); }

  // Estimates at 100 Hz: hovering at the set-point (x -1.2, y 0, 0.6 m), vision fixes.
  void start() {
    running_ = true;
    thread_ = std::thread([this] {
      uint32_t n = 0;
      ros::WallRate rate(100.0);
      while (running_) {
        pole_quad::FilterState h;
        h.header.stamp = ros::Time::now();
        h.header.frame_id = "pole_ned";
        h.state = {-1.2, 0.0, 0.0, 0.0, 0.0, 0.0};
        h.updates = ++n;
        pole_quad::FilterState a;
        a.header.stamp = h.header.stamp;
        a.state = {-0.6, 0.0};
        a.updates = n;
        estimates_.altitude.publish(a);
        estimates_.horizontal.publish(h);
        {
          std::lock_guard<std::mutex> l(mu_);
          if (joy_on_ && n % 2 == 0) {
            joy_.header.stamp = h.header.stamp;
            joy_pub_.publish(joy_);
          }
        }
        rate.sleep();
      }
    });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  void pad(bool on, bool deadman, float left_up, int start, int back) {
    std::lock_guard<std::mutex> l(mu_);
    joy_on_ = on;
    joy_.buttons[4] = deadman ? 1 : 0;
    joy_.axes[1] = left_up;
    joy_.buttons[7] = start;
    joy_.buttons[6] = back;
  }
  std::string mode() {
    std::lock_guard<std::mutex> l(mu_);
    return mode_;
  }
  // A key of the controller's diagnostics, as published after `after`.
  double diag(const std::string& key, const ros::WallTime& after) {
    double value = std::nan("");
    ros_test::waitForLocked(
        mu_, 3.0,
        [&] {
          if (diag_rx_ <= after || !diag_.count(key)) return false;
          value = std::stod(diag_[key]);
          return true;
        },
        0.01);
    return value;
  }
  int invalidCommands() {
    std::lock_guard<std::mutex> l(mu_);
    return invalid_commands_;
  }
  ros::Publisher setpoint_pub_;

 private:
  void onMode(const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    mode_ = m->data;
  }
  void onCommand(const pole_quad::AttitudeThrustCommand::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    if (!m->valid) ++invalid_commands_;
  }
  void onDiag(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    for (const auto& s : m->status) {
      if (s.name.find("Pole controller") == std::string::npos) continue;
      for (const auto& kv : s.values) diag_[kv.key] = kv.value;
      diag_rx_ = ros::WallTime::now();
    }
  }

  ros::NodeHandle nh_;
  ros_test::EstimateFeed estimates_;
  ros::Publisher joy_pub_;
  ros::Subscriber mode_sub_, cmd_sub_, diag_sub_;
  std::mutex mu_;
  sensor_msgs::Joy joy_;
  bool joy_on_ = false;
  std::string mode_;
  int invalid_commands_ = 0;
  std::map<std::string, std::string> diag_;
  ros::WallTime diag_rx_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

void sleep(double s) { ros::WallDuration(s).sleep(); }

}  // namespace

TEST(OnboardJoystick, ThePadEnablesMovesFreezesAndDisables) {
  Harness h;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ASSERT_TRUE(ros::service::waitForService("/pole_controller/enable", ros::Duration(15.0)));
  h.start();
  sleep(0.5);
  EXPECT_EQ(h.mode(), "idle");

  h.pad(true, false, 0.0f, 1, 0);  // Start without LB
  sleep(0.3);
  EXPECT_EQ(h.mode(), "idle") << "enabled without the dead-man";
  h.pad(true, true, 0.0f, 0, 0);
  sleep(0.1);
  h.pad(true, true, 0.0f, 1, 0);  // LB + Start
  sleep(0.3);
  EXPECT_EQ(h.mode(), "servoing");
  const double h0 = h.diag("setpoint_height_m", ros::WallTime::now());
  EXPECT_NEAR(h0, 0.6, 1e-6) << "the set-point moved without the stick";

  // Full stick up for 2 s: 0.4 s slew to 0.2 m/s, then 1.6 s at it: 0.36 m.
  h.pad(true, true, 1.0f, 0, 0);
  sleep(2.0);
  h.pad(true, true, 0.0f, 0, 0);  // centred: slews down over 0.4 s (+0.04 m)
  sleep(0.6);
  const double h1 = h.diag("setpoint_height_m", ros::WallTime::now());
  EXPECT_NEAR(h1 - h0, 0.40, 0.04);

  // Stick up, then the Joy stream stops (the pad's link dropped): frozen 0.5 s later.
  h.pad(true, true, 1.0f, 0, 0);
  sleep(0.5);
  h.pad(false, true, 1.0f, 0, 0);
  sleep(1.0);
  const double h2 = h.diag("setpoint_height_m", ros::WallTime::now());
  sleep(0.5);
  const ros::WallTime t3 = ros::WallTime::now();
  const double h3 = h.diag("setpoint_height_m", t3);
  EXPECT_NEAR(h3, h2, 1e-6) << "the set-point kept moving without Joy messages";
  EXPECT_LT(h2 - h1, 0.2 * (0.5 + 0.5) + 0.03) << "moved beyond the 0.5 s timeout";
  EXPECT_EQ(h.diag("joy_timeouts", t3), 1.0);

  // control/setpoint is not the source in joystick mode.
  geometry_msgs::PointStamped sp;
  sp.header.frame_id = "pole";
  sp.point.x = -1.5;
  sp.point.z = 1.0;
  h.setpoint_pub_.publish(sp);
  sleep(0.3);
  EXPECT_EQ(h.diag("setpoints_ignored_joystick", ros::WallTime::now()), 1.0);
  EXPECT_NEAR(h.diag("setpoint_x_m", ros::WallTime::now()), -1.2, 1e-6);

  // Back: disabled, handed back at once.
  const int invalid0 = h.invalidCommands();
  h.pad(true, false, 0.0f, 0, 1);
  sleep(0.3);
  EXPECT_EQ(h.mode(), "idle");
  EXPECT_EQ(h.invalidCommands(), invalid0 + 1);
  h.stop();
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_joystick_test");
}
