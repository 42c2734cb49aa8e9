// onboard_bridge_gates.test: sonar rate limiting and implausible-frame rejection in the
// MikroKopter bridge, fed by D frames this test writes on its own pseudo-terminal; then the
// enable's pre-flight checks (battery, RC switch) and the battery failsafe, reading the
// ExternControl frames the bridge writes back.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

#include <std_srvs/SetBool.h>

#include <vector>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"
#include "ros_test_helpers.h"

namespace mk = pole_quad::mikrokopter;

namespace {

class FakeFlightCtrl {
 public:
  explicit FakeFlightCtrl(const std::string& link) : link_(link) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return;
    ::unlink(link_.c_str());
    ok_ = ::symlink(::ptsname(master_), link_.c_str()) == 0;
  }
  ~FakeFlightCtrl() {
    ::unlink(link_.c_str());
    if (master_ >= 0) ::close(master_);
  }
  bool ok() const { return ok_; }
  // Battery [0.1 V] on channel 9 and the RC switch on channel 20 (the .test maps it there).
  int16_t voltage_dv = 120;
  int16_t rc_switch = 1;
  // One D frame: level unless told otherwise; altitude in cm on channel 5.
  void send(int16_t altitude_cm, int16_t nick_decideg = 0, int16_t acc_z_raw = -64) {
    mk::DebugOut d;
    d.analog[0] = nick_decideg;
    d.analog[5] = altitude_cm;
    d.analog[6] = acc_z_raw;
    d.analog[9] = voltage_dv;
    d.analog[20] = rc_switch;
    const std::string f = mk::encodeFrame(1, mk::cmd::kDebug, d.pack());
    ssize_t n = ::write(master_, f.data(), f.size());
    (void)n;
    // The bridge's frames: requests ('d', 'v') dropped, ExternControl ('b') kept with the time.
    char buf[512];
    ssize_t r;
    while ((r = ::read(master_, buf, sizeof(buf))) > 0) {
      rx_.append(buf, static_cast<std::size_t>(r));
      std::size_t end;
      while ((end = rx_.find('\r')) != std::string::npos) {
        mk::Frame fr;
        mk::ExternControl e;
        if (mk::decodeFrame(rx_.substr(0, end + 1), fr) == mk::FrameError::kNone &&
            fr.command == mk::cmd::kExternControl && mk::ExternControl::unpack(fr.payload, e)) {
          extern_control.push_back({ros::WallTime::now(), e});
        }
        rx_.erase(0, end + 1);
      }
    }
  }
  struct Ext {
    ros::WallTime t;
    mk::ExternControl e;
  };
  std::vector<Ext> extern_control;

 private:
  std::string link_;
  std::string rx_;
  int master_ = -1;
  bool ok_ = false;
};

std::atomic<int> imu_count{0}, range_count{0};
std::mutex diag_mutex;
std::map<std::string, std::string> link_diag, control_diag;
ros::WallTime link_diag_rx, control_diag_rx;

void onImu(const sensor_msgs::Imu::ConstPtr&) { ++imu_count; }
void onRange(const sensor_msgs::Range::ConstPtr&) { ++range_count; }
void onDiag(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
  for (const auto& s : m->status) {
    std::lock_guard<std::mutex> l(diag_mutex);
    if (s.name.find("MikroKopter external control") != std::string::npos) {
      for (const auto& kv : s.values) control_diag[kv.key] = kv.value;
      control_diag["_summary"] = s.message;
      control_diag["_level"] = std::to_string(s.level);
      control_diag_rx = ros::WallTime::now();
    }
    if (s.name.find("MikroKopter link") == std::string::npos) continue;
    for (const auto& kv : s.values) link_diag[kv.key] = kv.value;
    link_diag_rx = ros::WallTime::now();
  }
}

// Sends n frames at 100 Hz; altitude(k) gives the altitude of frame k.
template <typename F>
void stream(FakeFlightCtrl& fc, int n, F altitude) {
  ros::WallRate rate(100.0);
  for (int k = 0; k < n; ++k) {
    fc.send(altitude(k));
    rate.sleep();
  }
}

}  // namespace

