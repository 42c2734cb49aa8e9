// What the MAVLink bridge reads from an autopilot, as plain structs already turned into ROS's
// conventions (REP-103: body FLU, world ENU; REP-145: accelerometer reads +g up at rest), so that
// the nodelet only copies fields. Times are the autopilot's own clock [s since its boot]; the
// TIMESYNC mapping (time_sync.h) turns them into the onboard computer's time. The conversions
// from the wire's FRD/NED are in codec.cpp, the one place that sees the generated headers.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace pole_quad {
namespace mavlink {

enum class Autopilot { kPx4 = 0, kArduPilot = 1 };
const char* autopilotName(Autopilot a);

struct Heartbeat {
  uint8_t type = 0;       // MAV_TYPE
  uint8_t autopilot = 0;  // MAV_AUTOPILOT
  uint8_t base_mode = 0;
  uint32_t custom_mode = 0;
  uint8_t system_status = 0;
  bool armed = false;  // base_mode & MAV_MODE_FLAG_SAFETY_ARMED
};

struct AttitudeSample {
  double autopilot_time_s = 0.0;
  Eigen::Quaterniond enu_from_flu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_flu_radps = Eigen::Vector3d::Zero();
  // Heading of the body's x axis in NED (clockwise from north) [rad]: what SET_ATTITUDE_TARGET
  // must keep, in the autopilot's own convention.
  double heading_ned_rad = 0.0;
};

struct ImuSample {
  double autopilot_time_s = 0.0;
  Eigen::Vector3d accel_flu_mps2 = Eigen::Vector3d::Zero();  // specific force, +g up at rest
  Eigen::Vector3d gyro_flu_radps = Eigen::Vector3d::Zero();
  bool from_highres = false;  // HIGHRES_IMU (SI floats) rather than SCALED_IMU (mg, mrad/s)
};

struct RangeSample {
  double autopilot_time_s = 0.0;
  double range_m = 0.0;
  double min_m = 0.0;
  double max_m = 0.0;
  double variance_m2 = -1.0;  // -1: the autopilot sent none
  uint8_t sensor_id = 0;
  uint8_t orientation = 0;  // MAV_SENSOR_ORIENTATION; 25 (PITCH_270) faces down
};

struct BatterySample {
  double voltage_v = 0.0;
  double current_a = -1.0;       // -1: unknown
  double remaining = -1.0;       // 0..1, -1: unknown
  bool from_sys_status = false;  // SYS_STATUS rather than BATTERY_STATUS
};

struct Timesync {
  int64_t tc1 = 0;  // ns; 0 marks a request
  int64_t ts1 = 0;  // ns
};

struct CommandAck {
  uint16_t command = 0;
  uint8_t result = 0;  // MAV_RESULT
};

}  // namespace mavlink
}  // namespace pole_quad
