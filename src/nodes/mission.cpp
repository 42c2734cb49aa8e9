// Flies a scripted mission (control::MissionPlan, e.g. config/missions/demo.yaml) through the
// onboard stack's public interface, as an operator would: waits until the stack is ready
// (pole tracked, horizontal estimates arriving), lets the pilot's hover settle, enables the
// controller and then the bridge's external control, publishes the plan's set-points on
// control/setpoint (geometry_msgs/PointStamped in ~frame_id) at ~rate_hz, and at ~end_s hands
// back (disables both) and exits. Phases go out on mission/phase (std_msgs/String, latched)
// and, with ~result_file, into a YAML file with their start stamps for the evaluation.
// The stack is ready when the pole is tracked and both estimates (estimation/horizontal and
// estimation/altitude) are arriving; control/mode is watched while flying, and the time spent
// servoing goes into the result (servoing_s) and the log.
// Exit status: 0 flown to the end, 1 stack not ready, a service refused or the controller never
// servoing (e.g. handed back from the start: a plan "flown" without control is no flight),
// 2 invalid plan.
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <xmlrpcpp/XmlRpcException.h>

#include <fstream>
#include <iomanip>
#include <stdexcept>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/control/mission_plan.h"

namespace {

using pole_quad::control::MissionPlan;
using pole_quad::control::MissionStep;

double number(XmlRpc::XmlRpcValue& v) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  throw std::invalid_argument("not a number");
}

