// Pole servo controller nodelet: a thin adapter over control::ServoCycle, which runs the control
// law of section V (control::PoleServoController) and makes the cycle's decisions (servo_cycle.h).
// A cycle runs at each horizontal estimate (the camera rate); the horizontal estimate counts
// as a vision fix when its line-update count grew. If the horizontal estimates stop (camera or
// tracker dead), a 100 Hz watchdog runs the cycle on the altitude estimate alone, so the core's
// lost-vision policy (hold level, then hand back) still runs; if everything stops, no command
// is sent and the bridge's own 50 ms watchdog hands back to the pilot.
//
// Topics (node namespace): sub estimation/horizontal, estimation/altitude
// (pole_quad/FilterState), or with ~estimate_input "odometry" estimation/horizontal/odometry,
// estimation/altitude/odometry (nav_msgs/Odometry, REP-103 ~pole_frame -> ~base_frame: a refused
// message is counted and runs no cycle; odometry_estimate_input.h), pole/lines
// (pole_quad/PoleLines: the keep-out monitor's edges, with the horizontal_ekf node's
// pole_diameter_m), camera/camera_info (the monitor's camera), mikrokopter/battery
// (sensor_msgs/BatteryState), control/setpoint (geometry_msgs/PointStamped in frame "pole"
// (REP-103, z up: z = height) or "pole_ned" (the paper's W, z down)); pub
// mikrokopter/attitude_thrust_command (pole_quad/AttitudeThrustCommand, stamped with the stamp of
// the estimate it was computed from; only while enabled, plus one valid=false on disable),
// control/mode (std_msgs/String, latched, at every transition), control/desired_velocity
// (geometry_msgs/Vector3Stamped in ~paper_frame "pole_ned" = the paper's W: the position loop's
// velocity set-point x, y, z = 0 (the altitude loop has none); stamped like the command, at every
// cycle while enabled; zero while holding level). Service ~enable (std_srvs/SetBool): behind the
// core's pre-flight checks (refused: success false, the message names the check); expires without a
// fix in enable_timeout_s. Never enabled at start; after a hand-back (vision lost beyond
// ~lost_handback_after_s, or altitude lost) the pilot keeps the vehicle until ~enable true again
// (~resume_after_hand_back false, the default). Bridge's external control is a separate switch (its
// ~enable_external_control). Shared autonomy: sub joy (sensor_msgs/Joy). With ~setpoint_source
// "joystick" (or after ~joystick_mode true, std_srvs/SetBool) the pad moves the set-point through
// control::JoystickMapping (dead-man, deadband, rate limits, freeze when Joy stops) and
// control/setpoint messages are counted and ignored; with "topic" (the default) Joy is only
// watched. ~joystick_buttons_enable (default true): Start (with the dead-man) enables and Back
// disables the controller while in joystick mode.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <pluginlib/class_list_macros.hpp>

#include <cmath>
#include <mutex>
#include <string>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "pole_quad/PoleControllerConfig.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/control/odometry_estimate_input.h"
#include "pole_quad/control/servo_cycle.h"
#include "pole_quad/geometry/geometry_param_table.h"
#include "pole_quad/geometry/lens_model.h"
#include "ros_adapters/camera_info_unchanged.h"
#include "ros_adapters/controller_estimate_msgs.h"
#include "ros_adapters/nodelet_setup.h"
#include "ros_adapters/pole_controller_params_ros.h"
#include "ros_adapters/ros_conventions.h"