TEST(OnboardBridgeGates, SonarRateAndImplausibleFrames) {
  ros::NodeHandle nh, pnh("~");
  std::string link;
  ASSERT_TRUE(pnh.getParam("link_path", link));
  FakeFlightCtrl fc(link);
  ASSERT_TRUE(fc.ok());
  ros::Subscriber imu = nh.subscribe("/mikrokopter/imu", 1000, &onImu);
  ros::Subscriber range = nh.subscribe("/mikrokopter/sonar", 1000, &onRange);
  ros::Subscriber diag = nh.subscribe("/diagnostics", 100, &onDiag);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // Until the bridge has opened the link and its IMU reaches us.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(15.0);
  while (ros::WallTime::now() < end && imu_count == 0) {
    fc.send(100);
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(imu_count.load(), 0) << "the bridge never streamed";
  ros::WallDuration(0.3).sleep();
  const int imu0 = imu_count, range0 = range_count;

  // 2 s of a held 1.00 m altitude: a Range every 50 ms, not every 10 ms frame.
  stream(fc, 200, [](int) { return int16_t(100); });
  ros::WallDuration(0.2).sleep();
  const int held = range_count - range0;
  // 1 s of a new echo every 5th frame (20 Hz): one Range per echo.
  const int range1 = range_count;
  stream(fc, 100, [](int k) { return int16_t(101 + k / 5); });
  ros::WallDuration(0.2).sleep();
  const int echoes = range_count - range1;
  std::printf(
      "Range messages: %d for 200 frames of a held altitude, %d for 20 echoes in 100 "
      "frames\n",
      held, echoes);
  EXPECT_NEAR(held, 40, 5);
  EXPECT_NEAR(echoes, 20, 3);

  // Saturated frames between good ones: 5 with nick 3276.7 deg, 3 with acc_z 5000 m/s^2.
  for (int i = 0; i < 5; ++i) {
    fc.send(120, 32767);
    fc.send(120);
  }
  for (int i = 0; i < 3; ++i) {
    fc.send(120, 0, 32767);
    fc.send(120);
  }
  ros::WallDuration(0.5).sleep();
  const ros::WallTime asked = ros::WallTime::now();
  std::map<std::string, std::string> d;
  ros_test::waitForLocked(
      diag_mutex, 3.0,
      [&] {
        if (link_diag_rx > asked) d = link_diag;
        return link_diag_rx > asked;
      },
      0.02);
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d["rejected_implausible_imu"], "8");
  // Every good frame became one IMU message: 200 + 100 + 8, none of the 8 bad ones.
  EXPECT_EQ(imu_count - imu0, 308);
  spinner.stop();
}

namespace {
// The control diagnostics as published after now.
std::map<std::string, std::string> freshControlDiag() {
  const ros::WallTime asked = ros::WallTime::now();
  std::map<std::string, std::string> d;
  ros_test::waitForLocked(
      diag_mutex, 3.0,
      [&] {
        if (control_diag_rx > asked) d = control_diag;
        return control_diag_rx > asked;
      },
      0.02);
  return d;
}

std_srvs::SetBool::Response enable(bool on) {
  std_srvs::SetBool srv;
  srv.request.data = on;
  EXPECT_TRUE(ros::service::call("/mikrokopter/mikrokopter_bridge/enable_external_control", srv));
  return srv.response;
}

// Streams D frames at 100 Hz for s seconds, with a valid command per frame when commanding.
void streamFor(FakeFlightCtrl& fc, double s, ros::Publisher* commands = nullptr) {
  ros::WallRate rate(100.0);
  for (int k = 0; k < static_cast<int>(s * 100); ++k) {
    fc.send(100);
    if (commands) {
      pole_quad::AttitudeThrustCommand c;
      c.header.stamp = ros::Time::now();
      c.pitch = 0.1;
      c.thrust = 0.5;
      c.valid = true;
      commands->publish(c);
    }
    rate.sleep();
  }
}

// As freshControlDiag, streaming frames and commands meanwhile (a pause in the commands would
// trip the bridge's watchdog).
std::map<std::string, std::string> freshControlDiagCommanding(FakeFlightCtrl& fc,
                                                              ros::Publisher* commands) {
  const ros::WallTime asked = ros::WallTime::now();
  for (int i = 0; i < 60; ++i) {
    streamFor(fc, 0.05, commands);
    std::lock_guard<std::mutex> l(diag_mutex);
    if (control_diag_rx > asked) return control_diag;
  }
  return {};
}

int configOnes(const FakeFlightCtrl& fc, std::size_t from) {
  int n = 0;
  for (std::size_t i = from; i < fc.extern_control.size(); ++i) n += fc.extern_control[i].e.valid();
  return n;
}
}  // namespace

