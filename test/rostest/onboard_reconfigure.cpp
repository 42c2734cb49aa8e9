// onboard_reconfigure.test: a dynamic_reconfigure change of a controller gain takes effect at
// the next cycle without a jump in the command (blended in over gain_transition_s),
// commands are stamped with the estimate's stamp, nothing before ~enable; control/
// desired_velocity carries the position loop's velocity set-point with the command's stamp.
#include <dynamic_reconfigure/client.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <vector>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "pole_quad/PoleControllerConfig.h"
#include "pole_quad/PoleLines.h"
#include "ros_test_helpers.h"

namespace {

class Feeder {
 public:
  Feeder() {
    cmd_sub_ = nh_.subscribe("/mikrokopter/attitude_thrust_command", 1000, &Feeder::command, this);
    mode_sub_ = nh_.subscribe("/control/mode", 10, &Feeder::mode, this);
    velocity_sub_ =
        nh_.subscribe("/control/desired_velocity", 1000, &Feeder::desiredVelocity, this);
  }

  // One cycle's estimates: 5 cm short of the set-point x = -1.2 m, at rest, 0.6 m high.
  ros::Time publish() {
    const ros::Time stamp = ros::Time::now();
    pole_quad::FilterState a;
    a.header.stamp = stamp;
    a.state = {-0.6, 0.0};
    a.covariance = {1e-4, 0, 0, 1e-4};
    estimates_.altitude.publish(a);
    if (!horizontal_) return stamp;
    pole_quad::FilterState h;
    h.header.stamp = stamp;
    h.state = {-1.15, 0.0, 0.0, 0.0, 0.0, 0.0};
    h.covariance.assign(36, 0.0);
    if (fix_) ++updates_;  // a vision fix: the EKF's line-update count grows
    h.updates = updates_;
    estimates_.horizontal.publish(h);
    if (fix_ && lines_) publishLines(stamp);
    return stamp;
  }

  // The tracker's edges of the pole seen from the estimate's (-1.15, 0), level, facing it (the
  // controller's keep-out monitor and its pre-flight check compare them with the estimate).
  void publishLines(const ros::Time& stamp) {
    pole_quad::PoleLines l;
    if (ros_test::poleLinesSeenFrom(-1.15, 0.0, stamp, &l)) lines_pub_.publish(l);
  }

  // The controller up: its enable service (false if it never came), then (up to 5 s) its
  // subscription to the estimates.
  bool waitForController() {
    if (!ros::service::waitForService("/pole_controller/enable", ros::Duration(15.0))) return false;
    ros_test::waitFor(5.0, [this] { return estimates_.horizontal.getNumSubscribers() > 0; });
    return true;
  }

  void run(double seconds, std::vector<ros::Time>* stamps) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      const ros::Time s = publish();
      if (stamps) stamps->push_back(s);
      ros::WallDuration(0.01).sleep();
    }
  }

  std::map<double, pole_quad::AttitudeThrustCommand> commands() {
    std::lock_guard<std::mutex> l(mutex_);
    return commands_;
  }
  std::vector<std::string> modes() {
    std::lock_guard<std::mutex> l(mutex_);
    return modes_;
  }
  std::map<double, geometry_msgs::Vector3Stamped> desiredVelocities() {
    std::lock_guard<std::mutex> l(mutex_);
    return velocities_;
  }
  ros::NodeHandle nh_;
  ros_test::EstimateFeed estimates_;
  ros::Publisher lines_pub_ = nh_.advertise<pole_quad::PoleLines>("/pole/lines", 10);
  bool fix_ = true, horizontal_ = true, lines_ = true;

 private:
  void command(const pole_quad::AttitudeThrustCommand::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    commands_[m->header.stamp.toSec()] = *m;
  }
  void desiredVelocity(const geometry_msgs::Vector3Stamped::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    velocities_[m->header.stamp.toSec()] = *m;
  }
  void mode(const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    modes_.push_back(m->data);
  }
  ros::Subscriber cmd_sub_, mode_sub_, velocity_sub_;
  std::mutex mutex_;
  std::map<double, pole_quad::AttitudeThrustCommand> commands_;
  std::vector<std::string> modes_;
  std::map<double, geometry_msgs::Vector3Stamped> velocities_;
  uint32_t updates_ = 0;
};

