// MAVLink bridge nodelet: the link between the onboard computer and a PX4 or ArduPilot autopilot,
// the counterpart of the MikroKopter bridge for vehicles whose attitude loop is an autopilot's.
// A thin adapter around the core (pole_quad/mavlink/): the codec and counting parser, the
// TIMESYNC clock mapping, the engagement state machine (PX4 OFFBOARD after 1 s of set-points,
// ArduPilot GUIDED_NOGPS; every hand-back latched) and the heading-keeping attitude target.
// The transport (UDP with Boost.Asio, or a serial port) runs on its own io thread; ROS callbacks
// take a short mutex and post their writes to it.
//
// Topics (node namespace), as the MikroKopter bridge's so that the filters and the controller
// are unchanged: sub attitude_thrust_command (pole_quad/AttitudeThrustCommand); pub imu
// (sensor_msgs/Imu, REP-103 FLU body in ENU, REP-145: the filters take it with
// imu_frame: rep103_flu), sonar (sensor_msgs/Range, the downward DISTANCE_SENSOR), battery
// (sensor_msgs/BatteryState), ~latency_s (std_msgs/Float64: command stamp -> SET_ATTITUDE_TARGET
// handed to the socket or port), diagnostics. Service ~enable_external_control (std_srvs/SetBool):
// true runs the pre-flight checks (mavlink::preflightCheck) and, when they pass, starts the
// set-point stream (the mode follows by the autopilot's rule); false hands back.
//
// Stamps: the autopilot's sample time (time_boot_ms / time_usec) mapped to ROS time by TIMESYNC;
// before the mapping has converged, or when it is implausible for a sample, the reception time
// (counted in the diagnostics).
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Float64.h>
#include <std_srvs/SetBool.h>
#include <pluginlib/class_list_macros.hpp>

#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/mavlink/codec.h"
#include "pole_quad/mavlink/command_conversion.h"
#include "pole_quad/mavlink/engagement.h"
#include "pole_quad/mavlink/mavlink_param_table.h"
#include "pole_quad/mavlink/stream_requests.h"
#include "pole_quad/mavlink/time_sync.h"
#include "ros_adapters/mavlink_params_ros.h"
#include "ros_adapters/nodelet_setup.h"
#include "ros_adapters/raw_serial_port.h"

namespace pole_quad {

namespace mav = pole_quad::mavlink;

class MavlinkBridgeNodelet
    : public nodelets_ros::CheckedNodelet<mavlink_ros::mavlinkBridgeConfigErrors> {
 public:
  MavlinkBridgeNodelet() : tick_timer_(io_), reopen_timer_(io_) {}
  ~MavlinkBridgeNodelet() override {
    diagnostics_.stop();
    // Unloaded while flying: ask for the hand-back mode once, rather than leaving the
    // autopilot to its own set-point-loss failsafe.
    std::optional<mav::Bytes> last;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (engagement_ &&
          (engagement_->state() == mav::EngageState::kEngaged ||
           engagement_->state() == mav::EngageState::kModeRequested) &&
          p_.engagement.hand_back_mode >= 0) {
        last = encoder_->doSetMode(target_system_, target_component_,
                                   static_cast<uint32_t>(p_.engagement.hand_back_mode));
      }
    }
    io_.stop();
    if (io_thread_.joinable()) io_thread_.join();
    if (last) writeNow(*last);
  }

