// Parameters of the simulated PX4 autopilot of the MAVLink software-in-the-loop flight
// (simulated_mavlink_autopilot.h): who it is on the link, PX4's offboard rules and the streams
// it sends before the bridge asks for others.
#pragma once

#include <cstdint>

namespace pole_quad {
namespace sim {

struct SimulatedMavlinkAutopilotParams {
  std::uint8_t system_id = 1;      // PX4 MAV_SYS_ID
  std::uint8_t component_id = 1;   // MAV_COMP_ID_AUTOPILOT1
  double heartbeat_rate_hz = 1.0;  // [Hz]
  // PX4's COM_OF_LOSS_T: OFFBOARD without a set-point for this long falls back to the pilot's
  // mode (COM_OBL_RC_ACT's default, Position) [s].
  double offboard_loss_timeout_s = 1.0;
  // PX4 switches to OFFBOARD only after the set-point stream has run this long [s] ...
  double offboard_stream_min_s = 1.0;
  // ... without a gap longer than this (PX4 wants the stream at more than 2 Hz) [s].
  double offboard_stream_max_gap_s = 0.5;
  // The autopilot's clock (time_boot_ms, TIMESYNC) reads the world's time plus this: it booted
  // this long before the simulation started, so its stamps are not the onboard computer's [s].
  double boot_offset_s = 37.0;
  // Streams before any SET_MESSAGE_INTERVAL [Hz]; 0 = off until asked (PX4's onboard link
  // starts its own set, which the bridge then re-rates).
  double attitude_rate_hz = 50.0;   // ATTITUDE_QUATERNION
  double imu_rate_hz = 50.0;        // HIGHRES_IMU
  double range_rate_hz = 20.0;      // DISTANCE_SENSOR, at most one per new sonar reading
  double battery_rate_hz = 1.0;     // BATTERY_STATUS
  double sys_status_rate_hz = 1.0;  // SYS_STATUS
  // SET_MESSAGE_INTERVAL faster than this is refused (MAV_RESULT_DENIED) [Hz].
  double max_stream_rate_hz = 500.0;
  // DISTANCE_SENSOR's min and max fields [m] (the sonar model reaches 2 m).
  double range_min_m = 0.05;
  double range_max_m = 2.0;
  int battery_cells = 3;  // BATTERY_STATUS reports the pack as this many equal cells
};

}  // namespace sim
}  // namespace pole_quad
