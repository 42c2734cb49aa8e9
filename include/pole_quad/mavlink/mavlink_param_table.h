// The MAVLink bridge's parameters, each declared once (params/param_table.h): the ROS loader of
// the nodelet, validate() and docs/nodes.md come from this table. Names are the nodelet's private
// parameters (~autopilot, ~transport, ...), flat so that a launch file sets them directly.
#pragma once

#include <string>
#include <vector>

#include "pole_quad/mavlink/mavlink_params.h"
#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace mavlink {

enum class Transport { kUdp = 0, kSerial = 1 };

// How the nodelet reaches the autopilot and what it publishes (ROS-free: names and numbers).
struct BridgeNodeParams {
  Transport transport = Transport::kUdp;
  // UDP: we listen on udp_local_port; replies go to udp_remote_host:udp_remote_port, or, with
  // udp_remote_port 0, to wherever the autopilot's datagrams (those holding its frames) came from
  // (PX4 SITL, mavlink-router).
  std::string udp_local_host = "0.0.0.0";
  int udp_local_port = 14540;  // PX4's offboard API port
  std::string udp_remote_host = "127.0.0.1";
  int udp_remote_port = 0;
  std::string serial_device = "/dev/ttyACM0";
  int serial_baud = 921600;
  double reconnect_period_s = 0.5;
  double poll_period_s = 0.002;        // engagement timeouts and mode requests [s]
  std::string frame_id = "base_link";  // Imu: REP-103 FLU body
  std::string range_frame_id = "mav_range";
  double range_fov_rad = 0.5;
  double range_default_stddev_m = 0.02;  // when DISTANCE_SENSOR carries no variance
  // Imu covariances (REP-145: per axis, diagonal).
  double angle_stddev_rad = 0.01;
  double rate_stddev_radps = 0.02;
  double acc_stddev_mps2 = 0.2;
  double battery_period_s = 0.1;  // BatteryState at most this often [s]
};

struct MavlinkBridgeParams {
  BridgeNodeParams node;
  MavlinkLinkParams link;
  TimeSyncParams timesync;
  EngagementParams engagement;
  CommandLimits limits;
  PreflightParams preflight;
};

const params::Table<MavlinkBridgeParams>& mavlinkBridgeParamTable();
// Ranges plus what is not a range: PX4's 1 s stream rule, ports, the thrust interval.
std::vector<std::string> validate(const MavlinkBridgeParams& p);

}  // namespace mavlink
}  // namespace pole_quad
