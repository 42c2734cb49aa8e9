// Bridge against the simulated FlightCtrl over a real pseudo-terminal (mikrokopter_bridge.test).
// The tests run in order and share one harness: rate, enable, commands, watchdog, the latch
// after it, faults, hang, disconnect (and an enable refused by the pre-flight check), scaling
// reconfigured while handed back, refused while enabled, NaN.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Int16MultiArray.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "pole_quad/AttitudeThrustCommand.h"
#include "ros_test_helpers.h"

namespace {

struct Received {
  ros::Time rx;
  std::vector<int16_t> data;  // nick, roll, yaw, gas, config, frame
};

struct Status {
  uint8_t level = 255;
  std::string message;
  std::map<std::string, std::string> values;
  ros::Time rx;
};

class Harness {
 public:
  Harness() {
    imu_sub_ = nh_.subscribe("/mikrokopter/imu", 1000, &Harness::imu, this);
    range_sub_ = nh_.subscribe("/mikrokopter/sonar", 10, &Harness::range, this);
    battery_sub_ = nh_.subscribe("/mikrokopter/battery", 10, &Harness::battery, this);
    ext_sub_ = nh_.subscribe("/simulated_flight_ctrl/extern_control", 1000, &Harness::ext, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 100, &Harness::diag, this);
    cmd_pub_ =
        nh_.advertise<pole_quad::AttitudeThrustCommand>("/mikrokopter/attitude_thrust_command", 10);
    fault_pub_ = nh_.advertise<std_msgs::String>("/simulated_flight_ctrl/inject_fault", 10);
    enable_ = nh_.serviceClient<std_srvs::SetBool>(
        "/mikrokopter/mikrokopter_bridge/enable_external_control");
    spinner_.start();
  }

  // The spinner threads must stop before the members their callbacks use are destroyed
  // (members go in reverse order, the spinner among the last): make sanitize found an IMU
  // callback writing into the destroyed imu_stamps_ at exit.
  ~Harness() {
    spinner_.stop();
    imu_sub_.shutdown();
    range_sub_.shutdown();
    battery_sub_.shutdown();
    ext_sub_.shutdown();
    diag_sub_.shutdown();
  }

  void imu(const sensor_msgs::Imu::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    imu_stamps_.push_back(m->header.stamp);
    imu_rx_.push_back(ros::Time::now());
    last_imu_ = *m;
  }
  void range(const sensor_msgs::Range::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    last_range_ = m->range;
    ++ranges_;
  }
  void battery(const sensor_msgs::BatteryState::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    last_voltage_ = m->voltage;
    ++batteries_;
  }
  void ext(const std_msgs::Int16MultiArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    ext_.push_back({ros::Time::now(), m->data});
  }
  void diag(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    for (const auto& s : m->status) {
      const auto pos = s.name.find(": ");
      const std::string name = pos == std::string::npos ? s.name : s.name.substr(pos + 2);
      Status& st = status_[name];
      st.level = s.level;
      st.message = s.message;
      st.rx = ros::Time::now();
      for (const auto& kv : s.values) st.values[kv.key] = kv.value;
    }
  }

  bool waitFor(const std::function<bool()>& cond, double timeout_s) {
    return ros_test::waitForLocked(mu_, timeout_s, cond, 0.005);
  }
  // The named status as published after `after` (waits for a fresh one).
  Status freshStatus(const std::string& name, ros::Time after) {
    Status s;
    waitFor(
        [&] {
          auto it = status_.find(name);
          if (it == status_.end() || it->second.rx <= after) return false;
          s = it->second;
          return true;
        },
        3.0);
    return s;
  }
  Status link() { return freshStatus("MikroKopter link", ros::Time::now()); }
  // Injects a fault and returns the link's status wait_s later.
  Status linkAfterFault(const std::string& f, double wait_s) {
    fault(f);
    ros::WallDuration(wait_s).sleep();
    return link();
  }
  long counter(const Status& s, const std::string& key) {
    auto it = s.values.find(key);
    return it == s.values.end() ? -1 : std::stol(it->second);
  }

