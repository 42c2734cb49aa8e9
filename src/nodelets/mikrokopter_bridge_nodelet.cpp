// MikroKopter bridge nodelet: the serial link between the onboard computer and the
// FlightCtrl (Sec. VI-A). A thin adapter around the core's StreamDecoder, LinkState and
// SampleConditioner (plausibility gate, derived rates, sonar decimation): serial I/O
// (Boost.Asio, raw 8N1) runs on its own io thread, so no ROS callback ever waits on the port;
// ROS callbacks only take a short mutex to hand over a command or read the state.
//
// Topics (node namespace): sub attitude_thrust_command (pole_quad/AttitudeThrustCommand);
// pub imu (sensor_msgs/Imu), sonar (sensor_msgs/Range), battery (sensor_msgs/BatteryState),
// diagnostics, ~latency_s (std_msgs/Float64, one per ExternControl command frame written: the
// time from the command's header.stamp, i.e. the image stamp carried through tracker, EKF and
// controller, to the completion of the frame's async_write, when the bytes are in the kernel's
// tty buffer; the wire time of the 22-byte frame (3.8 ms at 57600 baud) is not included).
// Median, p99 and max over the last ~latency_window frames are in the diagnostics. A command
// is written as soon as it arrives (posted to the io thread), not at the next tick.
// Service ~enable_external_control (std_srvs/SetBool): external control is off
// at start-up and only this service turns it on, after the pre-flight checks (port open, link
// streaming, battery, RC switch where reported: mk::preflightCheck); a refusal is
// success = false with a message naming the failed check. Every hand-back (the controller's
// release, the watchdog, the port lost, the battery failsafe) is latched in the core's
// LinkState until this service enables again. dynamic_reconfigure of the command scaling is
// refused while external control is enabled, and a value failing a check always
// (mk::decideScalingChange): the server answers with the values in use.
//
// The bridge runs in its own process (launch/mikrokopter_bridge.launch, its own manager), so
// that a dead estimation/control manager only stops the commands, and the 50 ms watchdog
// hands back, instead of taking the bridge's release with it.
//
// Stamps: the reception time minus the frame's wire time (bytes x 10 / baud), i.e. the time
// the FlightCtrl started sending it. ros::Time::now() at reception is the right clock for this
// (it IS the receiving computer's clock); with use_sim_time it is the simulated clock.
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Float64.h>
#include <std_srvs/SetBool.h>
#include <pluginlib/class_list_macros.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/MikroKopterBridgeConfig.h"
#include "pole_quad/control/latency_window.h"
#include "pole_quad/geometry/rotations.h"
#include "pole_quad/mikrokopter/bridge_safety.h"
#include "pole_quad/mikrokopter/command_conversion.h"
#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/link_state.h"
#include "pole_quad/mikrokopter/sample_conditioner.h"
#include "pole_quad/mikrokopter/stream_decoder.h"
#include "ros_adapters/mikrokopter_params_ros.h"
#include "ros_adapters/nodelet_setup.h"
#include "ros_adapters/raw_serial_port.h"