// ~steps: a list of {t, x, y, z, label}.
std::vector<MissionStep> loadSteps(const ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue list;
  std::vector<MissionStep> steps;
  if (!pnh.getParam("steps", list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    throw std::invalid_argument(pnh.resolveName("steps") + " is missing or not a list");
  }
  for (int i = 0; i < list.size(); ++i) {
    XmlRpc::XmlRpcValue& s = list[i];
    MissionStep step;
    try {
      step.t_s = number(s["t"]);
      step.point_m = Eigen::Vector3d(number(s["x"]), number(s["y"]), number(s["z"]));
    } catch (const std::exception&) {
      throw std::invalid_argument("step " + std::to_string(i) + " needs numbers t, x, y and z");
    } catch (const XmlRpc::XmlRpcException& e) {
      throw std::invalid_argument("step " + std::to_string(i) + ": " + e.getMessage());
    }
    step.label =
        s.hasMember("label") ? static_cast<std::string>(s["label"]) : "step_" + std::to_string(i);
    steps.push_back(step);
  }
  return steps;
}

class MissionNode {
 public:
  MissionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, MissionPlan plan)
      : nh_(nh), plan_(std::move(plan)) {
    pnh.param<std::string>("frame_id", frame_id_, "pole");
    pnh.param("settle_s", settle_s_, 3.0);
    pnh.param("ready_timeout_s", ready_timeout_s_, 30.0);
    pnh.param("rate_hz", rate_hz_, 20.0);
    pnh.param<std::string>("result_file", result_file_, "");
    pnh.param<std::string>("controller_enable_service", controller_srv_, "pole_controller/enable");
    pnh.param<std::string>("bridge_enable_service", bridge_srv_,
                           "mikrokopter/mikrokopter_bridge/enable_external_control");
    setpoint_pub_ = nh.advertise<geometry_msgs::PointStamped>("control/setpoint", 5);
    phase_pub_ = nh.advertise<std_msgs::String>("mission/phase", 5, true);
    lines_sub_ = nh.subscribe("pole/lines", 5, &MissionNode::linesCallback, this);
    state_sub_ = nh.subscribe("estimation/horizontal", 5, &MissionNode::stateCallback, this);
    altitude_sub_ = nh.subscribe("estimation/altitude", 5, &MissionNode::altitudeCallback, this);
    mode_sub_ = nh.subscribe("control/mode", 5, &MissionNode::modeCallback, this);
  }

  int run() {
    ros::Rate rate(rate_hz_);
    publishPhase("waiting_for_stack");
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(ready_timeout_s_);
    while (ros::ok() && !ready()) {
      if (ros::WallTime::now() > deadline) {
        ROS_FATAL("mission: the stack is not ready after %.0f s (%s); not flying", ready_timeout_s_,
                  readiness().c_str());
        return 1;
      }
      ros::spinOnce();
      rate.sleep();
    }
    publishPhase("settling");
    ros::Duration(settle_s_).sleep();
    if (!callRetrying(controller_srv_) || !callRetrying(bridge_srv_)) {
      call(controller_srv_, false);
      return 1;
    }
    const ros::Time t0 = ros::Time::now();
    enable_stamp_ = t0;
    int active = -2;
    ros::Time last = t0;
    while (ros::ok()) {
      ros::spinOnce();
      const ros::Time now_stamp = ros::Time::now();
      if (mode_ == "servoing") servoing_s_ += (now_stamp - last).toSec();
      last = now_stamp;
      const double t = (now_stamp - t0).toSec();
      if (plan_.finished(t)) break;
      const int now = plan_.activeStep(t);
      if (now != active && now >= 0) {
        active = now;
        publishPhase(plan_.steps()[now].label);
      }
      if (now >= 0) publishSetpoint(plan_.steps()[now]);
      rate.sleep();
    }
    if (!ros::ok()) return 1;
    publishPhase("handed_back");
    // Both switches go off even if the first call fails.
    const bool controller_off = call(controller_srv_, false);
    const bool bridge_off = call(bridge_srv_, false);
    writeResult();
    if (servoing_s_ <= 0.0) {
      ROS_ERROR("mission: the controller never servoed in %.1f s (control/mode: %s); handed back",
                plan_.endS(), mode_.empty() ? "never received" : mode_.c_str());
      ros::Duration(0.5).sleep();
      return 1;
    }
    const bool ok = controller_off && bridge_off;
    ROS_INFO("mission: flown to the end (%.1f s, servoing for %.1f s), handed back to the pilot",
             plan_.endS(), servoing_s_);
    ros::Duration(0.5).sleep();  // let the latched phase reach the recorder
    return ok ? 0 : 1;
  }

 private:
  void linesCallback(const pole_quad::PoleLines::ConstPtr& m) {
    tracking_ = m->status == pole_quad::PoleLines::STATUS_TRACKING;
  }
  void stateCallback(const pole_quad::FilterState::ConstPtr&) { last_state_ = ros::Time::now(); }
  void altitudeCallback(const pole_quad::FilterState::ConstPtr&) {
    last_altitude_ = ros::Time::now();
  }
  void modeCallback(const std_msgs::String::ConstPtr& m) { mode_ = m->data; }

  static bool recent(const ros::Time& t) {
    return !t.isZero() && (ros::Time::now() - t).toSec() < 0.5;
  }
  bool ready() const { return tracking_ && recent(last_state_) && recent(last_altitude_); }
  std::string readiness() const {
    return std::string(tracking_ ? "pole tracked" : "pole not tracked on pole/lines") + ", " +
           (recent(last_state_) ? "estimation/horizontal arriving" : "no estimation/horizontal") +
           ", " +
           (recent(last_altitude_) ? "estimation/altitude arriving" : "no estimation/altitude");
  }

  bool call(const std::string& name, bool on) {
    std_srvs::SetBool srv;
    srv.request.data = on;
    if (!ros::service::waitForService(name, ros::Duration(5.0)) || !ros::service::call(name, srv)) {
      ROS_ERROR("mission: service %s is not available", name.c_str());
      return false;
    }
    if (!srv.response.success) {
      ROS_ERROR("mission: %s(%s) refused: %s", name.c_str(), on ? "true" : "false",
                srv.response.message.c_str());
      return false;
    }
    ROS_INFO("mission: %s(%s): %s", name.c_str(), on ? "true" : "false",
             srv.response.message.c_str());
    return true;
  }

  // As an operator does: a pre-flight check may refuse for a moment (the tracking check's
  // 0.1 s on a loaded host), so ask again for up to 5 s; the checks still decide.
  bool callRetrying(const std::string& name) {
    const ros::Time until = ros::Time::now() + ros::Duration(5.0);
    while (ros::ok()) {
      if (call(name, true)) return true;
      if (ros::Time::now() > until) return false;
      ros::Duration(0.25).sleep();
      ros::spinOnce();
    }
    return false;
  }

  void publishSetpoint(const MissionStep& s) {
    geometry_msgs::PointStamped p;
    p.header.stamp = ros::Time::now();
    p.header.frame_id = frame_id_;
    p.point.x = s.point_m.x();
    p.point.y = s.point_m.y();
    p.point.z = s.point_m.z();
    setpoint_pub_.publish(p);
  }

  void publishPhase(const std::string& label) {
    std_msgs::String m;
    m.data = label;
    phase_pub_.publish(m);
    phases_.emplace_back(label, ros::Time::now());
    ROS_INFO("mission: phase %s", label.c_str());
  }

  // The phases with their start stamps [s since the epoch], for the evaluation's intervals.
  void writeResult() const {
    if (result_file_.empty()) return;
    std::ofstream f(result_file_);
    f << std::fixed << std::setprecision(3) << "enable_stamp: " << enable_stamp_.toSec()
      << "\nend_s: " << plan_.endS() << "\nservoing_s: " << servoing_s_ << "\nphases:\n";
    for (const auto& p : phases_) {
      f << "  - {label: " << p.first << ", stamp: " << p.second.toSec() << "}\n";
    }
    if (!f) ROS_ERROR("mission: cannot write %s", result_file_.c_str());
  }

  ros::NodeHandle nh_;
  MissionPlan plan_;
  std::string frame_id_, result_file_, controller_srv_, bridge_srv_;
  double settle_s_, ready_timeout_s_, rate_hz_;
  ros::Publisher setpoint_pub_, phase_pub_;
  ros::Subscriber lines_sub_, state_sub_, altitude_sub_, mode_sub_;
  bool tracking_ = false;
  std::string mode_;  // the controller's, from control/mode (latched)
  double servoing_s_ = 0.0;
  ros::Time last_state_, last_altitude_, enable_stamp_;
  std::vector<std::pair<std::string, ros::Time>> phases_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "mission");
  ros::NodeHandle nh, pnh("~");
  std::vector<MissionStep> steps;
  double end_s = 0.0;
  try {
    steps = loadSteps(pnh);
    if (!pnh.getParam("end_s", end_s)) throw std::invalid_argument("~end_s is missing");
    MissionPlan plan(steps, end_s);
    MissionNode node(nh, pnh, std::move(plan));
    return node.run();
  } catch (const std::invalid_argument& e) {
    ROS_FATAL("mission: invalid plan: %s", e.what());
    return 2;
  }
}