namespace pole_quad {

namespace ctl = pole_quad::control;

// A wrong value refuses the start: no commands.
class PoleControllerNodelet
    : public nodelets_ros::CheckedNodelet<nodelets_ros::controllerConfigErrors> {
 private:
  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override {
    params_ = nodelets_ros::load(pnh, ctl::servoParamTable());
    servo_.setServoParams(params_);
    if (servo_.setInitialSetpoint(nodelets_ros::load(pnh, ctl::setpointParamTable()))) {
      NODELET_WARN("pole controller: initial set-point clipped into the safety envelope");
    }
    const ctl::ServoCycleParams cp = nodelets_ros::load(pnh, ctl::servoCycleParamTable());
    servo_.setParams(cp);
    const params::ControllerNodeSettings settings =
        nodelets_ros::load(pnh, params::controllerNodeSettingsTable());
    pole_frame_ = settings.pole_frame;
    paper_frame_ = settings.paper_frame;
    base_frame_ = settings.base_frame;
    servo_.setJoystickParams(nodelets_ros::load(pnh, ctl::joystickParamTable()));
    servo_.setJoystickMode(settings.setpoint_source == "joystick");  // checked: topic or joystick
    servo_.setJoystickButtonsEnable(settings.joystick_buttons_enable);
    {
      // The keep-out monitor's pole as the EKF has it (controllerConfigErrors has checked the
      // stand-off against this diameter); its camera is camera/camera_info's, as the tracker's
      // and the EKF's are (no lines are tracked or fused before the first one arrives).
      const ros::NodeHandle ekf = nodelets_ros::ekfNodeHandle(pnh);
      const geometry::PoleParams pole = nodelets_ros::load(ekf, geometry::poleParamTable());
      servo_.setKeepOutGeometry(geometry::CameraIntrinsics(), pole.diameter_m);
      pole_diameter_m_ = pole.diameter_m;
      NODELET_INFO("pole controller: keep-out monitor %s, pole %.3f m (%s)",
                   params_.keep_out.enabled ? "on" : "off", pole.diameter_m,
                   ekf.getNamespace().c_str());
    }
    camera_info_sub_ =
        nh.subscribe("camera/camera_info", 1, &PoleControllerNodelet::cameraInfoCallback, this);

    command_pub_ = nh.advertise<AttitudeThrustCommand>("mikrokopter/attitude_thrust_command", 5);
    mode_pub_ = nh.advertise<std_msgs::String>("control/mode", 1, true);
    desired_velocity_pub_ =
        nh.advertise<geometry_msgs::Vector3Stamped>("control/desired_velocity", 5);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    odometry_input_ = settings.estimate_input == "odometry";  // checked: one of the two
    if (odometry_input_) {
      // The vision fixes come from pole/lines (odometry_estimate_input.h); the window is the
      // age beyond which a horizontal estimate is no fix anyway.
      odometry_ = ctl::OdometryEstimateInput(settings.pole_frame, settings.base_frame,
                                             cp.horizontal_timeout_s);
      horizontal_sub_ =
          nh.subscribe("estimation/horizontal/odometry", 5,
                       &PoleControllerNodelet::horizontalOdometryCallback, this, hints);
      altitude_sub_ = nh.subscribe("estimation/altitude/odometry", 5,
                                   &PoleControllerNodelet::altitudeOdometryCallback, this, hints);
    } else {
      horizontal_sub_ = nh.subscribe("estimation/horizontal", 5,
                                     &PoleControllerNodelet::horizontalCallback, this, hints);
      altitude_sub_ = nh.subscribe("estimation/altitude", 5,
                                   &PoleControllerNodelet::altitudeCallback, this, hints);
    }
    battery_sub_ =
        nh.subscribe("mikrokopter/battery", 2, &PoleControllerNodelet::batteryCallback, this);
    setpoint_sub_ =
        nh.subscribe("control/setpoint", 2, &PoleControllerNodelet::setpointCallback, this);
    enable_srv_ = pnh.advertiseService("enable", &PoleControllerNodelet::enableCallback, this);
    joy_sub_ = nh.subscribe("joy", 10, &PoleControllerNodelet::joyCallback, this);
    lines_sub_ = nh.subscribe("pole/lines", 5, &PoleControllerNodelet::linesCallback, this, hints);
    joystick_mode_srv_ =
        pnh.advertiseService("joystick_mode", &PoleControllerNodelet::joystickModeCallback, this);

    reconfigure_.start(pnh, [this](PoleControllerConfig& c, uint32_t) {
      std::lock_guard<std::mutex> lock(mutex_);
      // Every cross-field check on every change: a refused set is answered with the values in
      // force (the server returns c), counted and logged.
      ctl::ServoParams candidate = params_;
      nodelets_ros::applyReconfigurable(c, ctl::servoParamTable(), &candidate);
      std::vector<std::string> errors = ctl::validate(candidate);
      const std::vector<std::string> standoff = ctl::validateStandoff(candidate, pole_diameter_m_);
      errors.insert(errors.end(), standoff.begin(), standoff.end());
      if (!errors.empty()) {
        ++reconfigures_refused_;
        std::string all;
        for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
        last_reconfigure_refusal_ = all;
        NODELET_WARN("pole controller: reconfigure refused, the old values stay: %s", all.c_str());
        c = config_in_force_;
        return;
      }
      config_in_force_ = c;
      params_ = candidate;
      servo_.setServoParamsAtNextCycle(params_);
    });
    diagnostics_.start(nh, pnh, getName(), "pole_controller", "Pole controller", this,
                       &PoleControllerNodelet::diagnose);
    watchdog_timer_ =
        nh.createTimer(ros::Duration(cp.watchdog_period_s), &PoleControllerNodelet::watchdog, this);
    publishMode(ctl::ServoMode::kIdle);
    NODELET_INFO("pole controller: idle; enable with %s; set-points from %s; estimates from %s",
                 enable_srv_.getService().c_str(),
                 servo_.joystickMode() ? "the joystick" : "the topic",
                 horizontal_sub_.getTopic().c_str());
  }

  void joyCallback(const sensor_msgs::Joy::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The local clock: joy_node may run on the ground station with its own clock.
    const ctl::ServoCycle::JoyResult r =
        servo_.onJoy(m->axes, m->buttons, ros::Time::now().toSec());
    if (r.rejection != ctl::JoystickRejection::kNone) {
      NODELET_WARN_THROTTLE(5.0, "pole controller: Joy message refused (%s: %zu axes, %zu buttons)",
                            ctl::joystickRejectionName(r.rejection), m->axes.size(),
                            m->buttons.size());
      return;
    }
    if (!r.enable.applied) return;
    NODELET_INFO("pole controller: %s from the joystick", r.enable.on ? "enabled" : "disabled");
    apply(r.enable);
  }

  bool joystickModeCallback(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    servo_.setJoystickMode(req.data);
    NODELET_INFO("pole controller: set-points from %s", req.data ? "the joystick" : "the topic");
    res.success = true;
    res.message = req.data ? "joystick" : "topic";
    return true;
  }

  void horizontalCallback(const FilterState::ConstPtr& m) {
    ctl::HorizontalEstimate h;
    if (!nodelets_ros::horizontalFromFilterState(*m, &h)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    cycle(servo_.onHorizontal(h, ros::Time::now().toSec()), m->header.stamp);
  }

  void horizontalOdometryCallback(const nav_msgs::Odometry::ConstPtr& m) {
    const ctl::PoleFrameOdometry o = nodelets_ros::poleFrameOdometryFromMsg(*m);
    ctl::HorizontalEstimate h;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!odometry_.horizontal(o, &h)) {
      warnOdometryRefused("estimation/horizontal/odometry", *m);
      return;
    }
    cycle(servo_.onHorizontal(h, ros::Time::now().toSec()), m->header.stamp);
  }

  void altitudeOdometryCallback(const nav_msgs::Odometry::ConstPtr& m) {
    const ctl::PoleFrameOdometry o = nodelets_ros::poleFrameOdometryFromMsg(*m);
    ctl::AltitudeEstimate a;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!odometry_.altitude(o, &a)) {
      warnOdometryRefused("estimation/altitude/odometry", *m);
      return;
    }
    servo_.onAltitude(a);
    altitude_stamp_ = m->header.stamp;
  }

