// Parameters of the MAVLink bridge (units in each comment; ranges in mavlink_param_table.cpp):
// who we are on the link, which autopilot and how it is engaged, the stream rates requested,
// the TIMESYNC filter and the pre-flight checks. Defaults suit PX4 on a serial TELEM2 port or
// UDP at 100 Hz control.
#pragma once

#include <string>

#include "pole_quad/mavlink/messages.h"

namespace pole_quad {
namespace mavlink {

struct MavlinkLinkParams {
  int system_id = 1;               // ours: the vehicle's id, as a companion computer uses
  int component_id = 191;          // MAV_COMP_ID_ONBOARD_COMPUTER
  int target_system = 1;           // the autopilot's
  int target_component = 1;        // MAV_COMP_ID_AUTOPILOT1
  double heartbeat_rate_hz = 1.0;  // our HEARTBEAT (MAVLink's rule: at least 1 Hz)
  // Requested streams (MAV_CMD_SET_MESSAGE_INTERVAL) [Hz]; 0 leaves a stream as it is.
  double attitude_rate_hz = 100.0;  // ATTITUDE_QUATERNION
  double imu_rate_hz = 100.0;       // HIGHRES_IMU
  double range_rate_hz = 20.0;      // DISTANCE_SENSOR
  double battery_rate_hz = 2.0;     // BATTERY_STATUS and SYS_STATUS
  // A requested stream not seen for this long is requested again [s].
  double stream_request_retry_s = 2.0;
  double timesync_rate_hz = 10.0;  // our TIMESYNC requests
};

struct TimeSyncParams {
  // Replies slower than this round trip are ignored: their offset is uncertain by up to half
  // of it [s].
  double max_rtt_s = 0.05;
  // Exponential filter gain of the offset; the first sample is taken as it is.
  double offset_gain = 0.1;
  // A sample this far from the estimate restarts it (the autopilot rebooted) [s] ...
  double reset_jump_s = 0.5;
  // ... once this many in a row disagree (one outlier does not).
  int reset_after = 3;
  // Samples before the mapping is trusted (stamps before it use reception time and are counted).
  int min_samples = 5;
  // A mapped stamp older than this at reception is refused (reception time used) [s].
  double max_sample_age_s = 0.5;
};

struct EngagementParams {
  Autopilot autopilot = Autopilot::kPx4;
  // PX4 refuses OFFBOARD without a set-point stream and demands one for a while first; its rule
  // is 1 s, so less is refused by validate(). The default adds 0.1 s because PX4 counts from
  // the first set-point it received: link jitter made the 1 s read 0.999 s at the far end [s].
  double px4_stream_before_mode_s = 1.1;
  // A set-point older than this ends the stream: the 1 s count restarts, and an engaged
  // vehicle is handed back (latched) [s]. PX4's own COM_OF_LOSS_T (default 1 s) and
  // ArduPilot's GUID_TIMEOUT (default 3 s) act only if this bridge dies.
  double command_timeout_s = 0.1;
  // No HEARTBEAT from the autopilot for this long while enabled: hand back, link lost [s].
  double link_timeout_s = 1.5;
  // The mode request is repeated this often until the HEARTBEAT shows it [s] ...
  double mode_retry_s = 0.5;
  // ... and given up (latched, reason mode_refused) after this long [s].
  double mode_timeout_s = 3.0;
  // Mode asked for on a hand-back while the autopilot is still in ours; -1 asks for none (the
  // autopilot's own set-point-loss failsafe then acts). PX4: custom main mode (2 ALTCTL,
  // 3 POSCTL, 7 STABILIZED); ArduPilot: the mode number (2 ALT_HOLD, 0 STABILIZE, 5 LOITER).
  int hand_back_mode = 2;
};

// Clamps of what is sent: the controller's own limits are tighter; these catch a wrong
// configuration before it reaches the autopilot.
struct CommandLimits {
  double max_tilt_rad = 0.5;  // |roll|, |pitch|
  double max_yaw_rate_radps = 1.0;
  double thrust_min = 0.0;  // normalised 0..1 (PX4: collective thrust; ArduPilot: throttle)
  double thrust_max = 1.0;
};

struct PreflightParams {
  bool require_armed = true;
  // The newest attitude, IMU and heartbeat must be younger than this [s].
  double max_sample_age_s = 0.2;
  bool require_timesync = true;
  // Below this the enable is refused; < 0 disables the check [V].
  double min_battery_v = -1.0;
};

}  // namespace mavlink
}  // namespace pole_quad