bool enable(bool on) { return ros_test::callSetBool("/pole_controller/enable", on); }

// The value the controller answers a change with (NaN: the call failed).
double answered(const std::string& name, double value) {
  dynamic_reconfigure::Config answer;
  if (!ros_test::setParameter("/pole_controller", name, value, &answer)) return std::nan("");
  for (const auto& d : answer.doubles) {
    if (d.name == name) return d.value;
  }
  return std::nan("");
}

// True when the controller took the gain and reports it back.
bool setGain(const std::string& name, double value) {
  return std::fabs(answered(name, value) - value) < 1e-12;
}

// The ~enable service's answer.
std_srvs::SetBool::Response callEnable(bool on) {
  std_srvs::SetBool s;
  s.request.data = on;
  if (!ros::service::call("/pole_controller/enable", s)) s.response.message = "call failed";
  return s.response;
}

}  // namespace

TEST(OnboardReconfigure, GainChangeTakesEffectAtTheNextCycleWithoutAJump) {
  Feeder f;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(f.waitForController());
  ASSERT_TRUE(ros::service::waitForService("/pole_controller/set_parameters", ros::Duration(5.0)));
  // The dynamic_reconfigure client, as `rosrun dynamic_reconfigure dynparam set` uses it.
  dynamic_reconfigure::Client<pole_quad::PoleControllerConfig> client("/pole_controller");
  pole_quad::PoleControllerConfig config;
  ASSERT_TRUE(client.getCurrentConfiguration(config, ros::Duration(5.0)));
  ASSERT_DOUBLE_EQ(config.position_kp, 1.0);
  const double transition_s = config.gain_transition_s;
  ASSERT_GT(transition_s, 0.1) << "config/pole_controller.yaml: gain_transition_s";

  // Estimates but no tracked edges: the pre-flight check refuses the enable, naming itself.
  f.lines_ = false;
  f.run(0.3, nullptr);
  const std_srvs::SetBool::Response refused = callEnable(true);
  EXPECT_FALSE(refused.success);
  EXPECT_EQ(refused.message.rfind("refused: tracking:", 0), 0u) << refused.message;
  f.lines_ = true;
  // A cross-field check on reconfigure: hold-level after 5 s but hand back after 3 s is
  // refused, and the server answers with the value in force.
  EXPECT_DOUBLE_EQ(answered("lost_hold_after_s", 5.0), 0.1);
  ASSERT_TRUE(client.getCurrentConfiguration(config, ros::Duration(5.0)));
  EXPECT_DOUBLE_EQ(config.lost_hold_after_s, 0.1);

  // Not enabled: estimates flow, no command.
  f.run(0.5, nullptr);
  EXPECT_TRUE(f.commands().empty()) << "commanded before ~enable";

  ASSERT_TRUE(enable(true));
  std::vector<ros::Time> before;
  f.run(1.0, &before);
  config.position_kp = 0.5;
  ASSERT_TRUE(client.setConfiguration(config));
  EXPECT_DOUBLE_EQ(config.position_kp, 0.5) << "the server's reply";
  std::vector<ros::Time> after;
  f.run(1.0, &after);
  // A set-point in an unknown frame is refused: the commands stay as they were.
  ros::Publisher sp_pub =
      f.nh_.advertise<geometry_msgs::PointStamped>("/control/setpoint", 1, true);
  geometry_msgs::PointStamped sp;
  sp.header.frame_id = "map";
  sp.point.x = -2.0;
  sp.point.z = 1.0;
  sp_pub.publish(sp);
  f.run(0.5, &after);
  // The REP-103 pole frame (y left, z up): (-1.1, 0.05, 0.6) is the paper's (-1.1, -0.05),
  // 0.6 m high: the vehicle 5 cm behind and 5 cm to the right of it in W.
  sp.header.frame_id = "pole";
  sp.point.x = -1.1;
  sp.point.y = 0.05;
  sp.point.z = 0.6;
  sp_pub.publish(sp);
  std::vector<ros::Time> landing;
  f.run(0.3, &landing);  // estimates keep flowing while the set-point lands
  std::vector<ros::Time> moved;
  f.run(0.5, &moved);
  ros::WallDuration(0.1).sleep();  // the last commands
  spinner.stop();

  // Eq. of the nested loop: v_sp = kp * (-0.05 m), accel = velocity_kp * v_sp,
  // pitch = -asin(accel / g): 0.0204 rad at kp 1.0, 0.0102 rad at kp 0.5.
  const double g = 9.81, kv = 4.0;
  const double pitch_1 = -std::asin(kv * 1.0 * -0.05 / g);
  const double pitch_05 = -std::asin(kv * 0.5 * -0.05 / g);
  const auto cmds = f.commands();
  const auto velocities = f.desiredVelocities();
  int n_before = 0, n_after = 0, n_blending = 0;
  double last_before_stamp = 0.0, last_before_pitch = 0.0;
  for (const ros::Time& s : before) {
    auto it = cmds.find(s.toSec());
    if (it == cmds.end()) continue;
    if (++n_before <= 2) continue;  // the first cycle only initialises dt
    EXPECT_TRUE(it->second.valid);
    EXPECT_NEAR(it->second.pitch, pitch_1, 1e-6);
    EXPECT_NEAR(it->second.roll, 0.0, 1e-9);
    last_before_stamp = s.toSec();
    last_before_pitch = it->second.pitch;
    // The position loop's velocity set-point, in the paper's W, stamped like the command.
    auto v = velocities.find(s.toSec());
    ASSERT_NE(v, velocities.end()) << "no control/desired_velocity with the command's stamp";
    EXPECT_EQ(v->second.header.frame_id, "pole_ned");
    EXPECT_NEAR(v->second.vector.x, 1.0 * -0.05, 1e-9);
    EXPECT_NEAR(v->second.vector.y, 0.0, 1e-9);
  }
  ASSERT_GT(n_before, 50);
  // After the change: the first cycle already moves towards the new gain, no cycle moves by
  // more than the transition's share of the old-to-new difference (dt / gain_transition_s;
  // kp 1.0 -> 0.5 would otherwise jump by 0.0102 rad at once), and once the transition is
  // over the new gain is in full force.
  double prev_stamp = last_before_stamp, prev_pitch = last_before_pitch, first_stamp = -1.0;
  double max_step = 0.0;
  for (const ros::Time& s : after) {
    auto it = cmds.find(s.toSec());
    if (it == cmds.end()) continue;
    ++n_after;
    const double pitch = it->second.pitch;
    if (first_stamp < 0.0) {
      first_stamp = s.toSec();
      EXPECT_LT(pitch, pitch_1 - 1e-5) << "the change did not act at the next cycle";
    }
    const double dt = s.toSec() - prev_stamp;
    EXPECT_LE(std::fabs(pitch - prev_pitch), 1.05 * (pitch_1 - pitch_05) * dt / transition_s + 1e-9)
        << "a jump " << s.toSec() - first_stamp << " s after the change";
    max_step = std::max(max_step, std::fabs(pitch - prev_pitch));
    if (s.toSec() - first_stamp > transition_s + 0.05) {
      EXPECT_NEAR(pitch, pitch_05, 1e-6) << "cycle " << n_after << " after the change";
    } else {
      ++n_blending;
    }
    prev_stamp = s.toSec();
    prev_pitch = pitch;
  }
  std::printf(
      "gain change kp 1.0 -> 0.5: largest cycle-to-cycle pitch change %.6f rad (the "
      "step without blending: %.6f rad), %d cycles blending\n",
      max_step, pitch_1 - pitch_05, n_blending);
  EXPECT_GT(n_blending, 25);
  // Paper W: x error +0.05 m -> pitch forward (negative); y error -0.05 m -> roll negative.
  const double accel = kv * 0.5 * 0.05;
  const double pitch_m = -std::asin(accel / g);
  const double roll_m = std::asin(-accel / (g * std::cos(pitch_m)));
  int n_moved = 0;
  for (const ros::Time& s : moved) {
    auto it = cmds.find(s.toSec());
    if (it == cmds.end()) continue;
    ++n_moved;
    EXPECT_NEAR(it->second.pitch, pitch_m, 1e-6);
    EXPECT_NEAR(it->second.roll, roll_m, 1e-6);
  }
  EXPECT_GT(n_moved, 25);
  // Every command carries the stamp of an estimate we published.
  std::set<double> stamps;
  for (const auto* v : {&before, &after, &landing, &moved}) {
    for (const ros::Time& t : *v) stamps.insert(t.toSec());
  }
  for (const auto& c : cmds)
    EXPECT_TRUE(stamps.count(c.first)) << "a command stamp is no estimate's";
  EXPECT_GE(cmds.size(), 0.9 * stamps.size());
  EXPECT_GE(velocities.size(), 0.9 * cmds.size()) << "control/desired_velocity at every cycle";
  EXPECT_GT(n_after, 50);
  const auto modes = f.modes();
  ASSERT_FALSE(modes.empty());
  EXPECT_EQ(modes.front(), "idle");
  EXPECT_EQ(modes.back(), "servoing");
}