namespace pole_quad {

namespace mk = pole_quad::mikrokopter;

// A wrong value refuses the start: no port opened.
class MikroKopterBridgeNodelet
    : public nodelets_ros::CheckedNodelet<mikrokopter_ros::bridgeConfigErrors> {
 public:
  MikroKopterBridgeNodelet() : tick_timer_(io_), reopen_timer_(io_) {}
  ~MikroKopterBridgeNodelet() override {
    diagnostics_.stop();
    io_.stop();
    if (io_thread_.joinable()) io_thread_.join();
    // Unloaded while external control was on: hand back now rather than leaving the FlightCtrl
    // on the last command until its own 5 s timeout.
    if (port_ && port_->is_open() && link_.controlState() != mk::ControlState::kDisabled) {
      boost::system::error_code ec;
      boost::asio::write(
          *port_,
          boost::asio::buffer(mk::encodeFrame(params_.link.fc_address, mk::cmd::kExternControl,
                                              mk::releaseFrame().pack())),
          ec);
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Received {
    mk::Frame frame;
    ros::Time stamp;
  };

  // Monotonic seconds for the core (never jumps with NTP/PTP adjustments).
  double now() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override {
    t0_ = Clock::now();
    // Every parameter through its table (mikrokopter_param_table.h, params/node_settings.h).
    settings_ = mikrokopter_ros::loadBridgeNodeSettings(pnh);
    conditioner_.setParams(nodelets_ros::load(pnh, mk::sampleConditionerParamTable()));
    latency_ =
        control::LatencyWindow(static_cast<std::size_t>(std::max(1, settings_.latency_window)));
    params_.analog = mikrokopter_ros::loadAnalogMap(pnh);
    params_.command = mikrokopter_ros::loadCommandScaling(pnh);
    params_.link = mikrokopter_ros::loadLinkParams(pnh);
    link_.setParams(params_.link);
    safety_ = nodelets_ros::load(pnh, mk::bridgeSafetyParamTable());
    battery_.setParams(safety_);

    mk::StreamDecoderParams dp;
    dp.accepted_commands = mk::kCommandsFromFlightCtrl;
    decoder_ = mk::StreamDecoder(dp);
    decoder_.setFrameHandler([this](const mk::Frame& f, std::size_t bytes) {
      // The stamp of a frame is when its first byte left the FlightCtrl: the chunk's reception
      // time minus the wire time of the frame and of the bytes that followed it in the chunk.
      const ros::Time rx = chunk_rx_;
      const double wire = mk::wireTimeS(bytes + decoder_.bytesAfterCurrent(), params_.link.baud);
      received_.push_back({f, rx - ros::Duration(std::min(wire, rx.toSec()))});
    });

    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", 10);
    range_pub_ = nh.advertise<sensor_msgs::Range>("sonar", 10);
    battery_pub_ = nh.advertise<sensor_msgs::BatteryState>("battery", 10);
    latency_pub_ = pnh.advertise<std_msgs::Float64>("latency_s", 100);
    command_sub_ =
        nh.subscribe("attitude_thrust_command", 10, &MikroKopterBridgeNodelet::commandCallback,
                     this, ros::TransportHints().tcpNoDelay());
    enable_srv_ = pnh.advertiseService("enable_external_control",
                                       &MikroKopterBridgeNodelet::enableCallback, this);

    reconfigure_.start(
        pnh, [this](MikroKopterBridgeConfig& cfg, uint32_t level) { reconfigure(cfg, level); });
    diagnostics_
        .start(nh, pnh, getName(), settings_.device, "MikroKopter link", this,
               &MikroKopterBridgeNodelet::diagnoseLink)
        .add("MikroKopter external control", this, &MikroKopterBridgeNodelet::diagnoseControl);

    boost::asio::post(io_, [this] { openPort(); });
    startTick();
    io_thread_ = std::thread([this] { io_.run(); });
    NODELET_INFO("MikroKopter bridge on %s at %d baud; external control disabled until %s",
                 settings_.device.c_str(), params_.link.baud, enable_srv_.getService().c_str());
  }

  // ------------------------------------------------------------------ io thread
  void openPort() {
    boost::system::error_code ec;
    port_ = std::make_unique<boost::asio::serial_port>(io_);
    port_->open(settings_.device, ec);
    if (!ec) {
      using boost::asio::serial_port_base;
      port_->set_option(serial_port_base::baud_rate(params_.link.baud), ec);
      if (ec) {
        // The device is there but refuses the rate: a configuration error, not a lost link.
        // Say which value, stop retrying, publish nothing.
        NODELET_FATAL("%s: refusing to start, invalid configuration: baud = %d (%s refuses it: %s)",
                      getName().c_str(), params_.link.baud, settings_.device.c_str(),
                      ec.message().c_str());
        {
          std::lock_guard<std::mutex> lock(mutex_);
          last_error_ = "baud " + std::to_string(params_.link.baud) + " refused: " + ec.message();
          baud_refused_ = true;
        }
        boost::system::error_code ignored;
        port_->close(ignored);
        port_.reset();
        return;
      }
      nodelets_ros::makeRaw8N1(*port_, ec);
    }
    if (ec) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        last_error_ = settings_.device + ": " + ec.message();
      }
      boost::system::error_code ignored;
      port_->close(ignored);
      port_.reset();
      NODELET_WARN_THROTTLE(10.0, "MikroKopter bridge: cannot open %s (%s); retrying",
                            settings_.device.c_str(), ec.message().c_str());
      scheduleReopen();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      decoder_.reset();
      link_.onPortOpened(now());
      last_error_.clear();
      writing_ = false;
    }
    NODELET_INFO("MikroKopter bridge: %s open", settings_.device.c_str());
    startRead();
  }

  void scheduleReopen() {
    reopen_timer_.expires_after(std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(settings_.reconnect_period_s)));
    reopen_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) openPort();
    });
  }

  void closePort(const std::string& why) {
    if (!port_) return;
    NODELET_WARN("MikroKopter bridge: %s lost (%s); reconnecting", settings_.device.c_str(),
                 why.c_str());
    boost::system::error_code ignored;
    port_->close(ignored);
    port_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      link_.onPortClosed(now());
      logHandBacks();
      last_error_ = why;
      ++disconnects_;
    }
    scheduleReopen();
  }

  void startRead() {
    port_->async_read_some(boost::asio::buffer(rx_buf_),
                           [this](const boost::system::error_code& ec, std::size_t n) {
                             if (ec == boost::asio::error::operation_aborted) return;
                             if (ec || n == 0) {
                               closePort(ec ? ec.message() : "end of file");
                               return;
                             }
                             std::vector<Received> frames;
                             {
                               std::lock_guard<std::mutex> lock(mutex_);
                               chunk_rx_ = ros::Time::now();
                               decoder_.feed(rx_buf_.data(), n);
                               const double t = now();
                               for (const Received& r : received_)
                                 link_.onFrameReceived(r.frame, t);
                               frames.swap(received_);
                             }
                             for (const Received& r : frames) handleFrame(r);
                             if (port_) startRead();
                           });
  }

  void startTick() {
    tick_timer_.expires_after(std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(settings_.tick_period_s)));
    tick_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      tick();
      startTick();
    });
  }

  // Under mutex_: one log line per latched hand-back, whoever caused it.
  void logHandBacks() {
    const mk::LinkCounters& c = link_.counters();
    if (c.hand_backs == logged_hand_backs_) return;
    logged_hand_backs_ = c.hand_backs;
    NODELET_WARN("MikroKopter bridge: handed back to the RC pilot (%s); latched until %s",
                 mk::handBackReasonName(link_.lastHandBackReason()),
                 enable_srv_.getService().c_str());
  }

  void tick() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!port_ || writing_) {
      link_.poll(now());  // the watchdog runs even while nothing can be written
      logHandBacks();
      return;
    }
    const uint64_t commands_before = link_.counters().commands_sent;
    tx_buf_ = link_.poll(now());
    logHandBacks();
    if (tx_buf_.empty()) return;
    // A frame carrying the pending command: remember whose stamp it carries (each command is
    // written at most once, so one sample per command frame).
    in_flight_stamp_ =
        link_.counters().commands_sent > commands_before ? pending_stamp_ : ros::Time();
    writing_ = true;
    boost::asio::async_write(*port_, boost::asio::buffer(tx_buf_),
                             [this](const boost::system::error_code& ec, std::size_t) {
                               const ros::Time written = ros::Time::now();
                               bool sample = false;
                               double latency = 0.0;
                               {
                                 std::lock_guard<std::mutex> lock(mutex_);
                                 writing_ = false;
                                 if (!ec && !in_flight_stamp_.isZero()) {
                                   latency = (written - in_flight_stamp_).toSec();
                                   sample = latency_.add(latency);
                                 }
                                 in_flight_stamp_ = ros::Time();
                               }
                               if (sample) {
                                 std_msgs::Float64Ptr m(new std_msgs::Float64);
                                 m->data = latency;
                                 latency_pub_.publish(m);
                               }
                               if (ec && ec != boost::asio::error::operation_aborted) {
                                 closePort("write: " + ec.message());
                               }
                             });
  }

  void handleFrame(const Received& r) {
    if (r.frame.command != mk::cmd::kDebug) return;  // V, A, B are kept by the LinkState
    mk::DebugOut d;
    if (!mk::DebugOut::unpack(r.frame.payload, d)) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++short_debug_frames_;
      return;
    }
    mk::FlightCtrlSample s;
    mk::ConditionedSample c;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      s = mk::sampleFromDebug(d, params_.analog);
      // Implausible samples are dropped whole (counted by reason); rates derived where the
      // firmware has no gyro; the sonar decimated (sample_conditioner.h).
      c = conditioner_.condition(s, r.stamp.toSec());
      if (c.accepted()) watchSafety(s, r.stamp.toSec());
    }
    if (!c.accepted()) return;
    publishImu(c, r.stamp);
    if (settings_.publish_range && c.range_due) publishRange(s, r.stamp);
    if (s.has_voltage && (r.stamp - last_battery_stamp_).toSec() >= settings_.battery_period_s) {
      publishBattery(s, r.stamp);
      last_battery_stamp_ = r.stamp;
    }
  }

  // Under mutex_: the battery failsafe and the RC switch, from each accepted sample.
  void watchSafety(const mk::FlightCtrlSample& s, double t) {
    has_rc_switch_ = s.has_rc_switch;
    rc_switch_on_ = s.rc_switch > 0.5;
    if (!s.has_voltage) return;
    has_voltage_ = true;
    voltage_v_ = s.voltage_v;
    const mk::BatteryLevel before = battery_.level();
    if (battery_.update(s.voltage_v, t) && link_.handBack(mk::HandBackReason::kBattery, now())) {
      logged_hand_backs_ = link_.counters().hand_backs;  // logged here, with the voltage
      NODELET_ERROR(
          "MikroKopter bridge: battery %.2f V below battery_hand_back_v %.2f V for %.1f s:"
          " handed back to the RC pilot (latched until enabled again)",
          s.voltage_v, safety_.battery_hand_back_v, safety_.battery_hold_s);
    } else if (battery_.level() == mk::BatteryLevel::kWarn && before != mk::BatteryLevel::kWarn) {
      NODELET_WARN("MikroKopter bridge: battery low, %.2f V below battery_warn_v %.2f V",
                   s.voltage_v, safety_.battery_warn_v);
    }
  }

  void publishImu(const mk::ConditionedSample& c, const ros::Time& stamp) {
    const mk::FlightCtrlSample& s = c.sample;
    sensor_msgs::ImuPtr m(new sensor_msgs::Imu);
    m->header.stamp = stamp;
    m->header.frame_id = settings_.frame_id;
    // Orientation of B in W as the paper's eq. 1 (both z down); yaw 0 without a compass.
    const Eigen::Quaterniond q(
        geometry::worldFromBody(s.roll_rad, s.pitch_rad, s.has_yaw ? s.yaw_rad : 0.0));
    m->orientation.w = q.w();
    m->orientation.x = q.x();
    m->orientation.y = q.y();
    m->orientation.z = q.z();
    const double av = settings_.angle_stddev_rad * settings_.angle_stddev_rad;
    m->orientation_covariance = {av, 0, 0, 0, av, 0, 0, 0, s.has_yaw ? 10 * av : 1e6};
    // Derived rates (no gyro for the axis) are flagged by a larger covariance.
    const double rv = settings_.rate_stddev_radps * settings_.rate_stddev_radps;
    m->angular_velocity.x = s.roll_rate_radps;
    m->angular_velocity.y = s.pitch_rate_radps;
    m->angular_velocity.z = s.has_yaw_rate ? s.yaw_rate_radps : 0.0;
    const double vr = c.roll_rate_derived ? 25 * rv : rv;
    const double vp = c.pitch_rate_derived ? 25 * rv : rv;
    const double vy = s.has_yaw_rate ? rv : 1e6;
    m->angular_velocity_covariance = {vr, 0, 0, 0, vp, 0, 0, 0, vy};
    if (s.has_acc) {
      m->linear_acceleration.x = s.acc_x_mps2;
      m->linear_acceleration.y = s.acc_y_mps2;
      m->linear_acceleration.z = s.acc_z_mps2;
      const double v = settings_.acc_stddev_mps2 * settings_.acc_stddev_mps2;
      m->linear_acceleration_covariance = {v, 0, 0, 0, v, 0, 0, 0, v};
    } else {
      m->linear_acceleration_covariance[0] = -1;  // sensor_msgs/Imu: no data
    }
    imu_pub_.publish(m);
    std::lock_guard<std::mutex> lock(mutex_);
    ++imu_published_;
  }

  void publishRange(const mk::FlightCtrlSample& s, const ros::Time& stamp) {
    sensor_msgs::RangePtr m(new sensor_msgs::Range);
    m->header.stamp = stamp;
    m->header.frame_id = settings_.sonar_frame_id;
    m->radiation_type = sensor_msgs::Range::ULTRASOUND;
    m->field_of_view = static_cast<float>(settings_.range_fov_rad);
    m->min_range = static_cast<float>(settings_.range_min_m);
    m->max_range = static_cast<float>(settings_.range_max_m);
    m->range = static_cast<float>(s.altitude_m);
    range_pub_.publish(m);
  }

  void publishBattery(const mk::FlightCtrlSample& s, const ros::Time& stamp) {
    sensor_msgs::BatteryStatePtr m(new sensor_msgs::BatteryState);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    m->header.stamp = stamp;
    m->voltage = static_cast<float>(s.voltage_v);
    m->current = nan;
    m->charge = nan;
    m->capacity = nan;
    m->design_capacity = nan;
    m->percentage = nan;
    m->power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_DISCHARGING;
    m->power_supply_health = sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_UNKNOWN;
    m->power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_LIPO;
    m->present = true;
    battery_pub_.publish(m);
  }

  // ------------------------------------------------------------------ ROS threads
  void commandCallback(const AttitudeThrustCommand::ConstPtr& msg) {
    mk::AttitudeThrust c;
    c.roll_rad = msg->roll;
    c.pitch_rad = msg->pitch;
    c.yaw_rate_radps = msg->yaw_rate;
    c.thrust = msg->thrust;
    c.valid = msg->valid;
    const ros::Time rx = ros::Time::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const mk::ExternControl e = mk::externControlFromCommand(c, params_.command);
      if (c.valid && !e.valid()) ++non_finite_commands_;
      link_.onCommand(e, now());
      logHandBacks();
      // The stamp of the command now pending (a zero stamp: no latency sample for it).
      pending_stamp_ = e.valid() ? msg->header.stamp : ros::Time();
      if (!msg->header.stamp.isZero()) {
        const double latency = (rx - msg->header.stamp).toSec();
        latency_s_ = latency_n_ == 0 ? latency : 0.95 * latency_s_ + 0.05 * latency;
        ++latency_n_;
      }
    }
    // Write it now rather than at the next 1 ms tick (LinkState still paces the frames).
    boost::asio::post(io_, [this] { tick(); });
  }

  bool enableCallback(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    if (req.data && link_.externalControlEnabled()) {
      // Nothing to change (and a pack sagging under load must not read as a refusal).
      res.success = true;
      res.message = std::string("external control already enabled (") +
                    mk::controlStateName(link_.controlState()) + ")";
      return true;
    }
    if (req.data) {
      mk::PreflightInputs in;
      in.port = link_.portState(t);
      in.has_voltage = has_voltage_;
      in.voltage_v = voltage_v_;
      in.battery_critical = battery_.critical();
      in.has_rc_switch = has_rc_switch_;
      in.rc_switch_on = rc_switch_on_;
      const mk::PreflightResult r = mk::preflightCheck(in, safety_);
      if (!r.ok) {
        ++enable_refusals_;
        last_enable_refusal_ = r.message;
        res.success = false;
        res.message = "external control NOT enabled: " + r.message;
        NODELET_WARN("MikroKopter bridge: %s", res.message.c_str());
        return true;
      }
      battery_.reset();
    }
    link_.setExternalControlEnabled(req.data, t);
    res.success = true;
    res.message = std::string("external control ") + (req.data ? "enabled" : "disabled") +
                  "; port " + mk::portStateName(link_.portState(t));
    NODELET_INFO("MikroKopter bridge: %s", res.message.c_str());
    return true;
  }

  void reconfigure(MikroKopterBridgeConfig& cfg, uint32_t) {
    std::lock_guard<std::mutex> lock(mutex_);
    mk::CommandScaling s;
    s.nick_units_per_rad = cfg.nick_units_per_rad;
    s.roll_units_per_rad = cfg.roll_units_per_rad;
    s.yaw_units_per_radps = cfg.yaw_units_per_radps;
    s.nick_sign = cfg.nick_sign;
    s.roll_sign = cfg.roll_sign;
    s.yaw_sign = cfg.yaw_sign;
    s.gas_min = cfg.gas_min;
    s.gas_max = cfg.gas_max;
    s.max_angle_units = cfg.max_angle_units;
    const mk::ScalingDecision d =
        mk::decideScalingChange(params_.command, s, link_.externalControlEnabled());
    if (d.allowed) {
      params_.command = s;
      return;
    }
    ++scaling_refusals_;
    last_scaling_refusal_ = d.reason;
    NODELET_WARN("MikroKopter bridge: command scaling change refused, %s", d.reason.c_str());
    // The server answers with (and publishes) cfg: the values still in use.
    const mk::CommandScaling& c = params_.command;
    cfg.nick_units_per_rad = c.nick_units_per_rad;
    cfg.roll_units_per_rad = c.roll_units_per_rad;
    cfg.yaw_units_per_radps = c.yaw_units_per_radps;
    cfg.nick_sign = c.nick_sign;
    cfg.roll_sign = c.roll_sign;
    cfg.yaw_sign = c.yaw_sign;
    cfg.gas_min = c.gas_min;
    cfg.gas_max = c.gas_max;
    cfg.max_angle_units = c.max_angle_units;
  }

  void diagnoseLink(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    const mk::PortState ps = link_.portState(t);
    using diagnostic_msgs::DiagnosticStatus;
    const uint8_t level = ps == mk::PortState::kStreaming ? DiagnosticStatus::OK
                          : ps == mk::PortState::kClosed  ? DiagnosticStatus::ERROR
                                                          : DiagnosticStatus::WARN;
    st.summary(level, baud_refused_ ? "baud rate refused by the device" : mk::portStateName(ps));
    st.add("device", settings_.device);
    st.add("baud", params_.link.baud);
    if (!last_error_.empty()) st.add("last_error", last_error_);
    st.add("connections", link_.counters().connections);
    st.add("disconnects", disconnects_);
    const double since = link_.lastFrameReceivedS() < 0 ? -1.0 : t - link_.lastFrameReceivedS();
    st.add("seconds_since_last_frame", since);
    const mk::StreamDecoderStats& ds = decoder_.stats();
    st.add("frames_received", ds.frames);
    st.add("bytes_received", ds.bytes);
    for (int i = 0; i < mk::kRejectionCount; ++i) {
      st.add(std::string("rejected_") + mk::rejectionName(static_cast<mk::Rejection>(i)),
             ds.rejected[i]);
    }
    st.add("short_debug_frames", short_debug_frames_);
    const mk::SampleConditionerCounters& cc = conditioner_.counters();
    st.add("rejected_implausible_imu", cc.rejectedTotal());
    for (int i = 1; i < mk::kSampleRejectionCount; ++i) {
      st.add(std::string("rejected_imu_") +
                 mk::sampleRejectionName(static_cast<mk::SampleRejection>(i)),
             cc.rejected[i]);
    }
    st.add("sonar_readings_skipped", cc.ranges_skipped);
    st.add("imu_published", imu_published_);
    const double dt = t - last_rate_t_;
    if (dt > 0.5) {
      imu_rate_hz_ = (imu_published_ - last_rate_count_) / dt;
      last_rate_t_ = t;
      last_rate_count_ = imu_published_;
    }
    st.add("imu_rate_hz", imu_rate_hz_);
    // The budget: one debug frame per its wire time, or the requested interval if longer.
    const double wire = mk::wireTimeS(mk::frameBytes(mk::DebugOut::kSize), params_.link.baud);
    st.add("imu_rate_budget_hz", 1.0 / std::max(wire, params_.link.debug_interval_s));
    st.add("firmware", link_.version() ? link_.version()->toString() : std::string("unknown"));
    // With query_labels: the FlightCtrl's own name of each channel the map uses, so that a
    // wrong map (another firmware version) shows at a glance.
    if (!link_.labels().empty()) {
      const mk::AnalogMap& m = params_.analog;
      const std::pair<const char*, const mk::AnalogChannel*> channels[] = {
          {"angle_nick", &m.angle_nick}, {"angle_roll", &m.angle_roll},
          {"acc_nick", &m.acc_nick},     {"acc_roll", &m.acc_roll},
          {"gyro_yaw", &m.gyro_yaw},     {"altitude", &m.altitude},
          {"acc_z", &m.acc_z},           {"gas", &m.gas},
          {"compass", &m.compass},       {"voltage", &m.voltage},
          {"gyro_nick", &m.gyro_nick},   {"gyro_roll", &m.gyro_roll}};
      for (const auto& c : channels) {
        if (!c.second->available()) continue;
        const auto it = link_.labels().find(c.second->index);
        st.add(std::string("map_") + c.first,
               std::to_string(c.second->index) + " '" +
                   (it == link_.labels().end() ? std::string("?") : it->second) + "'");
      }
    }
    st.add("frames_sent", link_.counters().frames_sent);
    st.add("debug_requests_sent", link_.counters().debug_requests_sent);
  }

  void diagnoseControl(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    const mk::ControlState cs = link_.controlState();
    using diagnostic_msgs::DiagnosticStatus;
    const mk::BatteryLevel bl = battery_.level();
    const uint8_t level = bl == mk::BatteryLevel::kCritical ? DiagnosticStatus::ERROR
                          : cs == mk::ControlState::kHandedBack || bl == mk::BatteryLevel::kWarn
                              ? DiagnosticStatus::WARN
                              : DiagnosticStatus::OK;
    std::string summary = mk::controlStateName(cs);
    if (cs == mk::ControlState::kHandedBack) {
      summary += std::string(": ") + mk::handBackReasonName(link_.lastHandBackReason());
    }
    if (bl == mk::BatteryLevel::kWarn || bl == mk::BatteryLevel::kCritical) {
      summary += std::string("; battery ") + mk::batteryLevelName(bl);
    }
    st.summary(level, summary);
    const mk::LinkCounters& c = link_.counters();
    st.add("external_control_enabled", link_.externalControlEnabled());
    st.add("hand_backs", c.hand_backs);
    for (int i = 1; i < mk::kHandBackReasonCount; ++i) {
      st.add(
          std::string("hand_backs_") + mk::handBackReasonName(static_cast<mk::HandBackReason>(i)),
          c.hand_backs_by[i]);
    }
    st.add("last_hand_back_reason", mk::handBackReasonName(link_.lastHandBackReason()));
    // Last command frame -> first Config = 0 frame of the hand-back after it (poll time).
    st.addf("last_hand_back_gap_ms", "%.1f", 1e3 * link_.lastHandBackGapS());
    st.add("commands_refused_latched", c.commands_refused_latched);
    st.add("enables", c.enables);
    st.add("enable_refusals", enable_refusals_);
    if (!last_enable_refusal_.empty()) st.add("last_enable_refusal", last_enable_refusal_);
    st.add("scaling_refusals", scaling_refusals_);
    if (!last_scaling_refusal_.empty()) st.add("last_scaling_refusal", last_scaling_refusal_);
    st.addf("battery_v", "%.2f", has_voltage_ ? voltage_v_ : -1.0);
    st.add("battery_level", mk::batteryLevelName(bl));
    st.add("battery_warnings", battery_.counters().warnings);
    st.add("battery_hand_backs", battery_.counters().criticals);
    st.add("rc_switch", has_rc_switch_ ? (rc_switch_on_ ? "on" : "off") : "not reported");
    st.add("watchdog_timeout_s", params_.link.watchdog_timeout_s);
    st.add("watchdog_trips", c.watchdog_trips);
    st.add("commands_sent", c.commands_sent);
    st.add("releases_sent", c.releases_sent);
    st.add("commands_replaced", c.commands_replaced);
    st.add("commands_ignored_while_disabled", c.commands_ignored);
    st.add("non_finite_commands", non_finite_commands_);
    st.add("confirms_received", c.confirms_received);
    // Stamp -> command callback (EWMA); the write latency below adds the bridge's queueing.
    st.add("command_latency_s", latency_s_);
    st.add("latency_samples", latency_.size());
    st.add("latency_rejected", latency_.rejected());
    st.addf("latency_median_ms", "%.3f", 1e3 * latency_.median());
    st.addf("latency_p99_ms", "%.3f", 1e3 * latency_.p99());
    st.addf("latency_max_ms", "%.3f", 1e3 * latency_.max());
  }

  // Configuration (written in start() and, for the scaling, under mutex_).
  params::BridgeNodeSettings settings_;
  mk::MikroKopterParams params_;
  mk::BridgeSafetyParams safety_;
  Clock::time_point t0_;

  // Shared between the io thread and ROS callbacks, under mutex_.
  std::mutex mutex_;
  mk::StreamDecoder decoder_;
  mk::LinkState link_;
  mk::SampleConditioner conditioner_;
  mk::BatteryMonitor battery_;
  bool has_voltage_ = false, has_rc_switch_ = false, rc_switch_on_ = false;
  double voltage_v_ = 0.0;
  uint64_t enable_refusals_ = 0, scaling_refusals_ = 0, logged_hand_backs_ = 0;
  std::string last_enable_refusal_, last_scaling_refusal_;
  std::vector<Received> received_;
  ros::Time chunk_rx_;
  std::string last_error_;
  bool writing_ = false;
  bool baud_refused_ = false;
  uint64_t disconnects_ = 0, short_debug_frames_ = 0, imu_published_ = 0;
  uint64_t non_finite_commands_ = 0, latency_n_ = 0;
  double latency_s_ = 0.0;
  control::LatencyWindow latency_;
  ros::Time pending_stamp_, in_flight_stamp_;
  double imu_rate_hz_ = 0.0, last_rate_t_ = 0.0;
  uint64_t last_rate_count_ = 0;

  // io thread only.
  boost::asio::io_context io_;
  std::unique_ptr<boost::asio::serial_port> port_;
  boost::asio::steady_timer tick_timer_, reopen_timer_;
  std::array<uint8_t, 1024> rx_buf_{};
  std::string tx_buf_;
  ros::Time last_battery_stamp_;
  std::thread io_thread_;

  ros::Publisher imu_pub_, range_pub_, battery_pub_, latency_pub_;
  ros::Subscriber command_sub_;
  ros::ServiceServer enable_srv_;
  nodelets_ros::ReconfigureServer<MikroKopterBridgeConfig> reconfigure_;
  nodelets_ros::PeriodicDiagnostics diagnostics_;
};

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::MikroKopterBridgeNodelet, nodelet::Nodelet)
