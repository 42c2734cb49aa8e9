// Shared by the rostest gtest nodes: waiting for a condition in wall time (the stacks under test
// run on wall time; a master may be slow to connect), the service calls that switch a nodelet or
// change one of its parameters, the diagnostics as status name -> key -> value, and rendered
// hover frames to stream as camera images.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_srvs/SetBool.h>

#include <unistd.h>

#include <map>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/sim/pole_renderer.h"

namespace ros_test {

// Polls pred() every poll_s of wall time until it holds or timeout_s passes (or ROS shuts down);
// the result of a last check at the deadline.
template <typename Pred>
bool waitFor(double timeout_s, Pred pred, double poll_s = 0.05) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::WallTime::now() < end && ros::ok()) {
    if (pred()) return true;
    ros::WallDuration(poll_s).sleep();
  }
  return pred();
}

// The same with pred() evaluated under m, for state the subscriber callbacks write.
template <typename Pred>
bool waitForLocked(std::mutex& m, double timeout_s, Pred pred, double poll_s = 0.05) {
  return waitFor(
      timeout_s,
      [&] {
        std::lock_guard<std::mutex> l(m);
        return pred();
      },
      poll_s);
}

// Sets a std_srvs/SetBool service (an enable switch), waiting up to timeout_s for it to exist;
// true when the call went through and the server answered success.
inline bool callSetBool(const std::string& name, bool value, double timeout_s = 10.0) {
  if (!ros::service::waitForService(name, ros::Duration(timeout_s))) return false;
  std_srvs::SetBool s;
  s.request.data = value;
  return ros::service::call(name, s) && s.response.success;
}

// One parameter through dynamic_reconfigure's <node>/set_parameters (as `dynparam set` does);
// false when the call fails. *answer, when given, receives the configuration the node reports.
inline bool setParameter(const std::string& node, const std::string& name, double value,
                         dynamic_reconfigure::Config* answer = nullptr) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.doubles.push_back(p);
  if (!ros::service::call(node + "/set_parameters", srv)) return false;
  if (answer) *answer = srv.response.config;
  return true;
}
inline bool setParameter(const std::string& node, const std::string& name, bool value) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::BoolParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.bools.push_back(p);
  return ros::service::call(node + "/set_parameters", srv);
}

// Stands in for the two estimators the controller listens to.
struct EstimateFeed {
  ros::NodeHandle nh;
  ros::Publisher horizontal = nh.advertise<pole_quad::FilterState>("/estimation/horizontal", 10);
  ros::Publisher altitude = nh.advertise<pole_quad::FilterState>("/estimation/altitude", 10);
};

// Diagnostics as status name -> key -> value; the status message under message_key when one is
// given (before the values, which keep their own keys).
using Diagnostics = std::map<std::string, std::map<std::string, std::string>>;
inline void storeDiagnostics(const diagnostic_msgs::DiagnosticArray& a, Diagnostics* d,
                             const std::string& message_key = std::string()) {
  for (const auto& s : a.status) {
    auto& kv = (*d)[s.name];
    if (!message_key.empty()) kv[message_key] = s.message;
    for (const auto& v : s.values) kv[v.key] = v.value;
  }
}

// count noisy renderings (default camera and pole) of a level hover, yaw 0, at (x, y, z) in the
// paper's W, seeded with seed, to be cycled as camera images; *last, when given, receives the
// last rendering (its truth lines hold for every frame). Use under ASSERT_NO_FATAL_FAILURE.
inline void renderHoverFrames(double x, double y, double z, unsigned seed, int count,
                              std::vector<cv::Mat>* frames,
                              pole_quad::sim::RenderedFrame* last = nullptr) {
  const pole_quad::geometry::CameraIntrinsics cam;
  pole_quad::sim::PoleRenderer renderer(cam, pole_quad::geometry::PoleParams(),
                                        pole_quad::sim::RenderParams(), 3);
  const auto pose = pole_quad::sim::PoleRenderer::cameraPoseFromVehicle(x, y, z, 0, 0, 0);
  std::mt19937 rng(seed);
  pole_quad::sim::RenderedFrame f;
  for (int i = 0; i < count; ++i) {
    ASSERT_TRUE(renderer.render(pose, rng, &f));
    frames->push_back(f.image.clone());
  }
  if (last) *last = f;
}

// The main() of a rostest gtest node: gtest's flags, then the node, held up by a NodeHandle
// while the tests run.
// The directory of the running test binary: devel/lib/pole_quad, where the package's tools are
// built too (rosrun would be ambiguous where several workspaces link the same source tree).
inline std::string toolDir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  const std::string exe(buf, static_cast<std::size_t>(n));
  return exe.substr(0, exe.rfind('/'));
}

// The nominal calibration of config/camera_ps3eye_320x240.yaml (the renderer's default camera):
// what a test that plays the camera publishes on camera/camera_info with its images (the
// tracker, the EKF and the controller track and fuse nothing before one arrives).
inline sensor_msgs::CameraInfo nominalCameraInfo() {
  sensor_msgs::CameraInfo c;
  c.width = 320;
  c.height = 240;
  c.distortion_model = "plumb_bob";
  c.D = {0, 0, 0, 0, 0};
  c.K = {270, 0, 160, 0, 270, 120, 0, 0, 1};
  c.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.P = {270, 0, 160, 0, 0, 270, 120, 0, 0, 0, 1, 0};
  return c;
}

inline int runAllTests(int argc, char** argv, const std::string& node_name) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}

// The tracker's edges of the default pole seen by the default camera from (x_m, y_m) in W,
// level and facing it, as pole/lines carries them; false when the pole is not in view. For the
// tests that stand in for the tracker beside the controller's keep-out monitor and pre-flight
// check, which compare the edges' range with the estimate's.
inline bool poleLinesSeenFrom(double x_m, double y_m, const ros::Time& stamp,
                              pole_quad::PoleLines* out) {
  pole_quad::geometry::PoleView v;
  if (!pole_quad::geometry::projectPoleEdges(pole_quad::geometry::CameraIntrinsics(),
                                             pole_quad::geometry::PoleParams(), x_m, y_m, 0.0, 0.0,
                                             0.0, &v)) {
    return false;
  }
  out->header.stamp = stamp;
  out->status = pole_quad::PoleLines::STATUS_TRACKING;
  out->left.alpha = v.lines[0].alpha;
  out->left.beta = v.lines[0].beta;
  out->right.alpha = v.lines[1].alpha;
  out->right.beta = v.lines[1].beta;
  return true;
}

}  // namespace ros_test
