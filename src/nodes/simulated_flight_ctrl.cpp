// Simulated MikroKopter FlightCtrl on a pseudo-terminal: a thin shell around the core's
// pole_quad::sim::SimulatedFlightCtrl. Opens a PTY pair, links the slave at ~link_path (and
// prints it), and moves bytes between the PTY master and the simulated FlightCtrl on a 1 ms
// loop with the steady clock as simulated time. The bridge opens ~link_path like a serial port.
//
// Topics: pub ~extern_control (std_msgs/Int16MultiArray [nick, roll, yaw, gas, config, frame]
// for every 'b' received), ~attitude (geometry_msgs/Vector3Stamped roll, pitch, yaw [rad],
// 50 Hz); sub ~inject_fault (std_msgs/String): "garbage N", "bad_crc N", "truncated N",
// "hang SECONDS", "disconnect SECONDS" (closes the PTY, removes the link, reopens a new PTY).
#include <fcntl.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <ros/ros.h>
#include <std_msgs/Int16MultiArray.h>
#include <std_msgs/String.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <thread>

#include "pole_quad/sim/simulated_flight_ctrl.h"
#include "ros_adapters/mikrokopter_params_ros.h"

namespace {

namespace mk = pole_quad::mikrokopter;
using pole_quad::sim::SimulatedFlightCtrl;
using pole_quad::sim::SimulatedFlightCtrlParams;

class PtyShell {
 public:
  PtyShell(ros::NodeHandle& pnh, const SimulatedFlightCtrlParams& p) : fc_(p), pnh_(pnh) {
    pnh.param<std::string>("link_path", link_path_, "/tmp/pole_quad_mk_sim_tty");
    pnh.param("tick_s", tick_s_, 0.001);
    command_pub_ = pnh.advertise<std_msgs::Int16MultiArray>("extern_control", 100);
    attitude_pub_ = pnh.advertise<geometry_msgs::Vector3Stamped>("attitude", 10);
    fault_sub_ = pnh.subscribe("inject_fault", 10, &PtyShell::faultCallback, this);
    fc_.setCommandHandler([this](const mk::ExternControl& e, double) {
      std_msgs::Int16MultiArray m;
      m.data = {e.nick, e.roll, e.yaw, e.gas, e.config, e.frame};
      pending_commands_.push_back(m);
    });
  }

  ~PtyShell() { closePty(); }

