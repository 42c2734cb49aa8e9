// Shared by the sil_*.test gtest nodes: drives the software-in-the-loop flight of
// launch/sim.launch the way an operator does (set-point, the two enable switches, faults on
// /sil_simulator/inject_fault) and scores it from the simulator's exact truth
// (sim/ground_truth, REP-103 pole frame) and the stack's own outputs (control/mode, pole/lines).
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "pole_quad/PoleLines.h"
#include "ros_test_helpers.h"

namespace sil_test {

// The flight the SIL tests fly: the paper's stand-off, 1.2 m from the pole axis, 1 m high, and
// the safety radius around that axis the vehicle must stay outside (the controller's
// min_standoff_m).
constexpr double kStandoffM = -1.2, kHeightM = 1.0;
constexpr double kSafetyRadiusM = 0.6;

struct TruthSample {
  double t = 0.0;                    // wall seconds since the harness started
  double x = 0.0, y = 0.0, z = 0.0;  // pole frame, REP-103 (z = height) [m]
};

struct ModeChange {
  double t = 0.0;
  std::string mode;
};

class SilHarness {
 public:
  SilHarness() : start_(ros::WallTime::now()) {
    truth_sub_ = nh_.subscribe("sim/ground_truth", 200, &SilHarness::onTruth, this);
    mode_sub_ = nh_.subscribe("control/mode", 20, &SilHarness::onMode, this);
    lines_sub_ = nh_.subscribe("pole/lines", 200, &SilHarness::onLines, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 50, &SilHarness::onDiagnostics, this);
    setpoint_pub_ = nh_.advertise<geometry_msgs::PointStamped>("control/setpoint", 1, true);
    fault_pub_ = nh_.advertise<std_msgs::String>("sil_simulator/inject_fault", 10);
    spinner_.start();
  }

  // The spinner threads must stop before the members their callbacks use are destroyed
  // (members go in reverse order, the spinner among the last).
  ~SilHarness() {
    spinner_.stop();
    truth_sub_.shutdown();
    mode_sub_.shutdown();
    lines_sub_.shutdown();
    diag_sub_.shutdown();
  }

  double now() const { return (ros::WallTime::now() - start_).toSec(); }

  // Waits (wall time) until pred() holds; false on timeout.
  bool waitFor(const std::function<bool()>& pred, double timeout_s) {
    return ros_test::waitFor(timeout_s, pred, 0.02);
  }
  void sleep(double s) { ros::WallDuration(s).sleep(); }

  // The stack is up: truth flowing, the tracker tracking.
  bool waitForTracking(double timeout_s) {
    return waitFor(
        [this] {
          std::lock_guard<std::mutex> l(m_);
          return !truth_.empty() && last_status_ == pole_quad::PoleLines::STATUS_TRACKING &&
                 tracking_run_ > 50;
        },
        timeout_s);
  }

  void setSetpoint(double x, double y, double height) {
    geometry_msgs::PointStamped p;
    p.header.frame_id = "pole";
    p.header.stamp = ros::Time::now();
    p.point.x = x;
    p.point.y = y;
    p.point.z = height;
    setpoint_pub_.publish(p);
    sp_x_ = x;
    sp_y_ = y;
    sp_z_ = height;
  }

  // Waits until the truth is within tol_m of (x, height) in x and height (y is not checked);
  // on a timeout prints where the vehicle is.
  // The opening of every SIL flight test: the stack tracking, the fault link up, the set-point
  // (x, 0, height) in the pole frame, both switches on, and the vehicle within 8 cm of it in
  // 30 s (a loaded 2-core machine missed 5 cm in 20 s). A failure names the step.
  ::testing::AssertionResult servoToStandoff(double x, double height) {
    if (!waitForTracking(25.0)) return ::testing::AssertionFailure() << "the pole never tracked";
    if (!faultLinkUp(5.0)) {
      return ::testing::AssertionFailure() << "sil_simulator/inject_fault has no subscriber";
    }
    setSetpoint(x, 0.0, height);
    sleep(0.3);
    if (!enable()) return ::testing::AssertionFailure() << "an enable service call failed";
    if (!waitForArrival(x, height, 0.08, 30.0)) {
      return ::testing::AssertionFailure() << "never reached the stand-off";
    }
    return ::testing::AssertionSuccess();
  }

