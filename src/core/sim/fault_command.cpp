#include "pole_quad/sim/fault_command.h"

#include <cmath>
#include <sstream>

namespace pole_quad {
namespace sim {

namespace {

struct Entry {
  const char* name;
  FaultKind kind;
  bool at_most_one;  // a fraction or a delay in [0, 1]
  bool count;        // takes N
};

const Entry kEntries[] = {
    {"blank_camera", FaultKind::kBlankCamera, false, false},
    {"occlude", FaultKind::kOcclude, false, false},
    {"drop_frames", FaultKind::kDropFrames, true, false},
    {"delay_frames", FaultKind::kDelayFrames, true, false},
    {"corrupt_serial", FaultKind::kCorruptSerial, true, false},
    {"disconnect", FaultKind::kDisconnect, false, false},
    {"imu_absurd", FaultKind::kImuAbsurd, false, true},
    {"imu_spike", FaultKind::kImuSpike, false, true},
    {"freeze_camera", FaultKind::kFreezeCamera, false, false},
    {"freeze_imu", FaultKind::kFreezeImu, false, false},
    {"distractor_edge", FaultKind::kDistractor, false, false},
    {"rc_takeover", FaultKind::kRcTakeover, false, false},
    {"rc_mode_switch", FaultKind::kRcModeSwitch, false, false},
    {"garbage", FaultKind::kGarbage, false, true},
    {"bad_crc", FaultKind::kBadCrc, false, true},
    {"truncated", FaultKind::kTruncated, false, true},
    {"hang", FaultKind::kHang, false, false},
    {"drift_blackout", FaultKind::kDriftBlackout, false, false},
    {"fc_attitude_bias", FaultKind::kFcAttitudeBias, false, false},  // parsed apart: two numbers
};

}  // namespace

const char* faultKindName(FaultKind k) {
  for (const Entry& e : kEntries) {
    if (e.kind == k) return e.name;
  }
  return "unknown";
}

FaultParse parseFaultCommand(const std::string& text) {
  FaultParse p;
  std::istringstream in(text);
  std::string what;
  double value = 0.0;
  {
    // The one fault with two signed numbers: a constant FlightCtrl attitude error [deg].
    std::istringstream two(text);
    double roll = 0.0, pitch = 0.0;
    if ((two >> what) && what == "fc_attitude_bias") {
      if (!(two >> roll >> pitch) || !(std::abs(roll) <= 10.0) || !(std::abs(pitch) <= 10.0)) {
        p.error = "fault '" + text + "' refused: want 'fc_attitude_bias <roll_deg> <pitch_deg>'" +
                  ", each within +-10";
        return p;
      }
      p.ok = true;
      p.command.kind = FaultKind::kFcAttitudeBias;
      p.command.value = roll;
      p.command.value2 = pitch;
      return p;
    }
  }
  if (!(in >> what >> value) || !std::isfinite(value) || value < 0.0) {
    p.error = "fault '" + text + "' refused: want '<name> <non-negative number>'";
    return p;
  }
  for (const Entry& e : kEntries) {
    if (what != e.name) continue;
    // A count beyond any use would also overflow the integer it is applied as.
    if ((e.at_most_one && value > 1.0) || (e.count && value > kMaxFaultCount)) break;
    p.ok = true;
    p.command.kind = e.kind;
    p.command.value = value;
    p.command.count = e.count ? static_cast<std::int64_t>(value) : 0;
    return p;
  }
  p.error = "unknown or out-of-range fault '" + text + "' refused";
  return p;
}

}  // namespace sim
}  // namespace pole_quad
