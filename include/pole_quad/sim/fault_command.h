// The fault commands the software-in-the-loop simulator takes on ~inject_fault, one per
// message: "<name> <non-negative number>". Parsing is separate from applying so that the
// grammar and its refusals are tested without a ROS master.
#pragma once

#include <cstdint>
#include <string>

namespace pole_quad {
namespace sim {

enum class FaultKind : std::uint8_t {
  kBlankCamera,    // blank_camera S: black frames for S seconds
  kOcclude,        // occlude S: the pole hidden for S seconds
  kDropFrames,     // drop_frames F: drop this fraction of frames, F in [0, 1] (0 = off)
  kDelayFrames,    // delay_frames MAX_S: random transfer delay up to MAX_S in [0, 1] s (0 = off)
  kCorruptSerial,  // corrupt_serial F: corrupt this fraction of bytes sent, F in [0, 1]
  kDisconnect,     // disconnect S: close the serial link for S seconds
  kImuAbsurd,      // imu_absurd N: the next N samples absurd
  kImuSpike,       // imu_spike N: the next N samples with a spike
  kFreezeCamera,   // freeze_camera S: the last picture again, freshly stamped, for S seconds
  kFreezeImu,      // freeze_imu S: the FlightCtrl repeats its last sample for S seconds
  kDistractor,     // distractor_edge S: a dark band beside the pole's near edge, S seconds
  kRcTakeover,     // rc_takeover S: the pilot's switch off (he flies) for S seconds
  kGarbage,        // garbage N: N random bytes on the link
  kBadCrc,         // bad_crc N: the next N frames with a wrong checksum
  kTruncated,      // truncated N: the next N frames cut short
  kHang,           // hang S: the FlightCtrl stops sending for S seconds
  // drift_blackout S: shoved towards the pole until closing at kDriftBlackoutSpeedMps, then
  // black frames for S seconds (SilWorld::driftBlackout)
  kDriftBlackout,
  // fc_attitude_bias ROLL_DEG PITCH_DEG: a constant error added to the FlightCtrl's reported
  // roll and pitch from now on, signed, each within +-10 deg (0 0 = off)
  kFcAttitudeBias,
  // rc_mode_switch S: the pilot flips his mode switch out of OFFBOARD (to POSCTL) and holds it
  // there S seconds (the MAVLink autopilot; on the MikroKopter the same as rc_takeover)
  kRcModeSwitch,
};
const char* faultKindName(FaultKind k);

struct FaultCommand {
  FaultKind kind = FaultKind::kBlankCamera;
  double value = 0.0;      // seconds or fraction, as the kind says
  std::int64_t count = 0;  // the value truncated, for the kinds that take N
  double value2 = 0.0;     // the second number (fc_attitude_bias: value roll, value2 pitch)
};

// A parsed command, or the reason it was refused (a message naming the text and the grammar).
struct FaultParse {
  bool ok = false;
  FaultCommand command;
  std::string error;
};

// Text after the number is ignored. Counts above kMaxFaultCount are refused as out of range
// (no fault needs more, and the simulator applies them as int).
FaultParse parseFaultCommand(const std::string& text);
constexpr double kMaxFaultCount = 1e9;
constexpr double kDriftBlackoutSpeedMps = 0.1;

}  // namespace sim
}  // namespace pole_quad
