// The onboard computer's side of the MikroKopter link as a clock-free state machine: what to
// send when (paced for the FlightCtrl's single receive buffer, debug subscription renewed,
// version/labels queried), external control only after an explicit enable, and the 50 ms
// watchdog that hands the vehicle back to the RC pilot (Config = 0) when commands stop.
// Every hand-back (the controller's release, an invalid command, the watchdog, the port lost,
// a low battery) is latched: commands are refused until the operator enables again, because a
// stock FlightCtrl takes ANY ExternControl frame as a fresh grant of control.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"

namespace pole_quad {
namespace mikrokopter {

enum class PortState { kClosed, kWaitingForData, kStreaming, kStale };
enum class ControlState {
  kDisabled,     // external control not enabled: no command is ever sent
  kEnabledIdle,  // enabled, waiting for a valid command
  kActive,       // fresh valid commands are being forwarded
  kHandedBack,   // Config = 0 sent; latched: commands refused until enabled again
};
// Why the last hand-back happened (kNone: none since the last enable).
enum class HandBackReason {
  kNone,
  kReleased,  // the controller sent valid = false (or a non-finite command)
  kWatchdog,  // no fresh command for watchdog_timeout_s
  kPortLost,  // the serial port closed while commands were forwarded
  kBattery,   // the battery failsafe (BatteryMonitor)
};
const char* portStateName(PortState s);
const char* controlStateName(ControlState s);
const char* handBackReasonName(HandBackReason r);
constexpr int kHandBackReasonCount = 5;

struct LinkCounters {
  uint64_t frames_sent = 0;
  uint64_t commands_sent = 0;      // ExternControl with Config = 1
  uint64_t releases_sent = 0;      // ExternControl with Config = 0
  uint64_t commands_replaced = 0;  // a newer command arrived before the older was sent
  uint64_t commands_ignored = 0;   // arrived while external control was disabled
  uint64_t debug_requests_sent = 0;
  uint64_t version_requests_sent = 0;
  uint64_t label_requests_sent = 0;
  uint64_t watchdog_trips = 0;
  uint64_t hand_backs = 0;                            // latched hand-backs, all reasons
  uint64_t hand_backs_by[kHandBackReasonCount] = {};  // indexed by HandBackReason
  uint64_t commands_refused_latched = 0;              // arrived while handed back (latched)
  uint64_t enables = 0;                               // accepted enables
  uint64_t confirms_received = 0;                     // 'B' frames
  uint64_t connections = 0;                           // port openings
};

class LinkState {
 public:
  explicit LinkState(const LinkParams& params = LinkParams());

  // New timing parameters (applied from the next poll).
  void setParams(const LinkParams& params) { params_ = params; }
  const LinkParams& params() const { return params_; }

  void onPortOpened(double t_s);
  void onPortClosed(double t_s);
  // Every valid frame from the FlightCtrl (keeps the link alive; stores V, A, counts B).
  void onFrameReceived(const Frame& frame, double t_s);

  // true: the operator's enable, the only way out of kDisabled and kHandedBack (pre-flight
  // checks are the caller's: preflightCheck in bridge_safety.h). false: always accepted.
  void setExternalControlEnabled(bool enabled, double t_s);
  // A command already converted to ExternControl (externControlFromCommand). A valid one is
  // forwarded and re-arms the watchdog; an invalid one while active hands back (latched).
  void onCommand(const ExternControl& command, double t_s);
  // Hands back now (latched) when enabled or active; no effect when disabled or already
  // handed back. Returns whether it handed back.
  bool handBack(HandBackReason reason, double t_s);

  // Runs the watchdog and returns the next frame to write now, or an empty string when nothing
  // is due or the previous frame is still on the wire. Call it often (every 1-2 ms).
  std::string poll(double t_s);

  PortState portState(double t_s) const;
  ControlState controlState() const { return control_; }
  // Enabled and not handed back: a valid command would be forwarded.
  bool externalControlEnabled() const {
    return control_ == ControlState::kEnabledIdle || control_ == ControlState::kActive;
  }
  HandBackReason lastHandBackReason() const { return last_reason_; }
  // From the last command frame sent to the first Config = 0 frame of the hand-back that
  // followed it, both at poll() time [s]; -1 before the first such hand-back.
  double lastHandBackGapS() const { return last_hand_back_gap_s_; }
  const LinkCounters& counters() const { return counters_; }
  // Time of the last watchdog trip [s], NaN-free: -1 when it never fired.
  double lastWatchdogTripS() const { return last_trip_t_; }
  double lastFrameReceivedS() const { return last_rx_t_; }
  const std::optional<VersionInfo>& version() const { return version_; }
  const std::map<int, std::string>& labels() const { return labels_; }

 private:
  void startRelease(double t_s);
  void latch(HandBackReason reason, double t_s);
  std::string encode(char command, const std::vector<uint8_t>& payload) const;

  LinkParams params_;
  bool open_ = false;
  ControlState control_ = ControlState::kDisabled;
  std::optional<ExternControl> pending_command_;
  double last_command_t_ = 0.0;
  int release_remaining_ = 0;
  double next_release_t_ = 0.0;
  double wire_free_t_ = 0.0;
  double next_debug_request_t_ = 0.0;
  bool version_pending_ = false;
  int next_label_ = 32;
  double opened_t_ = 0.0;
  double last_rx_t_ = -1.0;
  double last_trip_t_ = -1.0;
  HandBackReason last_reason_ = HandBackReason::kNone;
  double last_command_sent_t_ = -1.0;
  bool command_sent_since_latch_ = false;
  bool gap_pending_ = false;  // the next release frame ends a command stream
  double last_hand_back_gap_s_ = -1.0;
  std::optional<VersionInfo> version_;
  std::map<int, std::string> labels_;
  LinkCounters counters_;
};

}  // namespace mikrokopter
}  // namespace pole_quad
