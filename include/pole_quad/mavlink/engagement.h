// When the bridge may fly an autopilot, as a clock-free state machine per autopilot: PX4's
// OFFBOARD mode is asked for only after the set-point stream has run px4_stream_before_mode_s
// (PX4 refuses it otherwise, and fails safe after COM_OF_LOSS_T without one); ArduPilot's
// GUIDED_NOGPS is asked for as soon as a set-point is flowing (it keeps its own GUID_TIMEOUT).
// The enable (the operator's, after preflightCheck) is the only way in; every way out is a
// latched hand-back: the controller's release, a stale set-point stream, the pilot switching
// modes on the RC, a disarm, the link lost, the mode refused. While latched no set-point is
// sent, so a later command cannot re-engage a vehicle the pilot has taken back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "pole_quad/mavlink/mavlink_params.h"
#include "pole_quad/mavlink/messages.h"

namespace pole_quad {
namespace mavlink {

enum class EngageState {
  kDisabled,       // not enabled: set-points are not sent
  kStreaming,      // enabled, set-points flowing, the mode not asked for yet
  kModeRequested,  // DO_SET_MODE sent (repeated), waiting for the HEARTBEAT to show the mode
  kEngaged,        // the autopilot is in OFFBOARD / GUIDED_NOGPS and follows the set-points
  kHandedBack,     // latched: nothing sent until the operator enables again
};
enum class HandBackReason {
  kNone,
  kOperator,     // the enable service with false (not latched: back to kDisabled)
  kReleased,     // the controller sent valid = false
  kStaleStream,  // no set-point for command_timeout_s after the mode was asked for
  kPilotMode,    // the HEARTBEAT shows another mode: the pilot switched on the RC
  kDisarmed,
  kLinkLost,     // no HEARTBEAT for link_timeout_s
  kModeRefused,  // COMMAND_ACK refused DO_SET_MODE, or mode_timeout_s passed
  kBattery,
  kCount
};
constexpr int kHandBackReasonCount = static_cast<int>(HandBackReason::kCount);
const char* engageStateName(EngageState s);
const char* handBackReasonName(HandBackReason r);

// The custom mode that means "following our set-points", as the HEARTBEAT reports it and as
// DO_SET_MODE asks for it: PX4 main mode 6 (OFFBOARD, in bits 16-23 of custom_mode);
// ArduCopter mode 20 (GUIDED_NOGPS).
bool inControlMode(Autopilot a, uint32_t custom_mode);
uint32_t controlModeRequest(Autopilot a);
// PX4's HEARTBEAT carries the main mode in bits 16-23 and the sub mode in 24-31.
uint32_t px4MainMode(uint32_t custom_mode);

struct ModeRequest {
  uint32_t mode = 0;       // DO_SET_MODE param2
  bool hand_back = false;  // false: into our mode; true: out of it (hand_back_mode)
};

struct EngagementCounters {
  uint64_t enables = 0;
  uint64_t setpoints_sent = 0;
  uint64_t commands_ignored = 0;          // while disabled
  uint64_t commands_refused_latched = 0;  // while handed back
  uint64_t stream_restarts = 0;           // the stream broke before the mode was asked for
  uint64_t mode_requests = 0;
  uint64_t hand_back_requests = 0;
  uint64_t engagements = 0;
  uint64_t hand_backs = 0;
  uint64_t hand_backs_by[kHandBackReasonCount] = {};
};

class Engagement {
 public:
  explicit Engagement(const EngagementParams& p = EngagementParams()) : params_(p) {}
  const EngagementParams& params() const { return params_; }

  // The operator's enable (after preflightCheck): from any state to kStreaming.
  void enable(double t_s);
  // The operator's disable: to kDisabled; asks for hand_back_mode if ours was asked for.
  void disable(double t_s);
  // A command from the controller. Returns true when its set-point is to be sent now.
  bool onCommand(bool valid, double t_s);
  void onHeartbeat(const Heartbeat& hb, double t_s);
  // A COMMAND_ACK for DO_SET_MODE (result MAV_RESULT: 0 accepted, 5 in progress).
  void onModeAck(uint8_t result, double t_s);
  // Hands back (latched) from kStreaming, kModeRequested or kEngaged; false otherwise.
  bool handBack(HandBackReason reason, double t_s);
  // Runs the timeouts; returns the DO_SET_MODE to send now, if any.
  std::optional<ModeRequest> poll(double t_s);

  EngageState state() const { return state_; }
  bool enabled() const {
    return state_ == EngageState::kStreaming || state_ == EngageState::kModeRequested ||
           state_ == EngageState::kEngaged;
  }
  HandBackReason lastReason() const { return last_reason_; }
  // Since when the current set-point stream has run without a gap; -1 without one.
  double streamStartS() const { return stream_start_t_; }
  const std::optional<Heartbeat>& lastHeartbeat() const { return heartbeat_; }
  double lastHeartbeatS() const { return heartbeat_t_; }
  const EngagementCounters& counters() const { return counters_; }

 private:
  bool streamFresh(double t_s) const {
    return last_command_t_ >= 0.0 && t_s - last_command_t_ <= params_.command_timeout_s;
  }
  void latch(HandBackReason reason, double t_s);

  EngagementParams params_;
  EngageState state_ = EngageState::kDisabled;
  HandBackReason last_reason_ = HandBackReason::kNone;
  double last_command_t_ = -1.0;
  double stream_start_t_ = -1.0;
  double mode_requested_t_ = -1.0;
  double next_mode_request_t_ = -1.0;
  // Hand-back mode requests are repeated while the autopilot stays in our mode.
  bool hand_back_pending_ = false;
  double hand_back_since_t_ = -1.0;
  double next_hand_back_t_ = -1.0;
  std::optional<Heartbeat> heartbeat_;
  double heartbeat_t_ = -1.0;
  EngagementCounters counters_;
};

// What the bridge knows when the operator asks to enable.
struct PreflightInputs {
  double t_s = 0.0;
  double heartbeat_t_s = -1.0;  // -1: none yet
  bool has_heartbeat = false;
  Heartbeat heartbeat;
  double attitude_t_s = -1.0;  // reception times of the newest samples (-1: none)
  double imu_t_s = -1.0;
  bool timesync_ok = false;
  bool has_battery = false;
  double battery_v = 0.0;
};
struct PreflightResult {
  bool ok = false;
  std::string failed_check;  // link, autopilot, armed, attitude, imu, timesync, battery
  std::string message;
};
// The checks in order (the first failure is reported): a fresh HEARTBEAT, from the autopilot
// configured (PX4 / ArduPilot), armed where required, fresh attitude and IMU, TIMESYNC
// converged where required, the battery at or above min_battery_v where set.
PreflightResult preflightCheck(const PreflightInputs& in, const PreflightParams& p,
                               const EngagementParams& e);

}  // namespace mavlink
}  // namespace pole_quad
