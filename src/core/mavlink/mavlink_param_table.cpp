#include "pole_quad/mavlink/mavlink_param_table.h"

namespace pole_quad {
namespace mavlink {

using params::any;
using params::closed;
using params::positive;
constexpr params::Change kS = params::Change::kStartup;

const params::Table<MavlinkBridgeParams>& mavlinkBridgeParamTable() {
  static const params::Table<MavlinkBridgeParams> t = [] {
    params::Table<MavlinkBridgeParams> t;
    using P = MavlinkBridgeParams;
    // Node and transport.
    t.add("transport", POLE_QUAD_MEMBER(P, node.transport), any(), "-", kS,
          "udp (Boost.Asio datagrams) or serial", {"udp", "serial"});
    t.add("udp_local_host", POLE_QUAD_MEMBER(P, node.udp_local_host), any(), "-", kS,
          "Address the bridge listens on");
    t.add("udp_local_port", POLE_QUAD_MEMBER(P, node.udp_local_port), closed(1, 65535), "-", kS,
          "Port the bridge listens on (PX4 offboard: 14540; ArduPilot SITL: 14550)");
    t.add("udp_remote_host", POLE_QUAD_MEMBER(P, node.udp_remote_host), any(), "-", kS,
          "Autopilot's address (used when udp_remote_port is not 0)");
    t.add("udp_remote_port", POLE_QUAD_MEMBER(P, node.udp_remote_port), closed(0, 65535), "-", kS,
          "Autopilot's port; 0: reply to the sender of the autopilot's last datagram");
    t.add("serial_device", POLE_QUAD_MEMBER(P, node.serial_device), any(), "-", kS,
          "Serial device of the autopilot's TELEM port");
    t.add("serial_baud", POLE_QUAD_MEMBER(P, node.serial_baud), closed(9600, 4000000), "bit/s", kS,
          "Serial rate, 8N1 (PX4 TELEM2 921600, ArduPilot SERIALn_BAUD)");
    t.add("reconnect_period_s", POLE_QUAD_MEMBER(P, node.reconnect_period_s), positive(60.0), "s",
          kS, "Retry period while the port cannot be opened");
    t.add("poll_period_s", POLE_QUAD_MEMBER(P, node.poll_period_s), closed(0.0005, 0.05), "s", kS,
          "Period of the engagement timeouts and mode requests");
    t.add("frame_id", POLE_QUAD_MEMBER(P, node.frame_id), any(), "-", kS,
          "frame_id of imu (REP-103 FLU body)");
    t.add("range_frame_id", POLE_QUAD_MEMBER(P, node.range_frame_id), any(), "-", kS,
          "frame_id of sonar (the downward DISTANCE_SENSOR)");
    t.add("range_fov_rad", POLE_QUAD_MEMBER(P, node.range_fov_rad), positive(3.2), "rad", kS,
          "field_of_view of sonar");
    t.add("range_default_stddev_m", POLE_QUAD_MEMBER(P, node.range_default_stddev_m), positive(1.0),
          "m", kS, "Range noise used when DISTANCE_SENSOR has no covariance");
    t.add("angle_stddev_rad", POLE_QUAD_MEMBER(P, node.angle_stddev_rad), positive(1.0), "rad", kS,
          "Imu orientation covariance (diagonal)");
    t.add("rate_stddev_radps", POLE_QUAD_MEMBER(P, node.rate_stddev_radps), positive(10.0), "rad/s",
          kS, "Imu angular velocity covariance (diagonal)");
    t.add("acc_stddev_mps2", POLE_QUAD_MEMBER(P, node.acc_stddev_mps2), positive(10.0), "m/s^2", kS,
          "Imu linear acceleration covariance (diagonal)");
    t.add("battery_period_s", POLE_QUAD_MEMBER(P, node.battery_period_s), positive(10.0), "s", kS,
          "battery (BatteryState) at most this often");
    // Link.
    t.add("system_id", POLE_QUAD_MEMBER(P, link.system_id), closed(1, 255), "-", kS,
          "Our MAVLink system id (a companion uses the vehicle's)");
    t.add("component_id", POLE_QUAD_MEMBER(P, link.component_id), closed(1, 255), "-", kS,
          "Our component id (191: MAV_COMP_ID_ONBOARD_COMPUTER)");
    t.add("target_system", POLE_QUAD_MEMBER(P, link.target_system), closed(1, 255), "-", kS,
          "The autopilot's system id (PX4 MAV_SYS_ID, ArduPilot SYSID_THISMAV)");
    t.add("target_component", POLE_QUAD_MEMBER(P, link.target_component), closed(1, 255), "-", kS,
          "The autopilot's component id");
    t.add("heartbeat_rate_hz", POLE_QUAD_MEMBER(P, link.heartbeat_rate_hz), closed(1.0, 10.0), "Hz",
          kS, "Our HEARTBEAT");
    t.add("attitude_rate_hz", POLE_QUAD_MEMBER(P, link.attitude_rate_hz), closed(0.0, 500.0), "Hz",
          kS, "ATTITUDE_QUATERNION requested (0: not requested)");
    t.add("imu_rate_hz", POLE_QUAD_MEMBER(P, link.imu_rate_hz), closed(0.0, 500.0), "Hz", kS,
          "HIGHRES_IMU (ArduPilot: SCALED_IMU) requested (0: not requested)");
    t.add("range_rate_hz", POLE_QUAD_MEMBER(P, link.range_rate_hz), closed(0.0, 100.0), "Hz", kS,
          "DISTANCE_SENSOR requested (0: not requested)");
    t.add("battery_rate_hz", POLE_QUAD_MEMBER(P, link.battery_rate_hz), closed(0.0, 10.0), "Hz", kS,
          "BATTERY_STATUS and SYS_STATUS requested (0: not requested)");
    t.add("stream_request_retry_s", POLE_QUAD_MEMBER(P, link.stream_request_retry_s),
          closed(0.2, 60.0), "s", kS, "A requested stream not seen this long is requested again");
    t.add("timesync_rate_hz", POLE_QUAD_MEMBER(P, link.timesync_rate_hz), closed(0.2, 50.0), "Hz",
          kS, "Our TIMESYNC requests");
    // TIMESYNC.
    t.add("timesync_max_rtt_s", POLE_QUAD_MEMBER(P, timesync.max_rtt_s), positive(1.0), "s", kS,
          "Slower TIMESYNC replies are ignored");
    t.add("timesync_gain", POLE_QUAD_MEMBER(P, timesync.offset_gain), positive(1.0), "-", kS,
          "Filter gain of the clock offset");
    t.add("timesync_reset_jump_s", POLE_QUAD_MEMBER(P, timesync.reset_jump_s), positive(100.0), "s",
          kS, "An offset this far off (timesync_reset_after times in a row) restarts the estimate");
    t.add("timesync_reset_after", POLE_QUAD_MEMBER(P, timesync.reset_after), closed(1, 100), "-",
          kS, "Disagreeing samples in a row before a restart");
    t.add("timesync_min_samples", POLE_QUAD_MEMBER(P, timesync.min_samples), closed(1, 1000), "-",
          kS, "Samples before the mapping is used for stamps");
    t.add("timesync_max_sample_age_s", POLE_QUAD_MEMBER(P, timesync.max_sample_age_s),
          positive(10.0), "s", kS, "A mapped stamp older than this at reception is refused");
    // Engagement.
    t.add("autopilot", POLE_QUAD_MEMBER(P, engagement.autopilot), any(), "-", kS,
          "px4 (OFFBOARD) or ardupilot (GUIDED_NOGPS)", {"px4", "ardupilot"});
    t.add("px4_stream_before_mode_s", POLE_QUAD_MEMBER(P, engagement.px4_stream_before_mode_s),
          closed(1.0, 10.0), "s", kS,
          "PX4: set-points streamed this long before OFFBOARD is asked for");
    t.add("command_timeout_s", POLE_QUAD_MEMBER(P, engagement.command_timeout_s), closed(0.02, 0.5),
          "s", kS,
          "A set-point older than this breaks the stream (hand-back once the mode was asked for)");
    t.add("link_timeout_s", POLE_QUAD_MEMBER(P, engagement.link_timeout_s), closed(0.5, 10.0), "s",
          kS, "No HEARTBEAT this long: the link is lost (hand-back)");
    t.add("mode_retry_s", POLE_QUAD_MEMBER(P, engagement.mode_retry_s), closed(0.05, 5.0), "s", kS,
          "DO_SET_MODE repeated this often until the HEARTBEAT shows the mode");
    t.add("mode_timeout_s", POLE_QUAD_MEMBER(P, engagement.mode_timeout_s), closed(0.2, 30.0), "s",
          kS, "Mode not reached this long: given up (hand-back, mode_refused)");
    t.add(
        "hand_back_mode", POLE_QUAD_MEMBER(P, engagement.hand_back_mode), closed(-1, 255), "-", kS,
        "Mode asked for on a hand-back (PX4 main mode: 2 ALTCTL; ArduPilot: 2 ALT_HOLD); -1: none");
    // Command limits.
    t.add("max_tilt_rad", POLE_QUAD_MEMBER(P, limits.max_tilt_rad), positive(1.0), "rad", kS,
          "Clamp of |roll|, |pitch| sent");
    t.add("max_yaw_rate_radps", POLE_QUAD_MEMBER(P, limits.max_yaw_rate_radps), positive(5.0),
          "rad/s", kS, "Clamp of |yaw rate| sent");
    t.add("thrust_min", POLE_QUAD_MEMBER(P, limits.thrust_min), closed(0.0, 1.0), "-", kS,
          "Lowest thrust sent");
    t.add("thrust_max", POLE_QUAD_MEMBER(P, limits.thrust_max), closed(0.0, 1.0), "-", kS,
          "Highest thrust sent (must exceed thrust_min)");
    // Pre-flight checks.
    t.add("preflight_require_armed", POLE_QUAD_MEMBER(P, preflight.require_armed), any(), "-", kS,
          "Enable only when the HEARTBEAT reports armed");
    t.add("preflight_max_sample_age_s", POLE_QUAD_MEMBER(P, preflight.max_sample_age_s),
          positive(5.0), "s", kS, "Attitude and IMU must be younger than this at the enable");
    t.add("preflight_require_timesync", POLE_QUAD_MEMBER(P, preflight.require_timesync), any(), "-",
          kS, "Enable only once TIMESYNC has converged");
    t.add("preflight_min_battery_v", POLE_QUAD_MEMBER(P, preflight.min_battery_v),
          closed(-1.0, 100.0), "V", kS, "Enable only at or above this voltage; -1: no check");
    return t;
  }();
  return t;
}

std::vector<std::string> validate(const MavlinkBridgeParams& p) {
  std::vector<std::string> e = params::validate(mavlinkBridgeParamTable(), p);
  if (!(p.limits.thrust_min < p.limits.thrust_max)) {
    e.push_back("thrust_min (" + params::formatNumber(p.limits.thrust_min) +
                ") must be below thrust_max (" + params::formatNumber(p.limits.thrust_max) + ")");
  }
  if (p.engagement.command_timeout_s >= p.engagement.link_timeout_s) {
    e.push_back("command_timeout_s must be below link_timeout_s");
  }
  if (p.link.system_id == p.link.target_system && p.link.component_id == p.link.target_component) {
    e.push_back(
        "(system_id, component_id) must differ from the autopilot's (target_system, "
        "target_component)");
  }
  return e;
}

}  // namespace mavlink
}  // namespace pole_quad