  // Under mutex_.
  void warnOdometryRefused(const char* topic, const nav_msgs::Odometry& m) {
    NODELET_WARN_THROTTLE(
        5.0, "pole controller: %s refused (%s; frames '%s' -> '%s', want '%s' -> '%s')", topic,
        ctl::odometryRejectionName(odometry_.lastRejection()), m.header.frame_id.c_str(),
        m.child_frame_id.c_str(), pole_frame_.c_str(), base_frame_.c_str());
  }

  void linesCallback(const PoleLines::ConstPtr& m) {
    std::array<geometry::ImageLine, 2> lines;
    lines[0].alpha = m->left.alpha;
    lines[0].beta = m->left.beta;
    lines[1].alpha = m->right.alpha;
    lines[1].beta = m->right.beta;
    std::lock_guard<std::mutex> lock(mutex_);
    servo_.onEdges(m->header.stamp.toSec(), m->status != PoleLines::STATUS_LOST, lines);
    odometry_.onLines(m->header.stamp.toSec(), m->status != PoleLines::STATUS_LOST);
  }

  void altitudeCallback(const FilterState::ConstPtr& m) {
    ctl::AltitudeEstimate a;
    if (!nodelets_ros::altitudeFromFilterState(*m, &a)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    servo_.onAltitude(a);
    altitude_stamp_ = m->header.stamp;
  }

  void cameraInfoCallback(const sensor_msgs::CameraInfo::ConstPtr& m) {
    {
      // The camera repeats its calibration with every image: the applied one, nothing to do.
      std::lock_guard<std::mutex> lock(mutex_);
      if (nodelets_ros::repeatsCalibration(camera_info_, *m)) return;
    }
    geometry::CameraIntrinsics c;
    const std::string error = geometry::cameraFromCalibration(
        m->K.data(), m->D, m->distortion_model, static_cast<int>(m->width),
        static_cast<int>(m->height), &c);
    if (!error.empty()) {
      NODELET_ERROR_THROTTLE(5.0, "pole controller: camera_info refused: %s", error.c_str());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    camera_info_ = m;
    servo_.setKeepOutGeometry(c, pole_diameter_m_);
  }

  void batteryCallback(const sensor_msgs::BatteryState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    servo_.onBattery(m->voltage);
  }

  void setpointCallback(const geometry_msgs::PointStamped::ConstPtr& m) {
    ctl::Setpoint sp;
    const Eigen::Vector3d p(m->point.x, m->point.y, m->point.z);
    Eigen::Vector3d w;
    if (m->header.frame_id == pole_frame_) {
      w = ros_conventions::vectorToPaper(p);
    } else if (m->header.frame_id == paper_frame_) {
      w = p;
    } else {
      std::lock_guard<std::mutex> lock(mutex_);
      ++setpoints_refused_;
      NODELET_WARN("pole controller: set-point in frame '%s' refused (use '%s' or '%s')",
                   m->header.frame_id.c_str(), pole_frame_.c_str(), paper_frame_.c_str());
      return;
    }
    sp.x_m = w.x();
    sp.y_m = w.y();
    sp.height_m = -w.z();
    std::lock_guard<std::mutex> lock(mutex_);
    const ctl::SetpointOutcome o = servo_.onSetpoint(sp);
    if (o == ctl::SetpointOutcome::kIgnoredJoystick) {
      NODELET_WARN_THROTTLE(5.0, "pole controller: control/setpoint ignored in joystick mode");
    } else if (o == ctl::SetpointOutcome::kClipped) {
      const ctl::Setpoint& now = servo_.controller().setpoint();
      NODELET_WARN(
          "pole controller: set-point (%.2f, %.2f, h %.2f) clipped or refused; now "
          "(%.2f, %.2f, h %.2f)",
          sp.x_m, sp.y_m, sp.height_m, now.x_m, now.y_m, now.height_m);
    }
  }

  bool enableCallback(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ctl::EnableResult r = servo_.enableChecked(req.data, ros::Time::now().toSec());
    if (!r.refused.empty()) {
      NODELET_WARN("pole controller: enable refused: %s", r.refused.c_str());
      last_enable_refusal_ = r.refused;
      res.success = false;
      res.message = "refused: " + r.refused;
      return true;
    }
    apply(r);
    NODELET_INFO("pole controller: %s", req.data ? "enabled" : "disabled");
    res.success = true;
    res.message = req.data ? "enabled" : "disabled";
    return true;
  }

  // Under mutex_.
  void apply(const ctl::EnableResult& r) {
    if (r.send_release) {
      AttitudeThrustCommandPtr c(new AttitudeThrustCommand);
      c->header.stamp = last_cycle_stamp_;
      c->valid = false;
      command_pub_.publish(c);
    }
    noteMode(r.mode);
  }

  // Horizontal estimates stopped: run the cycle on the altitude estimate (vision lost).
  void watchdog(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    cycle(servo_.watchdog(ros::Time::now().toSec()), altitude_stamp_);
  }

  // Under mutex_. `stamp` is the header stamp of the estimate the trigger came from, carried
  // through unchanged to the command.
  void cycle(const ctl::CycleTrigger& trigger, const ros::Time& stamp) {
    if (!trigger.run) return;
    const ctl::CycleResult r = servo_.cycle(trigger, ros::Time::now().toSec());
    if (r.held) return;  // stamped before the last cycle: nothing sent, the last command holds
    // Latch and expiry triggers carry the last cycle's stamp, not the estimate's.
    if (!trigger.refused_latch && !trigger.expire) last_cycle_stamp_ = stamp;
    const ros::Time command_stamp =
        trigger.refused_latch || trigger.expire ? last_cycle_stamp_ : stamp;
    if (r.breach != ctl::KeepOutBreach::kNone) {
      NODELET_ERROR("pole controller: keep-out %s (edges %.3f m, closing %.2f m/s): handed back",
                    ctl::keepOutBreachName(r.breach), servo_.keepOut().edgesRange(),
                    servo_.keepOut().closingSpeed());
    }
    if (r.expired) {
      NODELET_WARN("pole controller: enable expired: no vision fix within %.1f s; ~enable again",
                   servo_.params().enable_timeout_s);
    }
    if (trigger.refused_latch) {
      NODELET_ERROR(
          "pole controller: %d horizontal estimates refused in a row (last: %s): "
          "handed back",
          servo_.params().max_refused_estimates, ctl::estimateRefusalName(servo_.lastRefusal()));
    }
    noteMode(r.mode);
    if (!r.publish) return;
    const ctl::ServoCommand& cmd = r.command;
    AttitudeThrustCommandPtr c(new AttitudeThrustCommand);
    c->header.stamp = command_stamp;  // the estimate's: the bridge measures latency from it
    c->roll = cmd.roll_rad;
    c->pitch = cmd.pitch_rad;
    c->yaw_rate = 0.0;
    c->thrust = cmd.thrust;
    c->valid = cmd.valid;
    last_command_ = *c;
    command_pub_.publish(c);
    geometry_msgs::Vector3StampedPtr v(new geometry_msgs::Vector3Stamped);
    v->header.stamp = command_stamp;
    v->header.frame_id = paper_frame_;
    v->vector.x = cmd.velocity_setpoint_mps.x();
    v->vector.y = cmd.velocity_setpoint_mps.y();
    v->vector.z = 0.0;
    desired_velocity_pub_.publish(v);
  }

  void noteMode(const ctl::ModeChange& m) {
    if (!m.changed) return;
    const char* from = ctl::servoModeName(m.from);
    const char* to = ctl::servoModeName(m.to);
    if (m.to == ctl::ServoMode::kHoldLevel || m.to == ctl::ServoMode::kHandedBack) {
      NODELET_WARN("pole controller: mode %s -> %s", from, to);
    } else {
      NODELET_INFO("pole controller: mode %s -> %s", from, to);
    }
    publishMode(m.to);
  }

  void publishMode(ctl::ServoMode m) {
    std_msgs::String s;
    s.data = ctl::servoModeName(m);
    mode_pub_.publish(s);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    span_.begin();
    const ctl::ServoCycleCounters& sc = servo_.counters();
    const ctl::PoleServoController& ctrl = servo_.controller();
    const double rate = span_.rate(sc.cycles, &last_cycles_);
    st.add("mode", ctl::servoModeName(servo_.mode()));
    st.add("enabled", ctrl.enabled());
    st.add("cycle_rate_hz", rate);
    st.add("watchdog_cycles", sc.watchdog_cycles);
    st.add("commands", sc.commands);
    st.add("mode_transitions", sc.transitions);
    st.add("hand_backs", ctrl.handBacks());
    st.add("hand_back_latched", ctrl.handBackLatched());
    st.add("hand_back_reason", ctl::handBackReasonName(servo_.handBackReason()));
    const ctl::KeepOutMonitor& ko = servo_.keepOut();
    const ctl::KeepOutCounters& kc = ko.counters();
    st.add("keep_out_breach", ctl::keepOutBreachName(servo_.lastBreach()));
    st.add("keep_out_hand_backs", sc.keep_out_hand_backs);
    st.add("keep_out_edges_range", kc.edges_range);
    st.add("keep_out_filter_range", kc.filter_range);
    st.add("keep_out_closing_speed", kc.closing_speed);
    st.add("keep_out_disagreement", kc.disagreement);
    st.add("keep_out_range_edges_m", ko.edgesRange());
    st.add("keep_out_closing_mps", ko.closingSpeed());
    st.add("keep_out_edges_refused", kc.edges_refused);
    st.add("hold_hand_backs_near_keep_out", ctrl.holdHandBacksNearKeepOut());
    st.add("braking_cycles", ctrl.brakingCycles());
    st.add("estimates_refused_order", sc.estimates_refused_order);
    st.add("estimates_refused_stale", sc.estimates_refused_stale);
    st.add("estimates_refused_non_finite", sc.estimates_refused_non_finite);
    st.add("estimate_input", odometry_input_ ? "odometry" : "filter_state");
    if (odometry_input_) {
      const ctl::OdometryInputCounters& oc = odometry_.counters();
      st.add("odometry_horizontal_received", oc.horizontal_received);
      st.add("odometry_altitude_received", oc.altitude_received);
      st.add("odometry_refused_frame", oc.refused_frame);
      st.add("odometry_refused_non_finite", oc.refused_non_finite);
      st.add("odometry_refused_quaternion", oc.refused_quaternion);
      st.add("odometry_vision_fixes", oc.fixes);
    }
    st.add("cycles_held", sc.cycles_held);
    st.add("refused_hand_backs", sc.refused_hand_backs);
    st.add("enable_expiries", sc.enable_expiries);
    st.add("enables_refused", sc.enables_refused);
    st.add("last_enable_refusal", last_enable_refusal_);
    st.add("reconfigures_refused", reconfigures_refused_);
    st.add("last_reconfigure_refusal", last_reconfigure_refusal_);
    st.add("setpoint_x_m", ctrl.setpoint().x_m);
    st.add("setpoint_y_m", ctrl.setpoint().y_m);
    st.add("setpoint_height_m", ctrl.setpoint().height_m);
    st.add("setpoints_clipped", ctrl.clippedSetpoints());
    st.add("setpoints_refused_frame", setpoints_refused_);
    st.add("battery_v", servo_.batteryVoltage());
    st.add("batteries_refused", sc.batteries_refused);
    st.add("setpoint_source", servo_.joystickMode() ? "joystick" : "topic");
    const ctl::JoystickCounters& jc = servo_.joystick().counters();
    st.add("joystick_active", servo_.joystick().active(ros::Time::now().toSec()));
    st.add("joy_accepted", jc.accepted);
    st.add("joy_refused", jc.too_few_axes + jc.too_few_buttons + jc.non_finite + jc.out_of_order);
    st.add("joy_timeouts", jc.timeouts);
    st.add("setpoints_ignored_joystick", sc.setpoints_ignored_joystick);
    st.add("position_kp", ctrl.params().horizontal.position_kp);
    // A reconfigured gain is blended in over gain_transition_s (1 = in full force).
    st.add("position_kp_in_force", ctrl.gainsInForce().position_kp);
    st.add("gain_transition_progress", ctrl.gainTransitionProgress());
    st.add("last_roll_rad", last_command_.roll);
    st.add("last_pitch_rad", last_command_.pitch);
    st.add("last_thrust", last_command_.thrust);
    using diagnostic_msgs::DiagnosticStatus;
    switch (servo_.mode()) {
      case ctl::ServoMode::kIdle:
        if (servo_.handBackReason() == ctl::HandBackReason::kEnableExpired) {
          st.summaryf(DiagnosticStatus::WARN,
                      "idle: the enable expired (no vision fix within %.1f s); ~enable again",
                      servo_.params().enable_timeout_s);
        } else {
          st.summary(DiagnosticStatus::OK, "idle (not enabled)");
        }
        break;
      case ctl::ServoMode::kServoing:
        st.summaryf(DiagnosticStatus::OK, "servoing at %.0f Hz", rate);
        break;
      case ctl::ServoMode::kHoldLevel:
        st.summary(DiagnosticStatus::WARN, "vision lost: holding level");
        break;
      case ctl::ServoMode::kHandedBack:
        st.summaryf(DiagnosticStatus::ERROR, "handed back to the pilot%s (%s%s%s)",
                    ctrl.handBackLatched() ? " until ~enable" : "",
                    ctl::handBackReasonName(servo_.handBackReason()),
                    servo_.handBackReason() == ctl::HandBackReason::kKeepOut ? ": " : "",
                    servo_.handBackReason() == ctl::HandBackReason::kKeepOut
                        ? ctl::keepOutBreachName(servo_.lastBreach())
                        : "");
        break;
    }
  }

  std::mutex mutex_;  // guards the controller and the state below against the callback threads
  ctl::ServoParams params_;  // the reconfigured set, handed to servo_ for its next cycle
  ctl::ServoCycle servo_;
  std::string pole_frame_ = "pole", paper_frame_ = "pole_ned", base_frame_ = "base_link";
  bool odometry_input_ = false;                  // ~estimate_input odometry
  ctl::OdometryEstimateInput odometry_;          // its conversion, checks and vision fixes
  ros::Time altitude_stamp_, last_cycle_stamp_;  // header stamps, carried to the commands
  AttitudeThrustCommand last_command_;
  uint64_t last_cycles_ = 0, setpoints_refused_ = 0, reconfigures_refused_ = 0;
  std::string last_enable_refusal_, last_reconfigure_refusal_;
  // The last camera_info applied to the keep-out monitor (repeats are skipped).
  sensor_msgs::CameraInfo::ConstPtr camera_info_;
  double pole_diameter_m_ = 0.15;         // the EKF's, for the stand-off check on reconfigure
  PoleControllerConfig config_in_force_;  // the last accepted reconfigure, answered on a refusal
  nodelets_ros::DiagnosticsSpan span_;

  ros::Publisher command_pub_, mode_pub_, desired_velocity_pub_;
  ros::Subscriber horizontal_sub_, altitude_sub_, battery_sub_, setpoint_sub_, joy_sub_, lines_sub_,
      camera_info_sub_;
  ros::ServiceServer enable_srv_, joystick_mode_srv_;
  nodelets_ros::ReconfigureServer<PoleControllerConfig> reconfigure_;
  nodelets_ros::PeriodicDiagnostics diagnostics_;
  ros::Timer watchdog_timer_;
};

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::PoleControllerNodelet, nodelet::Nodelet)