 private:
  using Clock = std::chrono::steady_clock;
  // Monotonic seconds for the engagement timeouts (never jumps with clock adjustments).
  double mono() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override {
    t0_ = Clock::now();
    p_ = mavlink_ros::loadMavlinkBridgeParams(pnh);
    target_system_ = static_cast<uint8_t>(p_.link.target_system);
    target_component_ = static_cast<uint8_t>(p_.link.target_component);
    encoder_ = std::make_unique<mav::Encoder>(static_cast<uint8_t>(p_.link.system_id),
                                              static_cast<uint8_t>(p_.link.component_id));
    mav::ParserParams pp;
    pp.target_system = target_system_;
    pp.target_component = target_component_;
    parser_ = std::make_unique<mav::StreamParser>(pp);
    parser_->setHandler([this](const mav::Decoded& d) { onMessage(d); });
    parser_->setFrameObserver([this](uint32_t id) { streams_->onMessage(id, mono()); });
    timesync_ = mav::TimeSync(p_.timesync);
    engagement_ = std::make_unique<mav::Engagement>(p_.engagement);
    streams_ = std::make_unique<mav::StreamRequests>(p_.link, p_.engagement.autopilot);

    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", 10);
    range_pub_ = nh.advertise<sensor_msgs::Range>("sonar", 10);
    battery_pub_ = nh.advertise<sensor_msgs::BatteryState>("battery", 10);
    latency_pub_ = pnh.advertise<std_msgs::Float64>("latency_s", 100);
    command_sub_ =
        nh.subscribe("attitude_thrust_command", 10, &MavlinkBridgeNodelet::commandCallback, this,
                     ros::TransportHints().tcpNoDelay());
    enable_srv_ = pnh.advertiseService("enable_external_control",
                                       &MavlinkBridgeNodelet::enableCallback, this);
    diagnostics_
        .start(nh, pnh, getName(), endpointName(), "MAVLink link", this,
               &MavlinkBridgeNodelet::diagnoseLink)
        .add("MAVLink external control", this, &MavlinkBridgeNodelet::diagnoseControl);

    boost::asio::post(io_, [this] { openTransport(); });
    startTick();
    io_thread_ = std::thread([this] { io_.run(); });
    NODELET_INFO("MAVLink bridge (%s) on %s; external control disabled until %s",
                 mav::autopilotName(p_.engagement.autopilot), endpointName().c_str(),
                 enable_srv_.getService().c_str());
  }

  std::string endpointName() const {
    if (p_.node.transport == mav::Transport::kSerial) {
      return p_.node.serial_device + "@" + std::to_string(p_.node.serial_baud);
    }
    return "udp:" + p_.node.udp_local_host + ":" + std::to_string(p_.node.udp_local_port);
  }

