// onboard_bridge_gates.test: sonar rate limiting and implausible-frame rejection in the
// MikroKopter bridge, fed by D frames this test writes on its own pseudo-terminal.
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
  // One D frame: level unless told otherwise; altitude in cm on channel 5.
  void send(int16_t altitude_cm, int16_t nick_decideg = 0, int16_t acc_z_raw = -64) {
    mk::DebugOut d;
    d.analog[0] = nick_decideg;
    d.analog[5] = altitude_cm;
    d.analog[6] = acc_z_raw;
    d.analog[9] = 120;  // 12.0 V
    const std::string f = mk::encodeFrame(1, mk::cmd::kDebug, d.pack());
    ssize_t n = ::write(master_, f.data(), f.size());
    (void)n;
    char sink[512];  // the bridge's requests ('d', 'v'): read and dropped
    while (::read(master_, sink, sizeof(sink)) > 0) {
    }
  }

 private:
  std::string link_;
  int master_ = -1;
  bool ok_ = false;
};

std::atomic<int> imu_count{0}, range_count{0};
std::mutex diag_mutex;
std::map<std::string, std::string> link_diag;
ros::WallTime link_diag_rx;

void onImu(const sensor_msgs::Imu::ConstPtr&) { ++imu_count; }
void onRange(const sensor_msgs::Range::ConstPtr&) { ++range_count; }
void onDiag(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
  for (const auto& s : m->status) {
    if (s.name.find("MikroKopter link") == std::string::npos) continue;
    std::lock_guard<std::mutex> l(diag_mutex);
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

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_bridge_gates_test");
}
