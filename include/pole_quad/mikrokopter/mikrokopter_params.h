// Parameters of the MikroKopter serial link: the Analog index map of the FlightCtrl's debug
// frame with its scale factors, the command scaling (rad -> ExternControl units) and the link
// timing (pacing, debug renewal, the 50 ms command watchdog). Plain structs, no ROS.
#pragma once

#include <cstdint>

namespace pole_quad {
namespace mikrokopter {

// One value of the debug frame's Analog[32] array: its index (-1 = not available in this
// firmware) and the factor from raw counts to SI units.
struct AnalogChannel {
  int index = -1;
  double scale = 1.0;
  bool available() const { return index >= 0 && index < 32; }
};

// Where the FlightCtrl puts each value in Analog[]. The index of each value differs between
// firmware versions, so this is configuration (config/mikrokopter.yaml); the defaults are those
// of FlightCtrl 0.8x. The accelerometer and gyro scales depend on the sensor board and firmware:
// calibrate them on the vehicle (level and still: acc_z reads 1 g; the documented defaults make
// the simulated FlightCtrl and the bridge agree).
struct AnalogMap {
  static constexpr double kDeciDegToRad = 0.1 * 3.14159265358979323846 / 180.0;
  static constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  // Attitude angles [0.1 deg per count] -> [rad]. Nick is pitch, roll is roll.
  AnalogChannel angle_nick{0, kDeciDegToRad};
  AnalogChannel angle_roll{1, kDeciDegToRad};
  // Body-axis accelerations [m/s^2 per count]; default 9.80665 / 64 (64 counts per g).
  AnalogChannel acc_nick{2, 9.80665 / 64.0};
  AnalogChannel acc_roll{3, 9.80665 / 64.0};
  // Yaw gyro [rad/s per count]; default 1 count = 0.1 deg/s.
  AnalogChannel gyro_yaw{4, kDeciDegToRad};
  // Altitude channel [m per count]; default 1 count = 1 cm (the sonar, when wired through the
  // FlightCtrl; on a stock FC 0.8x it is the barometric height and should be disabled, -1).
  AnalogChannel altitude{5, 0.01};
  // Vertical acceleration [m/s^2 per count], body z (down); default 64 counts per g.
  AnalogChannel acc_z{6, 9.80665 / 64.0};
  // Throttle the FC applies [gas units 0..255 per count].
  AnalogChannel gas{7, 1.0};
  // Compass heading [deg per count] -> [rad].
  AnalogChannel compass{8, kDegToRad};
  // Battery voltage [0.1 V per count] -> [V].
  AnalogChannel voltage{9, 0.1};
  // Nick and roll gyros [rad/s per count]: not in the FC 0.8x default map; when absent the
  // bridge differentiates successive angles instead.
  AnalogChannel gyro_nick{-1, kDeciDegToRad};
  AnalogChannel gyro_roll{-1, kDeciDegToRad};
  // The pilot's external-control switch (> 0.5 after scaling: on). A stock FC 0.8x does not
  // put it in the debug frame (-1); where a firmware does, the bridge's enable requires it on.
  AnalogChannel rc_switch{-1, 1.0};
};

// Attitude/thrust command (pole_quad/AttitudeThrustCommand) -> ExternControl. The FlightCtrl
// multiplies Nick/Roll by its STICK_GAIN (4 in FC 0.7x/0.8x) and feeds them to the attitude loop
// as stick input, the input of eq. 23. The default 57.14 units/rad inverts eq. 23's static gain
// (0.004375 rad per stick unit, times the stick gain 4). Signs: +1 keeps the paper's
// convention (pitch up / roll right positive); check on the vehicle.
struct CommandScaling {
  double nick_units_per_rad = 57.14;  // [ExternControl units / rad], applied to pitch
  double roll_units_per_rad = 57.14;  // [ExternControl units / rad]
  double yaw_units_per_radps = 40.0;  // [ExternControl units / (rad/s)]
  double nick_sign = 1.0;             // [-] +1 or -1
  double roll_sign = 1.0;             // [-] +1 or -1
  double yaw_sign = 1.0;              // [-] +1 or -1
  double gas_min = 0.0;               // [gas units] sent for thrust 0
  double gas_max = 255.0;             // [gas units] sent for thrust 1
  double max_angle_units = 127.0;     // [ExternControl units] clamp of |Nick|, |Roll|, |Yaw|
};

// Timing and addressing of the link.
struct LinkParams {
  int baud = 57600;        // [bit/s], 8N1: 10 bits on the wire per byte
  uint8_t fc_address = 1;  // [-] 1 FlightCtrl, 2 NaviCtrl, 3 MK3MAG
  // The FlightCtrl has one small receive buffer and drops a frame that arrives while the
  // previous one is still being parsed: after each frame's wire time, keep this idle gap.
  double min_frame_gap_s = 0.002;    // [s]
  double debug_interval_s = 0.01;    // [s] requested D interval (sent in 10 ms units)
  double debug_renew_s = 2.0;        // [s] resend 'd' this often (the FC drops it after 4 s)
  double watchdog_timeout_s = 0.05;  // [s] no fresh command for this long -> Config = 0
  double release_repeat_s = 0.1;     // [s] spacing of repeated Config = 0 frames
  int release_repeats = 3;           // [-] Config = 0 frames sent per hand-back
  double stale_timeout_s = 0.5;      // [s] no valid frame for this long -> link stale
  bool query_version = true;         // [-] send 'v' after each (re)connection
  bool query_labels = false;         // [-] query the 32 analog labels after connecting
};

// What the bridge does to each FlightCtrl sample before publishing it (sample_conditioner.h).
struct SampleConditionerParams {
  double sonar_rate_hz = 20.0;  // sonar republished at most this often; 0 = every D frame [Hz]
  double max_plausible_angle_rad =
      1.4;  // |nick|, |roll| beyond this: the sample is refused (80 deg) [rad]
  double max_plausible_acc_mps2 =
      39.24;  // any axis beyond this: the sample is refused (4 g) [m/s^2]
};

// What the bridge checks before it takes control and while it has it (bridge_safety.h).
// Voltages for a 3-cell LiPo: 12.6 V charged, 11.1 V nominal (3.7 V/cell).
struct BridgeSafetyParams {
  double preflight_min_battery_v = 11.1;  // [V] enable refused below (3.7 V/cell); 0: no check
  double battery_warn_v = 10.5;           // [V] warning below (3.5 V/cell under load)
  double battery_hand_back_v = 10.2;      // [V] latched hand-back below (3.4 V/cell)
  // A level counts only when the voltage stays beyond it this long: one sagging or noisy
  // sample (the FC reads 0.1 V steps) does not hand back.
  double battery_hold_s = 1.0;  // [s]
  // Where the FlightCtrl reports the pilot's external-control switch (analog/rc_switch):
  // enable refused while it is off.
  bool require_rc_switch = true;  // [-]
};

struct MikroKopterParams {
  AnalogMap analog;
  CommandScaling command;
  LinkParams link;
};

}  // namespace mikrokopter
}  // namespace pole_quad