  // ------------------------------------------------------------------ io thread: transport
  void openTransport() {
    boost::system::error_code ec;
    if (p_.node.transport == mav::Transport::kUdp) {
      using boost::asio::ip::udp;
      socket_ = std::make_unique<udp::socket>(io_);
      const auto local = boost::asio::ip::make_address(p_.node.udp_local_host, ec);
      if (!ec) socket_->open(local.is_v6() ? udp::v6() : udp::v4(), ec);
      if (!ec) socket_->set_option(udp::socket::reuse_address(true), ec);
      if (!ec)
        socket_->bind(udp::endpoint(local, static_cast<uint16_t>(p_.node.udp_local_port)), ec);
      if (!ec && p_.node.udp_remote_port != 0) {
        const auto remote = boost::asio::ip::make_address(p_.node.udp_remote_host, ec);
        if (!ec) {
          remote_ = udp::endpoint(remote, static_cast<uint16_t>(p_.node.udp_remote_port));
          have_remote_ = true;
        }
      }
      if (ec) {
        failOpen(ec.message());
        return;
      }
      NODELET_INFO("MAVLink bridge: listening on %s", endpointName().c_str());
      startReceive();
    } else {
      serial_ = std::make_unique<boost::asio::serial_port>(io_);
      serial_->open(p_.node.serial_device, ec);
      using boost::asio::serial_port_base;
      if (!ec) serial_->set_option(serial_port_base::baud_rate(p_.node.serial_baud), ec);
      nodelets_ros::makeRaw8N1(*serial_, ec);
      if (ec) {
        failOpen(p_.node.serial_device + ": " + ec.message());
        return;
      }
      NODELET_INFO("MAVLink bridge: %s open", endpointName().c_str());
      startSerialRead();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    open_ = true;
    ++connections_;
    last_error_.clear();
  }

  void failOpen(const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_error_ = why;
    }
    boost::system::error_code ignored;
    if (socket_) socket_->close(ignored);
    if (serial_) serial_->close(ignored);
    socket_.reset();
    serial_.reset();
    NODELET_WARN_THROTTLE(10.0, "MAVLink bridge: cannot open %s (%s); retrying",
                          endpointName().c_str(), why.c_str());
    reopen_timer_.expires_after(std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(p_.node.reconnect_period_s)));
    reopen_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) openTransport();
    });
  }

  void lost(const std::string& why) {
    NODELET_WARN("MAVLink bridge: %s lost (%s); reconnecting", endpointName().c_str(), why.c_str());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = false;
      ++disconnects_;
    }
    failOpen(why);
  }

  void startReceive() {
    socket_->async_receive_from(boost::asio::buffer(rx_buf_), sender_,
                                [this](const boost::system::error_code& ec, std::size_t n) {
                                  if (ec == boost::asio::error::operation_aborted) return;
                                  if (ec) {
                                    // ICMP port unreachable from an earlier send_to surfaces here:
                                    // not a lost socket.
                                    if (ec != boost::asio::error::connection_refused) {
                                      lost("receive: " + ec.message());
                                      return;
                                    }
                                  } else {
                                    from_target_ = false;
                                    received(n);
                                    // Learn the peer only from a datagram that carried the
                                    // autopilot's frames, so that a ground station or a stray
                                    // sender on the same port cannot divert the set-points.
                                    if (p_.node.udp_remote_port == 0 && from_target_) {
                                      remote_ = sender_;
                                      have_remote_ = true;
                                    }
                                  }
                                  if (socket_) startReceive();
                                });
  }

  void startSerialRead() {
    serial_->async_read_some(boost::asio::buffer(rx_buf_),
                             [this](const boost::system::error_code& ec, std::size_t n) {
                               if (ec == boost::asio::error::operation_aborted) return;
                               if (ec || n == 0) {
                                 lost(ec ? ec.message() : "end of file");
                                 return;
                               }
                               received(n);
                               if (serial_) startSerialRead();
                             });
  }

  // io thread: bytes of the transport through the parser; publishing outside the mutex.
  void received(std::size_t n) {
    std::vector<Outgoing> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      rx_ros_ = ros::Time::now();
      bytes_received_ += n;
      parser_->feed(rx_buf_.data(), n);
      out.swap(pending_pub_);
    }
    for (Outgoing& o : out) publish(o);
    for (const mav::Bytes& b : replies_) writeNow(b);
    replies_.clear();
  }

  // io thread only: one datagram per message on UDP; a blocking write on a serial port (its
  // kernel buffer holds far more than one control period's messages).
  void writeNow(const mav::Bytes& b) {
    boost::system::error_code ec;
    if (socket_) {
      if (!have_remote_) {
        ++writes_without_peer_;
        return;
      }
      socket_->send_to(boost::asio::buffer(b), remote_, 0, ec);
    } else if (serial_) {
      boost::asio::write(*serial_, boost::asio::buffer(b), ec);
    } else {
      ++writes_without_peer_;
      return;
    }
    if (ec) {
      ++write_errors_;
      if (serial_) lost("write: " + ec.message());
      return;
    }
    bytes_sent_ += b.size();
  }

  // ------------------------------------------------------------------ messages (under mutex_)
  struct Outgoing {
    enum class Kind { kImu, kRange, kBattery } kind;
    ros::Time stamp;
    mav::ImuSample imu;
    std::optional<mav::AttitudeSample> attitude;
    mav::RangeSample range;
    mav::BatterySample battery;
  };

  ros::Time stampOf(double autopilot_s) {
    const double t = timesync_.toLocal(autopilot_s, rx_ros_.toSec());
    return t > 0.0 ? ros::Time(t) : rx_ros_;
  }

  void onMessage(const mav::Decoded& d) {
    from_target_ = true;  // the parser delivers only the target system's frames
    const double t = mono();
    using K = mav::Decoded::Kind;
    switch (d.kind) {
      case K::kHeartbeat:
        // The first HEARTBEAT after a silence: the autopilot may have rebooted, ask again.
        if (engagement_->lastHeartbeatS() < 0.0 ||
            t - engagement_->lastHeartbeatS() > p_.engagement.link_timeout_s) {
          streams_->restart();
        }
        engagement_->onHeartbeat(d.heartbeat, t);
        logHandBacks();
        break;
      case K::kAttitude:
        attitude_ = d.attitude;
        attitude_t_ = t;
        break;
      case K::kImu: {
        imu_t_ = t;
        Outgoing o;
        o.kind = Outgoing::Kind::kImu;
        o.stamp = stampOf(d.imu.autopilot_time_s);
        o.imu = d.imu;
        // The newest attitude goes with it when it is no older than two IMU periods.
        if (attitude_ && std::abs(attitude_->autopilot_time_s - d.imu.autopilot_time_s) < 0.05) {
          o.attitude = attitude_;
        }
        pending_pub_.push_back(o);
        break;
      }
      case K::kRange: {
        Outgoing o;
        o.kind = Outgoing::Kind::kRange;
        o.stamp = stampOf(d.range.autopilot_time_s);
        o.range = d.range;
        pending_pub_.push_back(o);
        break;
      }
      case K::kBattery: {
        battery_ = d.battery;
        if ((rx_ros_ - last_battery_pub_).toSec() < p_.node.battery_period_s) break;
        last_battery_pub_ = rx_ros_;
        Outgoing o;
        o.kind = Outgoing::Kind::kBattery;
        o.stamp = rx_ros_;  // battery messages carry no sample time
        o.battery = d.battery;
        pending_pub_.push_back(o);
        break;
      }
      case K::kTimesync:
        if (auto reply = timesync_.onTimesync(d.timesync, rx_ros_.toSec())) {
          replies_.push_back(encoder_->timesync(*reply));
        }
        break;
      case K::kCommandAck:
        if (d.ack.command == mav::ids::kCmdDoSetMode) {
          last_mode_ack_ = d.ack.result;
          engagement_->onModeAck(d.ack.result, t);
          logHandBacks();
        }
        break;
    }
  }

  void publish(const Outgoing& o) {
    if (o.kind == Outgoing::Kind::kImu) {
      sensor_msgs::ImuPtr m(new sensor_msgs::Imu);
      m->header.stamp = o.stamp;
      m->header.frame_id = p_.node.frame_id;
      const double av = p_.node.angle_stddev_rad * p_.node.angle_stddev_rad;
      if (o.attitude) {
        m->orientation.w = o.attitude->enu_from_flu.w();
        m->orientation.x = o.attitude->enu_from_flu.x();
        m->orientation.y = o.attitude->enu_from_flu.y();
        m->orientation.z = o.attitude->enu_from_flu.z();
        m->orientation_covariance = {av, 0, 0, 0, av, 0, 0, 0, av};
      } else {
        m->orientation.w = 1.0;
        m->orientation_covariance[0] = -1.0;  // REP-145: no orientation estimate
      }
      const double rv = p_.node.rate_stddev_radps * p_.node.rate_stddev_radps;
      const double acv = p_.node.acc_stddev_mps2 * p_.node.acc_stddev_mps2;
      m->angular_velocity.x = o.imu.gyro_flu_radps.x();
      m->angular_velocity.y = o.imu.gyro_flu_radps.y();
      m->angular_velocity.z = o.imu.gyro_flu_radps.z();
      m->angular_velocity_covariance = {rv, 0, 0, 0, rv, 0, 0, 0, rv};
      m->linear_acceleration.x = o.imu.accel_flu_mps2.x();
      m->linear_acceleration.y = o.imu.accel_flu_mps2.y();
      m->linear_acceleration.z = o.imu.accel_flu_mps2.z();
      m->linear_acceleration_covariance = {acv, 0, 0, 0, acv, 0, 0, 0, acv};
      imu_pub_.publish(m);
      ++imu_published_;
    } else if (o.kind == Outgoing::Kind::kRange) {
      sensor_msgs::RangePtr m(new sensor_msgs::Range);
      m->header.stamp = o.stamp;
      m->header.frame_id = p_.node.range_frame_id;
      m->radiation_type = sensor_msgs::Range::ULTRASOUND;
      m->field_of_view = static_cast<float>(p_.node.range_fov_rad);
      m->min_range = static_cast<float>(o.range.min_m);
      m->max_range = static_cast<float>(o.range.max_m);
      m->range = static_cast<float>(o.range.range_m);
      range_pub_.publish(m);
      ++range_published_;
    } else {
      sensor_msgs::BatteryStatePtr m(new sensor_msgs::BatteryState);
      m->header.stamp = o.stamp;
      m->voltage = static_cast<float>(o.battery.voltage_v);
      m->current = o.battery.current_a < 0.0 ? std::numeric_limits<float>::quiet_NaN()
                                             : static_cast<float>(-o.battery.current_a);
      m->percentage = o.battery.remaining < 0.0 ? std::numeric_limits<float>::quiet_NaN()
                                                : static_cast<float>(o.battery.remaining);
      m->charge = m->capacity = m->design_capacity = std::numeric_limits<float>::quiet_NaN();
      m->present = true;
      m->power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_DISCHARGING;
      battery_pub_.publish(m);
    }
  }

  // ------------------------------------------------------------------ io thread: tick
  void startTick() {
    tick_timer_.expires_after(std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(p_.node.poll_period_s)));
    tick_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      tick();
      startTick();
    });
  }

  void tick() {
    std::vector<mav::Bytes> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double t = mono();
      if (auto r = engagement_->poll(t)) {
        out.push_back(encoder_->doSetMode(target_system_, target_component_, r->mode));
        if (!r->hand_back) {
          NODELET_INFO_THROTTLE(
              1.0, "MAVLink bridge: asking for %s",
              p_.engagement.autopilot == mav::Autopilot::kPx4 ? "OFFBOARD" : "GUIDED_NOGPS");
        }
      }
      logHandBacks();
      if (t >= next_heartbeat_t_) {
        next_heartbeat_t_ = t + 1.0 / p_.link.heartbeat_rate_hz;
        out.push_back(encoder_->heartbeat());
      }
      if (t >= next_timesync_t_) {
        next_timesync_t_ = t + 1.0 / p_.link.timesync_rate_hz;
        out.push_back(encoder_->timesync(timesync_.request(ros::Time::now().toSec())));
      }
      if (engagement_->lastHeartbeatS() >= 0.0) {  // ask only a peer that is there
        for (const mav::StreamRequest& s : streams_->due(t)) {
          out.push_back(encoder_->setMessageInterval(target_system_, target_component_,
                                                     s.message_id, s.rate_hz));
        }
      }
    }
    for (const mav::Bytes& b : out) writeNow(b);
  }

  // Under mutex_: one log line per latched hand-back.
  void logHandBacks() {
    const auto& c = engagement_->counters();
    if (c.engagements != logged_engagements_) {
      logged_engagements_ = c.engagements;
      NODELET_INFO("MAVLink bridge: the autopilot follows the set-points");
    }
    if (c.hand_backs == logged_hand_backs_) return;
    logged_hand_backs_ = c.hand_backs;
    NODELET_WARN("MAVLink bridge: handed back (%s); latched until %s",
                 mav::handBackReasonName(engagement_->lastReason()),
                 enable_srv_.getService().c_str());
  }

  // ------------------------------------------------------------------ ROS callbacks
  void commandCallback(const AttitudeThrustCommand::ConstPtr& msg) {
    mav::Bytes frame;
    ros::Time stamp = msg->header.stamp;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double t = mono();
      mav::AttitudeCommand c;
      c.roll_rad = msg->roll;
      c.pitch_rad = msg->pitch;
      c.yaw_rate_radps = msg->yaw_rate;
      c.thrust = msg->thrust;
      c.valid = msg->valid;
      mav::AttitudeTarget target;
      // Without a fresh heading the quaternion would turn the vehicle: a release instead.
      const bool heading_ok =
          attitude_ && attitude_t_ >= 0.0 && t - attitude_t_ <= p_.preflight.max_sample_age_s;
      const bool ok = heading_ok && mav::attitudeTargetFromCommand(c, attitude_->heading_ned_rad,
                                                                   p_.limits, &target);
      if (msg->valid && !ok) ++unusable_commands_;
      if (engagement_->onCommand(ok, t)) {
        const uint32_t boot_ms = static_cast<uint32_t>(std::llround(t * 1e3));
        frame = encoder_->setAttitudeTarget(boot_ms, target_system_, target_component_, target);
      }
      logHandBacks();
    }
    if (frame.empty()) return;
    boost::asio::post(io_, [this, frame, stamp] {
      writeNow(frame);
      if (stamp.isZero()) return;
      std_msgs::Float64Ptr m(new std_msgs::Float64);
      m->data = (ros::Time::now() - stamp).toSec();
      latency_pub_.publish(m);
    });
  }

  bool enableCallback(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = mono();
    if (!req.data) {
      engagement_->disable(t);
      res.success = true;
      res.message = "external control disabled";
      NODELET_INFO("MAVLink bridge: external control disabled by the operator");
      return true;
    }
    mav::PreflightInputs in;
    in.t_s = t;
    in.has_heartbeat = engagement_->lastHeartbeat().has_value();
    if (in.has_heartbeat) in.heartbeat = *engagement_->lastHeartbeat();
    in.heartbeat_t_s = engagement_->lastHeartbeatS();
    in.attitude_t_s = attitude_t_;
    in.imu_t_s = imu_t_;
    in.timesync_ok = timesync_.synced();
    in.has_battery = battery_.has_value();
    if (battery_) in.battery_v = battery_->voltage_v;
    const mav::PreflightResult r = mav::preflightCheck(in, p_.preflight, p_.engagement);
    if (!r.ok) {
      ++enable_refusals_;
      last_enable_refusal_ = r.message;
      res.success = false;
      res.message = r.message;
      NODELET_WARN("MAVLink bridge: enable refused: %s", r.message.c_str());
      return true;
    }
    engagement_->enable(t);
    res.success = true;
    res.message =
        std::string("external control enabled; ") +
        (p_.engagement.autopilot == mav::Autopilot::kPx4
             ? "OFFBOARD is asked for after " +
                   params::formatNumber(p_.engagement.px4_stream_before_mode_s) + " s of set-points"
             : "GUIDED_NOGPS is asked for with the first set-point");
    NODELET_INFO("MAVLink bridge: %s", res.message.c_str());
    return true;
  }

  // ------------------------------------------------------------------ diagnostics
  void diagnoseLink(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    using diagnostic_msgs::DiagnosticStatus;
    const double t = mono();
    const double hb_age =
        engagement_->lastHeartbeatS() < 0.0 ? -1.0 : t - engagement_->lastHeartbeatS();
    const bool alive = hb_age >= 0.0 && hb_age <= p_.engagement.link_timeout_s;
    st.summary(!open_  ? DiagnosticStatus::ERROR
               : alive ? DiagnosticStatus::OK
                       : DiagnosticStatus::WARN,
               !open_  ? "closed"
               : alive ? "autopilot heartbeat"
                       : "no heartbeat");
    st.add("endpoint", endpointName());
    st.add("autopilot", mav::autopilotName(p_.engagement.autopilot));
    st.add("last_error", last_error_);
    st.add("connections", connections_);
    st.add("disconnects", disconnects_);
    st.addf("seconds_since_heartbeat", "%.3f", hb_age);
    const mav::ParserStats& s = parser_->stats();
    st.add("bytes_received", bytes_received_);
    st.add("bytes_sent", bytes_sent_.load());
    st.add("frames_received", s.frames);
    for (int i = 0; i < mav::kRejectionCount; ++i) {
      st.add(std::string("rejected_") + mav::rejectionName(static_cast<mav::Rejection>(i)),
             s.rejected[i]);
    }
    st.add("sequence_gaps", s.sequence_gaps);
    st.add("frames_lost", s.frames_lost);
    st.add("frames_other_source", s.other_source);
    st.add("frames_not_used", s.not_used);
    st.add("frames_mavlink1", s.mavlink1);
    st.add("write_errors", write_errors_.load());
    st.add("writes_without_peer", writes_without_peer_.load());
    st.add("stream_requests_sent", streams_->requestsSent());
    st.add("imu_published", imu_published_);
    st.add("range_published", range_published_);
    const mav::TimeSyncCounters& tc = timesync_.counters();
    st.add("timesync_synced", timesync_.synced());
    st.addf("timesync_offset_s", "%.6f", timesync_.offsetS());
    st.addf("timesync_rtt_ms", "%.3f", 1e3 * timesync_.lastRttS());
    st.add("timesync_samples", tc.samples);
    st.add("timesync_rejected_rtt", tc.rejected_rtt);
    st.add("timesync_resets", tc.resets);
    st.add("timesync_requests_answered", tc.requests_answered);
    st.add("stamps_unsynced", tc.unsynced_stamps);
    st.add("stamps_implausible", tc.implausible_stamps);
    if (battery_) st.addf("battery_v", "%.2f", battery_->voltage_v);
  }

  void diagnoseControl(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    using diagnostic_msgs::DiagnosticStatus;
    const mav::EngageState s = engagement_->state();
    std::string summary = mav::engageStateName(s);
    if (s == mav::EngageState::kHandedBack) {
      summary += std::string(": ") + mav::handBackReasonName(engagement_->lastReason());
    }
    st.summary(s == mav::EngageState::kHandedBack ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
               summary);
    const mav::EngagementCounters& c = engagement_->counters();
    st.add("external_control_enabled", engagement_->enabled());
    if (const auto& hb = engagement_->lastHeartbeat()) {
      st.add("armed", hb->armed);
      st.add("custom_mode", hb->custom_mode);
      st.add("in_control_mode", mav::inControlMode(p_.engagement.autopilot, hb->custom_mode));
    }
    st.add("hand_backs", c.hand_backs);
    for (int i = 1; i < mav::kHandBackReasonCount; ++i) {
      st.add(
          std::string("hand_backs_") + mav::handBackReasonName(static_cast<mav::HandBackReason>(i)),
          c.hand_backs_by[i]);
    }
    st.add("last_hand_back_reason", mav::handBackReasonName(engagement_->lastReason()));
    st.add("enables", c.enables);
    st.add("enable_refusals", enable_refusals_);
    if (!last_enable_refusal_.empty()) st.add("last_enable_refusal", last_enable_refusal_);
    st.add("setpoints_sent", c.setpoints_sent);
    st.add("commands_ignored_while_disabled", c.commands_ignored);
    st.add("commands_refused_latched", c.commands_refused_latched);
    st.add("unusable_commands", unusable_commands_);
    st.add("stream_restarts", c.stream_restarts);
    st.add("mode_requests", c.mode_requests);
    st.add("hand_back_requests", c.hand_back_requests);
    st.add("last_mode_ack", static_cast<int>(last_mode_ack_));
    st.add("engagements", c.engagements);
  }

  // Configuration (written in start()).
  mav::MavlinkBridgeParams p_;
  uint8_t target_system_ = 1, target_component_ = 1;
  Clock::time_point t0_;

  // Shared between the io thread and ROS callbacks, under mutex_.
  std::mutex mutex_;
  std::unique_ptr<mav::Encoder> encoder_;
  std::unique_ptr<mav::StreamParser> parser_;
  mav::TimeSync timesync_;
  std::unique_ptr<mav::Engagement> engagement_;
  std::unique_ptr<mav::StreamRequests> streams_;
  std::optional<mav::AttitudeSample> attitude_;
  std::optional<mav::BatterySample> battery_;
  double attitude_t_ = -1.0, imu_t_ = -1.0;
  double next_heartbeat_t_ = 0.0, next_timesync_t_ = 0.0;
  ros::Time rx_ros_, last_battery_pub_;
  std::vector<Outgoing> pending_pub_;
  std::string last_error_, last_enable_refusal_;
  bool open_ = false;
  uint8_t last_mode_ack_ = 255;
  uint64_t connections_ = 0, disconnects_ = 0, bytes_received_ = 0, enable_refusals_ = 0;
  uint64_t imu_published_ = 0, range_published_ = 0, unusable_commands_ = 0;
  uint64_t logged_hand_backs_ = 0, logged_engagements_ = 0;
  // Written by the io thread, read by the diagnostics without the mutex.
  std::atomic<uint64_t> bytes_sent_{0}, write_errors_{0}, writes_without_peer_{0};

  // io thread only.
  boost::asio::io_context io_;
  std::unique_ptr<boost::asio::ip::udp::socket> socket_;
  std::unique_ptr<boost::asio::serial_port> serial_;
  boost::asio::ip::udp::endpoint sender_, remote_;
  bool have_remote_ = false;
  bool from_target_ = false;  // the current datagram held a frame of the autopilot
  boost::asio::steady_timer tick_timer_, reopen_timer_;
  std::array<uint8_t, 2048> rx_buf_{};
  std::vector<mav::Bytes> replies_;  // TIMESYNC answers, filled under mutex_ in received()
  std::thread io_thread_;

  ros::Publisher imu_pub_, range_pub_, battery_pub_, latency_pub_;
  ros::Subscriber command_sub_;
  ros::ServiceServer enable_srv_;
  nodelets_ros::PeriodicDiagnostics diagnostics_;
};

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::MavlinkBridgeNodelet, nodelet::Nodelet)
