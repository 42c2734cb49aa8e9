// The MAVLink bridge against a fake PX4 (see mavlink_bridge.test).
#include <arpa/inet.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_srvs/SetBool.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <mavlink_c/ardupilotmega/mavlink.h>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/mavlink/codec.h"
#include "pole_quad/sim/sil_pty_link.h"
#include "ros_test_helpers.h"

namespace pm = pole_quad::mavlink;

namespace {

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A PX4 as far as the bridge can tell: HEARTBEAT (main mode in bits 16-23), attitude facing east,
// IMU and range at 100/10 Hz whose sample times are 30 ms before they are sent, TIMESYNC
// answered, DO_SET_MODE obeyed and acknowledged; records what the bridge sends.
class FakePx4 {
 public:
  static constexpr double kSampleAgeS = 0.030;
  static constexpr double kBootAgoS = 1000.0;

  // Over UDP: we own own_port, the bridge listens on bridge_port.
  // ardupilot: ArduCopter's HEARTBEAT (MAV_AUTOPILOT_ARDUPILOTMEGA, the mode number as custom
  // mode, ALT_HOLD at start) and SCALED_IMU instead of HIGHRES_IMU.
  FakePx4(int own_port, int bridge_port, bool ardupilot = false)
      : ardupilot(ardupilot), boot_wall_(wallNow() - kBootAgoS) {
    if (ardupilot) main_mode = 2;
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(own_port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
    timeval tv{0, 2000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    bridge_.sin_family = AF_INET;
    bridge_.sin_port = htons(static_cast<uint16_t>(bridge_port));
    bridge_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    start();
  }
  // Over a pseudo-terminal linked at pty_path (the bridge's serial_device; it retries the open
  // until the link exists).
  explicit FakePx4(const std::string& pty_path)
      : boot_wall_(wallNow() - kBootAgoS),
        pty_(std::make_unique<pole_quad::sim::SilPtyLink>(pty_path)) {
    ok_ = pty_->open();
    start();
  }
  ~FakePx4() {
    stop_ = true;
    thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }

  const bool ardupilot = false;
  std::mutex m;
  std::atomic<bool> armed{false};
  std::atomic<uint32_t> main_mode{3};  // POSCTL
  std::atomic<bool> corrupt_next{false};
  // Under m:
  std::vector<std::pair<double, mavlink_set_attitude_target_t>> setpoints;  // (wall time, msg)
  std::vector<double> mode_requests;                                        // wall times
  std::vector<float> mode_request_values;
  std::set<uint32_t> interval_ids;
  std::map<uint32_t, float> interval_us;
  int timesync_requests = 0, heartbeats = 0;

 private:
  double apTime(double wall) const { return wall - boot_wall_; }
  void start() {
    std::memset(&rx_, 0, sizeof(rx_));
    std::memset(&status_, 0, sizeof(status_));
    thread_ = std::thread([this] { run(); });
  }
  void send(const pm::Bytes& b) {
    if (pty_) {
      pty_->write(std::string(b.begin(), b.end()));  // only once the bridge has written
    } else {
      ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&bridge_),
               sizeof(bridge_));
    }
  }
  ssize_t receive(uint8_t* buf, std::size_t capacity) {
    if (!pty_) return ::recv(fd_, buf, capacity, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return static_cast<ssize_t>(pty_->read(buf, capacity));
  }

  void run() {
    double next_fast = 0, next_slow = 0, next_battery = 0;
    while (!stop_) {
      const double w = wallNow();
      if (w >= next_fast) {
        next_fast = w + 0.01;
        const double t = apTime(w) - kSampleAgeS;
        const Eigen::Quaterniond east(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
        send(enc_.attitudeQuaternion(static_cast<uint32_t>(std::llround(t * 1e3)), east,
                                     Eigen::Vector3d(0.01, 0.02, 0.03)));
        if (ardupilot) {
          send(enc_.scaledImu(static_cast<uint32_t>(std::llround(t * 1e3)),
                              Eigen::Vector3d(0.1, 0.2, -9.81), Eigen::Vector3d(0.01, 0.02, 0.03)));
        } else {
          send(enc_.highresImu(static_cast<uint64_t>(std::llround(t * 1e6)),
                               Eigen::Vector3d(0.1, 0.2, -9.81),
                               Eigen::Vector3d(0.01, 0.02, 0.03)));
        }
      }
      if (w >= next_slow) {
        next_slow = w + 0.1;
        pm::Bytes hb = enc_.autopilotHeartbeat(
            ardupilot ? pm::ids::kAutopilotArduPilot : pm::ids::kAutopilotPx4, armed ? 0x81 : 0x01,
            ardupilot ? main_mode.load() : main_mode.load() << 16);
        if (corrupt_next.exchange(false)) {
          pm::Bytes bad = hb;
          bad[12] ^= 0x20;
          send(bad);
        }
        send(hb);
        send(enc_.distanceSensor(
            static_cast<uint32_t>(std::llround((apTime(w) - kSampleAgeS) * 1e3)), 1.2, 0.2, 4.0,
            pm::ids::kSensorRotationDown));
      }
      if (w >= next_battery) {
        next_battery = w + 0.5;
        send(enc_.sysStatus(15.2, 3.0, 70));
      }
      uint8_t buf[2048];
      const ssize_t n = receive(buf, sizeof(buf));
      for (ssize_t i = 0; i < n; ++i) {
        if (mavlink_frame_char_buffer(&rx_, &status_, buf[i], &msg_, &out_status_) ==
            MAVLINK_FRAMING_OK) {
          handle(msg_);
        }
      }
    }
  }

  void handle(const mavlink_message_t& msg) {
    const double w = wallNow();
    std::lock_guard<std::mutex> l(m);
    switch (msg.msgid) {
      case MAVLINK_MSG_ID_HEARTBEAT:
        ++heartbeats;
        break;
      case MAVLINK_MSG_ID_TIMESYNC: {
        mavlink_timesync_t t;
        mavlink_msg_timesync_decode(&msg, &t);
        if (t.tc1 != 0) break;
        ++timesync_requests;
        pm::Timesync r;
        r.tc1 = static_cast<int64_t>(std::llround(apTime(w) * 1e9));
        r.ts1 = t.ts1;
        send(enc_.timesync(r));
        break;
      }
      case MAVLINK_MSG_ID_SET_ATTITUDE_TARGET: {
        mavlink_set_attitude_target_t s;
        mavlink_msg_set_attitude_target_decode(&msg, &s);
        setpoints.emplace_back(w, s);
        break;
      }
      case MAVLINK_MSG_ID_COMMAND_LONG: {
        mavlink_command_long_t c;
        mavlink_msg_command_long_decode(&msg, &c);
        if (c.command == MAV_CMD_SET_MESSAGE_INTERVAL) {
          interval_ids.insert(static_cast<uint32_t>(c.param1));
          interval_us[static_cast<uint32_t>(c.param1)] = c.param2;
        } else if (c.command == MAV_CMD_DO_SET_MODE) {
          mode_requests.push_back(w);
          mode_request_values.push_back(c.param2);
          main_mode = static_cast<uint32_t>(c.param2);
          send(enc_.commandAck(MAV_CMD_DO_SET_MODE, MAV_RESULT_ACCEPTED));
        }
        break;
      }
      default:
        break;
    }
  }

  int fd_ = -1;
  bool ok_ = false;
  sockaddr_in bridge_{};
  const double boot_wall_;
  std::unique_ptr<pole_quad::sim::SilPtyLink> pty_;
  pm::Encoder enc_{1, 1};
  mavlink_message_t rx_, msg_;
  mavlink_status_t status_, out_status_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct Received {
  std::mutex m;
  std::vector<sensor_msgs::Imu> imu;
  std::vector<double> imu_age_s;  // reception - stamp
  std::vector<sensor_msgs::Range> range;
  std::vector<sensor_msgs::BatteryState> battery;
  ros_test::Diagnostics diag;
};

std::string diagValue(Received& r, const std::string& task, const std::string& key) {
  std::lock_guard<std::mutex> l(r.m);
  for (const auto& s : r.diag) {
    if (s.first.size() >= task.size() &&
        s.first.compare(s.first.size() - task.size(), task.size(), task) == 0) {
      auto it = s.second.find(key);
      if (it != s.second.end()) return it->second;
    }
  }
  return "";
}

double yawOf(const float q[4]) {
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

}  // namespace

// The whole scenario against one bridge: its namespace ns, its node name node.
void scenario(const std::string& ns, const std::string& node, FakePx4& px4) {
  ros::NodeHandle nh;
  const std::string me = node + ": ";
  Received r;
  auto imu_sub = nh.subscribe<sensor_msgs::Imu>(
      "/" + ns + "/imu", 200, [&](const sensor_msgs::Imu::ConstPtr& m) {
        std::lock_guard<std::mutex> l(r.m);
        r.imu.push_back(*m);
        r.imu_age_s.push_back((ros::Time::now() - m->header.stamp).toSec());
      });
  auto range_sub = nh.subscribe<sensor_msgs::Range>("/" + ns + "/sonar", 50,
                                                    [&](const sensor_msgs::Range::ConstPtr& m) {
                                                      std::lock_guard<std::mutex> l(r.m);
                                                      r.range.push_back(*m);
                                                    });
  auto bat_sub = nh.subscribe<sensor_msgs::BatteryState>(
      "/" + ns + "/battery", 50, [&](const sensor_msgs::BatteryState::ConstPtr& m) {
        std::lock_guard<std::mutex> l(r.m);
        r.battery.push_back(*m);
      });
  auto diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        std::lock_guard<std::mutex> l(r.m);
        ros_test::storeDiagnostics(*a, &r.diag);
      });
  auto cmd_pub =
      nh.advertise<pole_quad::AttitudeThrustCommand>("/" + ns + "/attitude_thrust_command", 10);

  ASSERT_TRUE(px4.ok());

  // Streams requested; TIMESYNC converges; IMU published, its stamps the sample time.
  const bool requested =
      ros_test::waitForLocked(px4.m, 10.0, [&] { return px4.interval_ids.size() >= 5; });
  ASSERT_TRUE(requested) << "heartbeats from the bridge " << px4.heartbeats
                         << ", TIMESYNC requests " << px4.timesync_requests
                         << ", frames received by the bridge "
                         << diagValue(r, me + "MAVLink link", "frames_received")
                         << ", other source "
                         << diagValue(r, me + "MAVLink link", "frames_other_source") << ", bad crc "
                         << diagValue(r, me + "MAVLink link", "rejected_bad_crc")
                         << ", heartbeat age "
                         << diagValue(r, me + "MAVLink link", "seconds_since_heartbeat");
  {
    std::lock_guard<std::mutex> l(px4.m);
    const uint32_t imu_id = px4.ardupilot ? 26u : 105u;  // ArduPilot: SCALED_IMU
    for (uint32_t id : {31u, imu_id, 132u, 147u, 1u}) {
      EXPECT_EQ(px4.interval_ids.count(id), 1u) << id;
    }
    EXPECT_FLOAT_EQ(px4.interval_us[31], 10000.0f);
    EXPECT_FLOAT_EQ(px4.interval_us[132], 50000.0f);
  }
  ASSERT_TRUE(ros_test::waitForLocked(r.m, 10.0, [&] { return r.imu.size() >= 300; }));
  {
    std::lock_guard<std::mutex> l(r.m);
    // The last 100 samples (TIMESYNC has long converged): age at reception ~ 30 ms + delivery.
    std::vector<double> ages(r.imu_age_s.end() - 100, r.imu_age_s.end());
    std::sort(ages.begin(), ages.end());
    const double median = ages[50];
    std::printf("imu stamp age at reception: median %.2f ms, min %.2f ms, max %.2f ms\n",
                1e3 * median, 1e3 * ages.front(), 1e3 * ages.back());
    EXPECT_GT(median, FakePx4::kSampleAgeS - 0.003);
    EXPECT_LT(median, FakePx4::kSampleAgeS + 0.020);
    const sensor_msgs::Imu& m = r.imu.back();
    EXPECT_EQ(m.header.frame_id, "base_link");
    // Level facing east: the FLU body is aligned with ENU.
    EXPECT_NEAR(std::abs(m.orientation.w), 1.0, 1e-4);
    // SCALED_IMU carries 1 mG steps.
    const double acc_tol = px4.ardupilot ? 0.01 : 1e-4;
    EXPECT_NEAR(m.linear_acceleration.z, 9.81, acc_tol);
    EXPECT_NEAR(m.linear_acceleration.y, -0.2, acc_tol);
    EXPECT_NEAR(m.angular_velocity.z, -0.03, 1e-6);
    EXPECT_NEAR(m.orientation_covariance[0], 1e-4, 1e-12);
    EXPECT_NEAR(m.linear_acceleration_covariance[8], 0.04, 1e-12);
    ASSERT_FALSE(r.range.empty());
    EXPECT_NEAR(r.range.back().range, 1.2f, 1e-6);
    ASSERT_FALSE(r.battery.empty());
    EXPECT_NEAR(r.battery.back().voltage, 15.2f, 1e-4);
  }

  // Disarmed: the enable is refused, naming the check; nothing is sent.
  const std::string srv = "/" + ns + "/" + node + "/enable_external_control";
  ASSERT_TRUE(ros::service::waitForService(srv, ros::Duration(5.0)));
  std_srvs::SetBool call;
  call.request.data = true;
  ASSERT_TRUE(ros::service::call(srv, call));
  EXPECT_FALSE(call.response.success);
  EXPECT_NE(call.response.message.find("armed"), std::string::npos) << call.response.message;
  px4.armed = true;
  ros::WallDuration(0.3).sleep();
  ASSERT_TRUE(ros::service::call(srv, call));
  ASSERT_TRUE(call.response.success) << call.response.message;

  // Set-points at 100 Hz: OFFBOARD is asked for only after 1 s of them.
  std::atomic<bool> publishing{true};
  std::thread pub([&] {
    ros::WallRate rate(100.0);
    while (publishing && ros::ok()) {
      pole_quad::AttitudeThrustCommand c;
      c.header.stamp = ros::Time::now();
      c.roll = 0.05;
      c.pitch = -0.02;
      c.yaw_rate = 0.1;
      c.thrust = 0.55;
      c.valid = true;
      cmd_pub.publish(c);
      rate.sleep();
    }
  });
  ASSERT_TRUE(ros_test::waitForLocked(px4.m, 5.0, [&] { return !px4.mode_requests.empty(); }));
  {
    std::lock_guard<std::mutex> l(px4.m);
    ASSERT_FALSE(px4.setpoints.empty());
    const double stream_s = px4.mode_requests.front() - px4.setpoints.front().first;
    std::printf("set-points before the %s request: %.3f s (%zu set-points)\n",
                px4.ardupilot ? "GUIDED_NOGPS" : "OFFBOARD", stream_s, px4.setpoints.size());
    if (px4.ardupilot) {
      EXPECT_LT(stream_s, 0.2);  // no 1 s rule: with the first set-point
      EXPECT_FLOAT_EQ(px4.mode_request_values.front(), 20.0f);
    } else {
      EXPECT_GE(stream_s, 1.0);
      EXPECT_LT(stream_s, 1.3);
      EXPECT_FLOAT_EQ(px4.mode_request_values.front(), 6.0f);
    }
    const mavlink_set_attitude_target_t& s = px4.setpoints.back().second;
    EXPECT_NEAR(yawOf(s.q), M_PI / 2, 1e-3);  // the heading kept
    EXPECT_FLOAT_EQ(s.thrust, 0.55f);
    EXPECT_FLOAT_EQ(s.body_yaw_rate, 0.1f);
    EXPECT_EQ(s.type_mask, 3);
  }
  ASSERT_TRUE(ros_test::waitFor(
      3.0, [&] { return diagValue(r, me + "MAVLink external control", "engagements") == "1"; }));

  // The pilot switches to POSCTL: the set-points stop (latched) although commands continue.
  px4.main_mode = px4.ardupilot ? 2 : 3;  // ALT_HOLD, POSCTL
  double switched = wallNow();
  ros::WallDuration(1.0).sleep();
  {
    std::lock_guard<std::mutex> l(px4.m);
    const auto late = std::count_if(px4.setpoints.begin(), px4.setpoints.end(),
                                    [&](const auto& p) { return p.first > switched + 0.25; });
    EXPECT_EQ(late, 0);
  }
  EXPECT_TRUE(ros_test::waitFor(2.0, [&] {
    return diagValue(r, me + "MAVLink external control", "last_hand_back_reason") == "pilot_mode";
  })) << diagValue(r, me + "MAVLink external control", "last_hand_back_reason");
  EXPECT_TRUE(ros_test::waitFor(2.0, [&] {
    return std::atoi(
               diagValue(r, me + "MAVLink external control", "commands_refused_latched").c_str()) >
           50;
  })) << diagValue(r, me + "MAVLink external control", "commands_refused_latched");
  publishing = false;
  pub.join();

  // A corrupted frame is counted.
  px4.corrupt_next = true;
  EXPECT_TRUE(ros_test::waitFor(3.0, [&] {
    return std::atoi(diagValue(r, me + "MAVLink link", "rejected_bad_crc").c_str()) >= 1;
  }));
  EXPECT_EQ(diagValue(r, me + "MAVLink link", "timesync_synced"), "True");
}

TEST(MavlinkBridge, OverUdp) {
  ros::NodeHandle pnh("~");
  int bridge_port = 0, autopilot_port = 0;
  ASSERT_TRUE(pnh.getParam("bridge_port", bridge_port));
  ASSERT_TRUE(pnh.getParam("autopilot_port", autopilot_port));
  FakePx4 px4(autopilot_port, bridge_port);
  ASSERT_TRUE(px4.ok()) << "cannot bind UDP port " << autopilot_port;
  // A ground station on another port talks to the bridge too: the bridge must keep answering
  // the autopilot (the set-points and the mode request below reach the fake only then).
  std::atomic<bool> gcs_on{true};
  std::atomic<int> gcs_received{0};
  std::thread gcs([&] {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<uint16_t>(bridge_port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    pm::Encoder gcs_enc(255, 190);
    while (gcs_on) {
      const pm::Bytes b = gcs_enc.autopilotHeartbeat(0, 0, 0);
      ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      uint8_t buf[512];
      while (::recv(fd, buf, sizeof(buf), MSG_DONTWAIT) > 0) ++gcs_received;
    }
    ::close(fd);
  });
  scenario("mikrokopter", "mavlink_bridge", px4);
  gcs_on = false;
  gcs.join();
  EXPECT_EQ(gcs_received.load(), 0) << "datagrams the bridge sent to the ground station";
}

TEST(MavlinkBridge, OverSerial) {
  ros::NodeHandle pnh("~");
  std::string pty_path;
  ASSERT_TRUE(pnh.getParam("pty_path", pty_path));
  FakePx4 px4(pty_path);
  ASSERT_TRUE(px4.ok()) << "cannot make the pseudo-terminal " << pty_path;
  scenario("mav_serial", "mavlink_bridge_serial", px4);
}

TEST(MavlinkBridge, ArduPilotOverUdp) {
  ros::NodeHandle pnh("~");
  int bridge_port = 0, autopilot_port = 0;
  ASSERT_TRUE(pnh.getParam("ardupilot_bridge_port", bridge_port));
  ASSERT_TRUE(pnh.getParam("ardupilot_port", autopilot_port));
  FakePx4 ardupilot(autopilot_port, bridge_port, true);
  ASSERT_TRUE(ardupilot.ok()) << "cannot bind UDP port " << autopilot_port;
  scenario("mav_ardupilot", "mavlink_bridge_ardupilot", ardupilot);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mavlink_bridge_test");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