  // Timeouts of flights to a place scale with POLE_QUAD_TEST_TIME_SCALE (default 1; make sanitize
  // sets 2: the instrumented stack runs 2-3x slower). Accuracy bounds do not scale.
  static double timeScale() {
    const char* s = std::getenv("POLE_QUAD_TEST_TIME_SCALE");
    const double v = s ? std::atof(s) : 1.0;
    return std::isfinite(v) ? std::max(1.0, std::min(10.0, v)) : 1.0;
  }

  bool waitForArrival(double x, double height, double tol_m, double timeout_s) {
    timeout_s *= timeScale();
    const bool ok = waitFor(
        [&] {
          const TruthSample s = latestTruth();
          return std::abs(s.x - x) < tol_m && std::abs(s.z - height) < tol_m;
        },
        timeout_s);
    if (!ok) {
      // What the stack believed, to tell an estimate off the truth from a set-point not
      // received or a FlightCtrl not in external control.
      const TruthSample s = latestTruth();
      std::printf(
          "no arrival within %.1f s: truth x %.3f y %.3f height %.3f; EKF x %s y %s; controller "
          "mode %s, set-point x %s height %s; FC external control %s, hand-backs %s\n",
          timeout_s, s.x, s.y, s.z, diag("Horizontal EKF", "x_m").c_str(),
          diag("Horizontal EKF", "y_m").c_str(), mode().c_str(),
          diag("pole_controller", "setpoint_x_m").c_str(),
          diag("pole_controller", "setpoint_height_m").c_str(),
          diag("sil_simulator", "external_control_active").c_str(),
          diag("sil_simulator", "hand_backs_to_pilot").c_str());
      std::fflush(stdout);
    }
    return ok;
  }

  // Both switches (the controller's, then the bridge's external control).
  // Enables as an operator does: the controller's and the bridge's pre-flight checks may refuse
  // while the stack is still coming up (no fresh estimate yet after a respawn) or a frame was
  // just dropped (no edges within lines_timeout_s); the operator asks again. Only a refusal that
  // lasts retry_s fails.
  bool enable(double retry_s = 5.0) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(retry_s);
    for (;;) {
      if (ros_test::callSetBool("pole_controller/enable", true) &&
          ros_test::callSetBool("mikrokopter/mikrokopter_bridge/enable_external_control", true)) {
        return true;
      }
      if (ros::WallTime::now() > end) return false;
      ros::WallDuration(0.2).sleep();
    }
  }

  void inject(const std::string& fault) {
    std_msgs::String s;
    s.data = fault;
    fault_pub_.publish(s);
  }

  // Waits for the fault publisher to be connected to the simulator.
  bool faultLinkUp(double timeout_s) {
    return waitFor([this] { return fault_pub_.getNumSubscribers() > 0; }, timeout_s);
  }

  std::vector<TruthSample> truthBetween(double t0, double t1) {
    std::lock_guard<std::mutex> l(m_);
    std::vector<TruthSample> out;
    for (const auto& s : truth_) {
      if (s.t >= t0 && s.t <= t1) out.push_back(s);
    }
    return out;
  }
  TruthSample latestTruth() {
    std::lock_guard<std::mutex> l(m_);
    return truth_.empty() ? TruthSample() : truth_.back();
  }
  std::vector<ModeChange> modes() {
    std::lock_guard<std::mutex> l(m_);
    return modes_;
  }
  std::string mode() {
    std::lock_guard<std::mutex> l(m_);
    return modes_.empty() ? std::string() : modes_.back().mode;
  }
  // Frames whose pole/lines status was LOST, with the stamps' wall time in [t0, t1].
  int linesLostBetween(double t0, double t1) {
    std::lock_guard<std::mutex> l(m_);
    int n = 0;
    for (const auto& s : lost_t_) n += (s >= t0 && s <= t1);
    return n;
  }
  int linesBetween(double t0, double t1) {
    std::lock_guard<std::mutex> l(m_);
    int n = 0;
    for (const auto& s : lines_t_) n += (s >= t0 && s <= t1);
    return n;
  }