  void command(double pitch, double roll, double thrust, bool valid) {
    pole_quad::AttitudeThrustCommand c;
    c.header.stamp = ros::Time::now();
    c.pitch = pitch;
    c.roll = roll;
    c.thrust = thrust;
    c.valid = valid;
    cmd_pub_.publish(c);
  }
  void fault(const std::string& f) {
    std_msgs::String s;
    s.data = f;
    fault_pub_.publish(s);
  }
  // n commands at 100 Hz; the time the last was sent.
  ros::Time commandAt100Hz(int n, double pitch, double roll) {
    ros::Time t_last;
    for (int i = 0; i < n; ++i) {
      command(pitch, roll, 0.5, true);
      t_last = ros::Time::now();
      ros::WallDuration(0.01).sleep();
    }
    return t_last;
  }
  std::size_t imuCount() {
    std::lock_guard<std::mutex> l(mu_);
    return imu_rx_.size();
  }
  std::size_t extCount() {
    std::lock_guard<std::mutex> l(mu_);
    return ext_.size();
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  ros::Subscriber imu_sub_, range_sub_, battery_sub_, ext_sub_, diag_sub_;
  ros::Publisher cmd_pub_, fault_pub_;
  ros::ServiceClient enable_;
  std::mutex mu_;
  std::vector<ros::Time> imu_stamps_, imu_rx_;
  sensor_msgs::Imu last_imu_;
  float last_range_ = 0, last_voltage_ = 0;
  int ranges_ = 0, batteries_ = 0;
  std::vector<Received> ext_;
  std::map<std::string, Status> status_;
  ros::Time last_command_t;
};

Harness* h = nullptr;
constexpr double kBudgetHz = 57600.0 / 940.0;  // 61.28 Hz
constexpr double kWireS = 940.0 / 57600.0;     // 16.32 ms

}  // namespace

TEST(MikroKopterBridge, ImuRateIsTheLinkBudgetAndStampsPrecedeReception) {
  ASSERT_TRUE(h->waitFor([] { return h->imu_rx_.size() > 30; }, 20.0)) << "no IMU";
  std::size_t i0;
  {
    std::lock_guard<std::mutex> l(h->mu_);
    i0 = h->imu_rx_.size();
  }
  ros::WallDuration(3.0).sleep();
  std::lock_guard<std::mutex> l(h->mu_);
  const std::size_t i1 = h->imu_rx_.size() - 1;
  const double rate = (i1 - i0) / (h->imu_rx_[i1] - h->imu_rx_[i0]).toSec();
  EXPECT_NEAR(rate, kBudgetHz, 0.03 * kBudgetHz);
  const double stamp_period = (h->imu_stamps_[i1] - h->imu_stamps_[i0]).toSec() / (i1 - i0);
  EXPECT_NEAR(stamp_period, kWireS, 0.02 * kWireS);
  // Each stamp is the reception time minus the wire time: earlier than our reception by at
  // least the wire time, and not by much more (1 ms loops on both sides, ROS transport).
  double lag = 0;
  for (std::size_t i = i0; i <= i1; ++i) lag += (h->imu_rx_[i] - h->imu_stamps_[i]).toSec();
  lag /= (i1 - i0 + 1);
  std::printf("imu rate %.2f Hz (budget %.2f), stamp period %.3f ms, stamp lag %.2f ms\n", rate,
              kBudgetHz, 1e3 * stamp_period, 1e3 * lag);
  EXPECT_GE(lag, kWireS);
  EXPECT_LT(lag, kWireS + 0.015);
  // Level hover: specific force -g along body z; sonar and battery from the FC's channels.
  EXPECT_NEAR(h->last_imu_.linear_acceleration.z, -9.80665, 0.16);
  EXPECT_NEAR(h->last_imu_.orientation.w, 1.0, 1e-6);
  // The FC's altitude channel is held (the simulated FC's sonar never changes): one Range per
  // 1 / sonar_rate_hz (20 Hz, config/mikrokopter.yaml), not one per 61 Hz D frame, over the
  // 3 s above and the start-up before them.
  EXPECT_GT(h->ranges_, 40);
  EXPECT_LT(h->ranges_, 140);
  EXPECT_NEAR(h->last_range_, 1.0, 1e-6);
  EXPECT_GT(h->batteries_, 10);
  EXPECT_NEAR(h->last_voltage_, 12.0, 1e-5);
}

TEST(MikroKopterBridge, NoCommandReachesTheFcBeforeTheExplicitEnable) {
  h->commandAt100Hz(30, 0.1, 0.0);
  ros::WallDuration(0.2).sleep();
  std::lock_guard<std::mutex> l(h->mu_);
  EXPECT_TRUE(h->ext_.empty()) << h->ext_.size() << " ExternControl frames while disabled";
}

TEST(MikroKopterBridge, CommandsArriveAfterEnable) {
  std_srvs::SetBool srv;
  srv.request.data = true;
  ASSERT_TRUE(h->enable_.waitForExistence(ros::Duration(5.0)));
  ASSERT_TRUE(h->enable_.call(srv));
  EXPECT_TRUE(srv.response.success);
  ros::WallDuration(0.5).sleep();  // the enable's initial hand-back frames go first
  const std::size_t n0 = h->extCount();
  const ros::Time t_last = h->commandAt100Hz(100, 0.1, -0.05);
  std::lock_guard<std::mutex> l(h->mu_);
  int valid = 0;
  for (std::size_t i = n0; i < h->ext_.size(); ++i) {
    const auto& d = h->ext_[i].data;
    ASSERT_EQ(d.size(), 6u);
    if (d[4] != 1) continue;
    ++valid;
    EXPECT_EQ(d[0], 6);    // nick: 0.1 rad * 57.14
    EXPECT_EQ(d[1], -3);   // roll: -0.05 rad * 57.14
    EXPECT_EQ(d[3], 128);  // gas: 0.5 of 255
  }
  EXPECT_GE(valid, 95);  // 22-byte frames at 100 Hz fit the wire: all but the last in flight
  // End to end: after 1 s of commands the FC's eq. 23 model has settled (2% in 0.53 s) at
  // nick 6 x stick gain 4 x 0.004375 rad = 0.105 rad, roll -3 x 4 x 0.004375 = -0.0525 rad,
  // and the IMU reports it (0.1 deg quantisation).
  const auto& o = h->last_imu_.orientation;
  const Eigen::Matrix3d r = Eigen::Quaterniond(o.w, o.x, o.y, o.z).toRotationMatrix();
  EXPECT_NEAR(-std::asin(r(2, 0)), 0.105, 0.003);
  EXPECT_NEAR(std::atan2(r(2, 1), r(2, 2)), -0.0525, 0.002);
  h->last_command_t = t_last;
}

TEST(MikroKopterBridge, WatchdogHandsBackAbout50msAfterCommandsStop) {
  const ros::Time t_last = h->last_command_t;
  ros::WallDuration(0.6).sleep();
  std::lock_guard<std::mutex> l(h->mu_);
  double first = -1;
  int releases = 0;
  for (const auto& r : h->ext_) {
    if (r.rx <= t_last || r.data[4] != 0) continue;
    if (first < 0) first = (r.rx - t_last).toSec();
    ++releases;
  }
  ASSERT_GE(first, 0.0) << "no Config = 0 after the last command";
  std::printf("first Config = 0 received by the FC %.1f ms after the last command\n", 1e3 * first);
  EXPECT_GE(first, 0.048);
  EXPECT_LE(first, 0.080);
  EXPECT_EQ(releases, 3);
}

TEST(MikroKopterBridge, WatchdogShowsInDiagnostics) {
  const Status s = h->freshStatus("MikroKopter external control", ros::Time::now());
  EXPECT_EQ(s.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(s.message.find("watchdog"), std::string::npos) << s.message;
  EXPECT_EQ(h->counter(s, "watchdog_trips"), 1);
  EXPECT_EQ(h->counter(s, "hand_backs_watchdog"), 1);
  EXPECT_EQ(s.values.count("last_hand_back_reason") ? s.values.at("last_hand_back_reason") : "",
            "watchdog");
  // The bridge's own figure: last command frame -> first Config = 0 at the bridge's poll.
  const double gap_ms = s.values.count("last_hand_back_gap_ms")
                            ? std::stod(s.values.at("last_hand_back_gap_ms"))
                            : -1.0;
  EXPECT_GE(gap_ms, 48.0);
  EXPECT_LE(gap_ms, 80.0);
}

TEST(MikroKopterBridge, AfterTheWatchdogCommandsStayRefusedUntilEnabledAgain) {
  // A stock FlightCtrl takes any ExternControl frame as a new grant: the bridge must not send
  // one after its hand-back, however fresh the commands.
  const std::size_t n0 = h->extCount();
  h->commandAt100Hz(30, 0.1, 0.0);
  ros::WallDuration(0.1).sleep();
  {
    std::lock_guard<std::mutex> l(h->mu_);
    for (std::size_t i = n0; i < h->ext_.size(); ++i) {
      EXPECT_EQ(h->ext_[i].data[4], 0) << "a Config = 1 frame after the latched hand-back";
    }
  }
  const Status s = h->freshStatus("MikroKopter external control", ros::Time::now());
  EXPECT_EQ(s.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(s.message.find("latched"), std::string::npos) << s.message;
  EXPECT_EQ(h->counter(s, "commands_refused_latched"), 30);
  EXPECT_EQ(
      s.values.count("external_control_enabled") ? s.values.at("external_control_enabled") : "",
      "False");
}

TEST(MikroKopterBridge, InjectedFaultsAreCountedExactlyAndValidFramesStillDecode) {
  const Status before = h->link();
  const std::size_t imu0 = h->imuCount();
  h->fault("bad_crc 5");
  h->fault("truncated 3");
  h->fault("garbage 40");
  ros::WallDuration(1.5).sleep();
  const Status after = h->link();
  EXPECT_EQ(h->counter(after, "rejected_bad_crc") - h->counter(before, "rejected_bad_crc"), 5);
  EXPECT_EQ(h->counter(after, "rejected_truncated") - h->counter(before, "rejected_truncated"), 3);
  EXPECT_EQ(h->counter(after, "rejected_garbage") - h->counter(before, "rejected_garbage"), 40);
  EXPECT_EQ(h->counter(after, "rejected_malformed"), 0);
  EXPECT_EQ(h->counter(after, "rejected_oversize"), 0);
  // Every frame received is one IMU message but the V and the 32 A replies: the faults cost
  // no other frame.
  // (The two counters are read at one instant; one frame may be between them.)
  EXPECT_NEAR(h->counter(after, "frames_received") - h->counter(after, "imu_published"), 33, 1);
  EXPECT_GT(h->imuCount() - imu0, 60u);
  EXPECT_EQ(after.level, diagnostic_msgs::DiagnosticStatus::OK);
}

TEST(MikroKopterBridge, LabelsShowTheAnalogMapAndTheFirmware) {
  const Status s = h->link();
  EXPECT_EQ(s.values.count("map_voltage") ? s.values.at("map_voltage") : "", "9 'Voltage [0.1V]'");
  EXPECT_EQ(s.values.count("map_angle_nick") ? s.values.at("map_angle_nick") : "", "0 'AngleNick'");
  EXPECT_EQ(s.values.count("firmware") ? s.values.at("firmware") : "", "0.84c (protocol 11.0)");
}

TEST(MikroKopterBridge, HungFlightCtrlIsReportedStaleThenRecovers) {
  const Status s = h->linkAfterFault("hang 1.2", 0.9);
  EXPECT_EQ(s.message, "stale");
  EXPECT_EQ(s.level, diagnostic_msgs::DiagnosticStatus::WARN);
  const std::size_t n = h->imuCount();
  EXPECT_TRUE(h->waitFor([&] { return h->imu_rx_.size() > n + 30; }, 3.0));
}

TEST(MikroKopterBridge, RecoversAfterTheSimulatorClosesAndReopensItsEnd) {
  const Status before = h->link();
  const Status closed = h->linkAfterFault("disconnect 1.0", 0.3);
  EXPECT_EQ(closed.message, "port closed");
  EXPECT_EQ(closed.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  // The enable's pre-flight check refuses with the port closed, and says which check failed.
  std_srvs::SetBool srv;
  srv.request.data = true;
  ASSERT_TRUE(h->enable_.call(srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("pre-flight check 'port' failed"), std::string::npos)
      << srv.response.message;
  const std::size_t n = h->imuCount();
  ros::WallDuration(0.5).sleep();
  EXPECT_LE(h->imuCount(), n + 1) << "IMU kept flowing while the device was gone";
  const ros::WallTime t0 = ros::WallTime::now();
  ASSERT_TRUE(h->waitFor([&] { return h->imu_rx_.size() > n + 60; }, 6.0));
  // Back within the 1 s outage + reconnect period + one second of frames.
  EXPECT_LT((ros::WallTime::now() - t0).toSec(), 3.5);
  const Status after = h->link();
  EXPECT_EQ(after.message, "streaming");
  EXPECT_EQ(h->counter(after, "disconnects") - h->counter(before, "disconnects"), 1);
  EXPECT_EQ(h->counter(after, "connections") - h->counter(before, "connections"), 1);
}

double configValue(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& d : c.doubles) {
    if (d.name == name) return d.value;
  }
  return std::nan("");
}

TEST(MikroKopterBridge, ReconfiguredScalingAppliesToTheNextCommands) {
  // Still handed back (latched) since the watchdog: not enabled, so the change is allowed.
  dynamic_reconfigure::Config answer;
  ASSERT_TRUE(ros_test::setParameter("/mikrokopter/mikrokopter_bridge", "nick_units_per_rad", 100.0,
                                     &answer));
  EXPECT_DOUBLE_EQ(configValue(answer, "nick_units_per_rad"), 100.0);
  std_srvs::SetBool srv;
  srv.request.data = true;
  ASSERT_TRUE(h->enable_.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  ros::WallDuration(0.4).sleep();  // the enable's hand-back frames after the reconnection
  const std::size_t n0 = h->extCount();
  h->commandAt100Hz(30, 0.1, 0.0);
  ros::WallDuration(0.05).sleep();
  std::lock_guard<std::mutex> l(h->mu_);
  int valid = 0;
  for (std::size_t i = n0; i < h->ext_.size(); ++i) {
    if (h->ext_[i].data[4] != 1) continue;
    ++valid;
    EXPECT_EQ(h->ext_[i].data[0], 10);  // 0.1 rad * 100 units/rad
  }
  EXPECT_GE(valid, 25);
}

TEST(MikroKopterBridge, ScalingChangesAreRefusedWhileEnabledAndTheOldValuesAnswered) {
  // The previous test's commands stopped: its watchdog has handed back (latched). Enabled
  // again (no command yet), a new gain, a sign flip and a new gas_min are refused; the server
  // answers with the values in use and the commands keep their scaling.
  const Status before = h->freshStatus("MikroKopter external control", ros::Time::now());
  std_srvs::SetBool srv;
  srv.request.data = true;
  ASSERT_TRUE(h->enable_.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  dynamic_reconfigure::Config answer;
  ASSERT_TRUE(ros_test::setParameter("/mikrokopter/mikrokopter_bridge", "nick_units_per_rad", 200.0,
                                     &answer));
  EXPECT_DOUBLE_EQ(configValue(answer, "nick_units_per_rad"), 100.0);
  ASSERT_TRUE(
      ros_test::setParameter("/mikrokopter/mikrokopter_bridge", "nick_sign", -1.0, &answer));
  EXPECT_DOUBLE_EQ(configValue(answer, "nick_sign"), 1.0);
  ASSERT_TRUE(ros_test::setParameter("/mikrokopter/mikrokopter_bridge", "gas_min", 250.0, &answer));
  EXPECT_DOUBLE_EQ(configValue(answer, "gas_min"), 0.0);
  const std::size_t n0 = h->extCount();
  h->commandAt100Hz(30, 0.1, 0.0);
  ros::WallDuration(0.05).sleep();
  {
    std::lock_guard<std::mutex> l(h->mu_);
    int valid = 0;
    for (std::size_t i = n0; i < h->ext_.size(); ++i) {
      if (h->ext_[i].data[4] != 1) continue;
      ++valid;
      EXPECT_EQ(h->ext_[i].data[0], 10);   // unchanged: 0.1 rad * 100 units/rad
      EXPECT_EQ(h->ext_[i].data[3], 128);  // unchanged gas 0..255
    }
    EXPECT_GE(valid, 25);
  }
  const Status s = h->freshStatus("MikroKopter external control", ros::Time::now());
  EXPECT_EQ(h->counter(s, "scaling_refusals") - h->counter(before, "scaling_refusals"), 3);
  const std::string why =
      s.values.count("last_scaling_refusal") ? s.values.at("last_scaling_refusal") : "";
  EXPECT_NE(why.find("gas_min"), std::string::npos) << why;
}

TEST(MikroKopterBridge, NaNCommandHandsBackAtOnceAndIsCounted) {
  // The previous test's watchdog hand-back is latched: enable, then command.
  std_srvs::SetBool srv;
  srv.request.data = true;
  ASSERT_TRUE(h->enable_.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  h->command(0.1, 0.0, 0.5, true);
  ros::WallDuration(0.01).sleep();
  const ros::Time t_nan = ros::Time::now();
  h->command(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.5, true);
  ros::WallDuration(0.03).sleep();  // well before the watchdog's 50 ms
  {
    std::lock_guard<std::mutex> l(h->mu_);
    bool released = false;
    for (const auto& r : h->ext_) released |= (r.rx > t_nan && r.data[4] == 0);
    EXPECT_TRUE(released) << "no Config = 0 within 30 ms of a NaN command";
  }
  const Status s = h->freshStatus("MikroKopter external control", ros::Time::now());
  EXPECT_EQ(h->counter(s, "non_finite_commands"), 1);
  EXPECT_EQ(s.values.count("last_hand_back_reason") ? s.values.at("last_hand_back_reason") : "",
            "released");  // a NaN hands back as the controller's release does
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mikrokopter_bridge_test");
  Harness harness;
  h = &harness;
  const int rc = RUN_ALL_TESTS();
  h = nullptr;
  return rc;
}