  bool openPty() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
      ROS_ERROR("simulated_flight_ctrl: cannot open a pseudo-terminal: %s", std::strerror(errno));
      closePty();
      return false;
    }
    char name[128];
    if (::ptsname_r(master_, name, sizeof(name)) != 0) {
      closePty();
      return false;
    }
    slave_path_ = name;
    // Replace the link atomically so that the bridge never sees a half-made one.
    const std::string tmp = link_path_ + ".tmp";
    ::unlink(tmp.c_str());
    if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 ||
        ::rename(tmp.c_str(), link_path_.c_str()) != 0) {
      ROS_ERROR("simulated_flight_ctrl: cannot link %s: %s", link_path_.c_str(),
                std::strerror(errno));
    }
    connected_ = false;
    tx_.clear();
    fc_.resetLink();
    std::printf("simulated_flight_ctrl: slave %s linked at %s\n", slave_path_.c_str(),
                link_path_.c_str());
    std::fflush(stdout);
    pnh_.setParam("slave_path", slave_path_);
    ROS_INFO("simulated_flight_ctrl: slave %s linked at %s", slave_path_.c_str(),
             link_path_.c_str());
    return true;
  }

  void closePty() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
    connected_ = false;
    // Remove the link only if it is still ours (another instance may have replaced it).
    char target[256];
    const ssize_t n = ::readlink(link_path_.c_str(), target, sizeof(target) - 1);
    if (n > 0 && std::string(target, static_cast<std::size_t>(n)) == slave_path_) {
      ::unlink(link_path_.c_str());
    }
  }

  void run() {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point t0 = start_;
    Clock::time_point next = Clock::now();
    const auto tick =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(tick_s_));
    double last_attitude_t = -1.0;
    std::string out;
    uint8_t buf[1024];
    while (ros::ok()) {
      next += tick;
      std::this_thread::sleep_until(next);
      const double t = std::chrono::duration<double>(Clock::now() - t0).count();
      std::vector<std_msgs::Int16MultiArray> commands;
      geometry_msgs::Vector3Stamped att;
      bool publish_attitude = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (master_ < 0 && reopen_at_ >= 0.0 && t >= reopen_at_) {
          reopen_at_ = -1.0;
          openPty();
        }
        if (master_ >= 0) {
          for (;;) {
            const ssize_t n = ::read(master_, buf, sizeof(buf));
            if (n > 0) {
              // The wire counts as plugged in once the other end has spoken: bytes sent
              // before that would pile up in the PTY and arrive as a stale burst.
              connected_ = true;
              fc_.receive(buf, static_cast<std::size_t>(n), t);
              continue;
            }
            if (n < 0 && errno == EIO) connected_ = false;  // the slave side was closed
            break;
          }
        }
        out.clear();
        fc_.step(t, out);
        if (master_ >= 0 && connected_) {
          tx_ += out;
          if (tx_.size() > 65536) tx_.erase(0, tx_.size() - 65536);
          while (!tx_.empty()) {
            const ssize_t n = ::write(master_, tx_.data(), tx_.size());
            if (n <= 0) break;
            tx_.erase(0, static_cast<std::size_t>(n));
          }
        }
        commands.swap(pending_commands_);
        if (t - last_attitude_t >= 0.02) {
          last_attitude_t = t;
          publish_attitude = true;
          att.header.stamp = ros::Time::now();
          att.vector.x = fc_.rollRad();
          att.vector.y = fc_.pitchRad();
          att.vector.z = fc_.yawRad();
        }
      }
      for (const auto& c : commands) command_pub_.publish(c);
      if (publish_attitude) attitude_pub_.publish(att);
    }
  }

 private:
  void faultCallback(const std_msgs::String::ConstPtr& msg) {
    std::istringstream in(msg->data);
    std::string what;
    double value = 0.0;
    in >> what >> value;
    std::lock_guard<std::mutex> lock(mutex_);
    if (what == "garbage") {
      fc_.injectGarbage(static_cast<std::size_t>(std::max(0.0, value)));
    } else if (what == "bad_crc") {
      fc_.injectBadCrc(static_cast<int>(value));
    } else if (what == "truncated") {
      fc_.injectTruncated(static_cast<int>(value));
    } else if (what == "hang") {
      fc_.hang(fcTime() + value);
    } else if (what == "disconnect") {
      closePty();
      reopen_at_ = fcTime() + value;
    } else {
      ROS_WARN("simulated_flight_ctrl: unknown fault '%s'", msg->data.c_str());
      return;
    }
    ROS_INFO("simulated_flight_ctrl: injecting fault '%s'", msg->data.c_str());
  }

  // The simulated FlightCtrl's time: steady-clock seconds since start_, as in run().
  double fcTime() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  SimulatedFlightCtrl fc_;
  ros::NodeHandle pnh_;
  std::string link_path_, slave_path_;
  double tick_s_ = 0.001;
  int master_ = -1;
  bool connected_ = false;
  double reopen_at_ = -1.0;
  std::string tx_;
  std::mutex mutex_;
  std::vector<std_msgs::Int16MultiArray> pending_commands_;
  ros::Publisher command_pub_, attitude_pub_;
  ros::Subscriber fault_sub_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "simulated_flight_ctrl");
  ros::NodeHandle pnh("~");
  SimulatedFlightCtrlParams p;
  pnh.param("baud", p.baud, p.baud);
  pnh.param("stick_gain", p.stick_gain, p.stick_gain);
  pnh.param("extern_timeout_s", p.extern_timeout_s, p.extern_timeout_s);
  pnh.param("extern_timeout_any_frame", p.extern_timeout_any_frame, p.extern_timeout_any_frame);
  pnh.param("external_adds_to_sticks", p.external_adds_to_sticks, p.external_adds_to_sticks);
  pnh.param("debug_subscription_s", p.debug_subscription_s, p.debug_subscription_s);
  pnh.param("range_m", p.range_m, p.range_m);
  pnh.param("voltage_v", p.voltage_v, p.voltage_v);
  int seed = static_cast<int>(p.seed);
  pnh.param("seed", seed, seed);
  p.seed = static_cast<uint64_t>(seed);
  p.analog = pole_quad::mikrokopter_ros::loadAnalogMap(pnh);
  PtyShell shell(pnh, p);
  if (!shell.openPty()) return 1;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  shell.run();
  return 0;
}