  // RMS of truth minus set-point per axis, and the closest approach to the pole axis.
  struct Score {
    double rms_x = 0, rms_y = 0, rms_z = 0, min_distance = 1e9, max_distance = 0;
    int n = 0;
  };
  Score score(double t0, double t1) {
    Score s;
    for (const auto& v : truthBetween(t0, t1)) {
      s.rms_x += std::pow(v.x - sp_x_, 2);
      s.rms_y += std::pow(v.y - sp_y_, 2);
      s.rms_z += std::pow(v.z - sp_z_, 2);
      const double d = std::hypot(v.x, v.y);
      s.min_distance = std::min(s.min_distance, d);
      s.max_distance = std::max(s.max_distance, d);
      ++s.n;
    }
    if (s.n > 0) {
      s.rms_x = std::sqrt(s.rms_x / s.n);
      s.rms_y = std::sqrt(s.rms_y / s.n);
      s.rms_z = std::sqrt(s.rms_z / s.n);
    }
    return s;
  }
  double minDistance(double t0, double t1) { return score(t0, t1).min_distance; }

  // The simulated FlightCtrl's external -> pilot transitions since the simulator started (its
  // own count, whatever the stack believed); -1 before its diagnostics arrive.
  long handBacksToPilot() {
    const std::string v = diag("sil_simulator", "hand_backs_to_pilot");
    return v.empty() ? -1 : std::atol(v.c_str());
  }
  // Whether the FlightCtrl applies ExternControl now (its diagnostics, ~0.5 s old at most).
  bool fcExternal() { return diag("sil_simulator", "external_control_active") == "True"; }
  // For the tests that expect no hand-back at all: waits one diagnostics period longer than
  // the simulator's (0.5 s) so that a hand-back just before the end is counted, then returns
  // the count (0 when there was none).
  long handBacksAtEnd() {
    sleep(1.2);
    return handBacksToPilot();
  }

  // The latest value of a key in the diagnostics status whose name contains status_part
  // ("" if not seen yet).
  std::string diag(const std::string& status_part, const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& st : diag_) {
      if (st.first.find(status_part) == std::string::npos) continue;
      const auto it = st.second.find(key);
      if (it != st.second.end()) return it->second;
    }
    return std::string();
  }

 private:
  void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
    TruthSample s;
    s.t = now();
    s.x = m->pose.pose.position.x;
    s.y = m->pose.pose.position.y;
    s.z = m->pose.pose.position.z;
    std::lock_guard<std::mutex> l(m_);
    truth_.push_back(s);
  }
  void onMode(const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> l(m_);
    modes_.push_back({now(), m->data});
  }
  void onLines(const pole_quad::PoleLines::ConstPtr& m) {
    std::lock_guard<std::mutex> l(m_);
    const double t = now();
    lines_t_.push_back(t);
    last_status_ = m->status;
    if (m->status == pole_quad::PoleLines::STATUS_LOST) {
      lost_t_.push_back(t);
      tracking_run_ = 0;
    } else {
      ++tracking_run_;
    }
  }

  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(m_);
    ros_test::storeDiagnostics(*m, &diag_, "summary");
  }

  ros::NodeHandle nh_;
  ros::WallTime start_;
  ros::AsyncSpinner spinner_{2};
  ros::Subscriber truth_sub_, mode_sub_, lines_sub_, diag_sub_;
  ros_test::Diagnostics diag_;
  ros::Publisher setpoint_pub_, fault_pub_;
  std::mutex m_;
  std::vector<TruthSample> truth_;
  std::vector<ModeChange> modes_;
  std::vector<double> lines_t_, lost_t_;
  int last_status_ = -1;
  int tracking_run_ = 0;
  double sp_x_ = 0, sp_y_ = 0, sp_z_ = 0;
};

}  // namespace sil_test