// Runs after GainChangeTakesEffectAtTheNextCycleWithoutAJump (same controller, still enabled; the
// pause between the tests is itself a vision loss, which would hand back at the first cycle and
// latch: so it disables and enables again, a fresh start).
TEST(OnboardReconfigure, LostVisionHoldsLevelThenHandsBackAndDisableIsImmediate) {
  Feeder f;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(f.waitForController());
  ASSERT_TRUE(setGain("lost_handback_after_s", 0.6));  // hold 0.1 s .. 0.6 s, then hand back
  ASSERT_TRUE(enable(false));
  f.run(0.2, nullptr);  // fresh estimates and edges for the pre-flight check
  ASSERT_TRUE(enable(true));
  f.run(0.5, nullptr);  // servoing on fresh fixes
  // Estimates keep coming (the EKF's IMU-only prediction) but no line update is accepted.
  f.fix_ = false;
  std::vector<ros::Time> lost;
  f.run(1.0, &lost);
  // The EKF stops altogether: the controller's watchdog cycles on the altitude estimate.
  f.horizontal_ = false;
  std::vector<ros::Time> silent;
  f.run(1.0, &silent);  // horizontal_timeout_s is 0.5 s in this test: ~50 watchdog cycles
  ASSERT_TRUE(enable(false));
  ros::WallDuration(0.2).sleep();
  spinner.stop();

  ASSERT_FALSE(lost.empty());
  const double t0 = lost.front().toSec();
  const auto cmds = f.commands();
  int hold = 0, back = 0, watchdog = 0;
  for (const auto& c : cmds) {
    const double since = c.first - t0;
    if (since > 0.15 && since < 0.55) {
      ++hold;
      EXPECT_TRUE(c.second.valid) << since << " s after the last fix: hold level";
      EXPECT_DOUBLE_EQ(c.second.pitch, 0.0);
      EXPECT_DOUBLE_EQ(c.second.roll, 0.0);
      EXPECT_GT(c.second.thrust, 0.1);
    } else if (since > 0.65) {
      ++back;
      EXPECT_FALSE(c.second.valid) << since << " s after the last fix: handed back";
    }
    if (c.first >= silent.front().toSec()) ++watchdog;
  }
  EXPECT_GT(hold, 25);
  EXPECT_GT(back, 50);
  EXPECT_GT(watchdog, 30) << "watchdog cycles without horizontal estimates";
  // Disabling sends one invalid command at once and goes idle.
  EXPECT_FALSE(cmds.rbegin()->second.valid);
  const auto modes = f.modes();
  const std::vector<std::string> expected = {"servoing", "hold_level", "handed_back", "idle"};
  size_t k = 0;
  for (const auto& m : modes) {
    if (k < expected.size() && m == expected[k]) ++k;
  }
  EXPECT_EQ(k, expected.size()) << "mode sequence";
  EXPECT_EQ(modes.back(), "idle");
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_reconfigure_test");
}