TEST(OnboardBridgeGates, PreflightChecksAndBatteryFailsafe) {
  ros::NodeHandle nh, pnh("~");
  std::string link;
  ASSERT_TRUE(pnh.getParam("link_path", link));
  ros::Publisher commands =
      nh.advertise<pole_quad::AttitudeThrustCommand>("/mikrokopter/attitude_thrust_command", 10);
  ros::Subscriber diag = nh.subscribe("/diagnostics", 100, &onDiag);
  ros::Subscriber imu = nh.subscribe("/mikrokopter/imu", 1000, &onImu);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  FakeFlightCtrl fc(link);  // a new PTY: the bridge reconnects to it
  ASSERT_TRUE(fc.ok());
  const int imu0 = imu_count;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(15.0);
  while (ros::WallTime::now() < end && imu_count < imu0 + 30) {
    fc.send(100);
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GE(imu_count.load(), imu0 + 30) << "the bridge never streamed from the new PTY";

  // Pre-flight: a battery below preflight_min_battery_v (11.1 V), then the RC switch off.
  fc.voltage_dv = 109;
  streamFor(fc, 0.3);
  std_srvs::SetBool::Response r = enable(true);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("'battery' failed: 10.90 V is below"), std::string::npos) << r.message;
  fc.voltage_dv = 120;
  fc.rc_switch = 0;
  streamFor(fc, 0.3);
  r = enable(true);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("'rc_switch' failed"), std::string::npos) << r.message;
  std::map<std::string, std::string> d = freshControlDiag();
  EXPECT_EQ(d["enable_refusals"], "2");
  EXPECT_EQ(d["rc_switch"], "off");
  // Both fine: enabled, and the commands reach the FC.
  fc.rc_switch = 1;
  streamFor(fc, 0.3);
  r = enable(true);
  ASSERT_TRUE(r.success) << r.message;
  std::size_t n0 = fc.extern_control.size();
  streamFor(fc, 0.5, &commands);
  EXPECT_GE(configOnes(fc, n0), 40);

  // 10.4 V: below battery_warn_v (10.5 V) for 1.3 s, a warning; commands still forwarded.
  fc.voltage_dv = 104;
  n0 = fc.extern_control.size();
  streamFor(fc, 1.3, &commands);
  EXPECT_GE(configOnes(fc, n0), 100);
  d = freshControlDiagCommanding(fc, &commands);
  EXPECT_EQ(d["battery_warnings"], "1");
  EXPECT_EQ(d["battery_level"], "low (warning)");
  EXPECT_EQ(d["_level"], "1");  // WARN
  // 10.0 V: below battery_hand_back_v (10.2 V); after the 1 s hold the bridge hands back
  // (Config = 0) and, latched, no command frame follows however fresh the commands.
  fc.voltage_dv = 100;
  n0 = fc.extern_control.size();
  const ros::WallTime t_low = ros::WallTime::now();
  streamFor(fc, 2.0, &commands);
  double t_release = -1.0;
  std::size_t i_release = fc.extern_control.size();
  for (std::size_t i = n0; i < fc.extern_control.size(); ++i) {
    if (!fc.extern_control[i].e.valid()) {
      t_release = (fc.extern_control[i].t - t_low).toSec();
      i_release = i;
      break;
    }
  }
  std::printf("battery 10.0 V: Config = 0 at the FC %.3f s after the drop (hold 1 s)\n", t_release);
  EXPECT_GT(t_release, 0.95);
  EXPECT_LT(t_release, 1.3);
  EXPECT_EQ(configOnes(fc, i_release), 0) << "a command frame after the battery hand-back";
  d = freshControlDiag();
  EXPECT_EQ(d["battery_hand_backs"], "1");
  EXPECT_EQ(d["hand_backs_battery"], "1");
  EXPECT_EQ(d["_level"], "2");  // ERROR
  EXPECT_NE(d["_summary"].find("battery"), std::string::npos) << d["_summary"];
  EXPECT_GT(std::atoi(d["commands_refused_latched"].c_str()), 50);
  // Re-enabling on the flat pack is refused.
  r = enable(true);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("'battery'"), std::string::npos) << r.message;
  spinner.stop();
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_bridge_gates_test");
}
