#include "pole_quad/mikrokopter/link_state.h"

#include "pole_quad/mikrokopter/command_conversion.h"
#include "pole_quad/util/enum_name.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pole_quad {
namespace mikrokopter {

const char* portStateName(PortState s) {
  static constexpr std::array kNames = {"port closed", "waiting for data", "streaming", "stale"};
  static_assert(kNames.size() == util::enumCount(PortState::kStale), "a name per enumerator");
  return util::enumName(s, kNames);
}

const char* controlStateName(ControlState s) {
  static constexpr std::array kNames = {"disabled (RC pilot)", "enabled, no command", "active",
                                        "handed back to RC pilot (latched until enabled)"};
  static_assert(kNames.size() == util::enumCount(ControlState::kHandedBack),
                "a name per enumerator");
  return util::enumName(s, kNames);
}

const char* handBackReasonName(HandBackReason r) {
  static constexpr std::array kNames = {"none", "released", "watchdog", "port_lost", "battery"};
  static_assert(kNames.size() == util::enumCount(HandBackReason::kBattery),
                "a name per enumerator");
  static_assert(kNames.size() == kHandBackReasonCount, "the counters' size");
  return util::enumName(r, kNames);
}

LinkState::LinkState(const LinkParams& params) : params_(params) {}

std::string LinkState::encode(char command, const std::vector<uint8_t>& payload) const {
  return encodeFrame(params_.fc_address, command, payload);
}

void LinkState::onPortOpened(double t) {
  open_ = true;
  opened_t_ = t;
  last_rx_t_ = -1.0;
  wire_free_t_ = t;
  next_debug_request_t_ = t;
  version_pending_ = params_.query_version;
  next_label_ = params_.query_labels ? 0 : 32;
  pending_command_.reset();
  ++counters_.connections;
  // Whatever the FlightCtrl last heard from us is stale now: start from a hand-back (a port
  // lost while active has already latched; enabled but idle stays enabled).
  if (control_ != ControlState::kDisabled) startRelease(t);
}

void LinkState::onPortClosed(double t) {
  open_ = false;
  pending_command_.reset();
  // Without a port nothing can be sent; the FlightCtrl's own 5 s timeout returns it to RC and
  // the Config = 0 frames go out on reconnection. Latched: the stream was broken mid-flight.
  if (control_ == ControlState::kActive) latch(HandBackReason::kPortLost, t);
  release_remaining_ = 0;
}

void LinkState::onFrameReceived(const Frame& f, double t) {
  last_rx_t_ = t;
  if (f.command == cmd::kVersion) {
    VersionInfo v;
    if (VersionInfo::unpack(f.payload, v)) {
      version_ = v;
      version_pending_ = false;
    }
  } else if (f.command == cmd::kLabel) {
    AnalogLabel l;
    if (AnalogLabel::unpack(f.payload, l)) labels_[l.index] = l.label;
  } else if (f.command == cmd::kExternControlConfirm) {
    ++counters_.confirms_received;
  }
}

void LinkState::startRelease(double t) {
  release_remaining_ = std::max(1, params_.release_repeats);
  next_release_t_ = t;
}

void LinkState::latch(HandBackReason reason, double t) {
  control_ = ControlState::kHandedBack;
  pending_command_.reset();
  last_reason_ = reason;
  ++counters_.hand_backs;
  ++counters_.hand_backs_by[static_cast<int>(reason)];
  gap_pending_ = command_sent_since_latch_;
  command_sent_since_latch_ = false;
  startRelease(t);
}

bool LinkState::handBack(HandBackReason reason, double t) {
  if (!externalControlEnabled()) return false;
  latch(reason, t);
  return true;
}

void LinkState::setExternalControlEnabled(bool enabled, double t) {
  if (enabled) {
    if (control_ == ControlState::kDisabled || control_ == ControlState::kHandedBack) {
      control_ = ControlState::kEnabledIdle;
      ++counters_.enables;
    }
    return;
  }
  if (control_ != ControlState::kDisabled) {
    pending_command_.reset();
    gap_pending_ = command_sent_since_latch_;
    command_sent_since_latch_ = false;
    startRelease(t);
  }
  control_ = ControlState::kDisabled;
}

void LinkState::onCommand(const ExternControl& c, double t) {
  if (control_ == ControlState::kDisabled) {
    ++counters_.commands_ignored;
    return;
  }
  if (control_ == ControlState::kHandedBack) {
    // The stock FlightCtrl would take this frame as a new grant: only an enable lifts it.
    ++counters_.commands_refused_latched;
    return;
  }
  if (!c.valid()) {
    pending_command_.reset();
    // Enabled but not yet commanding: nothing to hand back, the enable stands.
    if (control_ == ControlState::kActive) latch(HandBackReason::kReleased, t);
    return;
  }
  if (pending_command_) ++counters_.commands_replaced;
  pending_command_ = c;
  last_command_t_ = t;
  control_ = ControlState::kActive;
  release_remaining_ = 0;
}

std::string LinkState::poll(double t) {
  if (control_ == ControlState::kActive && t - last_command_t_ > params_.watchdog_timeout_s) {
    ++counters_.watchdog_trips;
    last_trip_t_ = t;
    latch(HandBackReason::kWatchdog, t);
  }
  if (!open_ || t < wire_free_t_) return std::string();

  std::string f;
  if (release_remaining_ > 0 && t >= next_release_t_) {
    f = encode(cmd::kExternControl, releaseFrame().pack());
    --release_remaining_;
    next_release_t_ = t + params_.release_repeat_s;
    ++counters_.releases_sent;
    if (gap_pending_) {
      last_hand_back_gap_s_ = t - last_command_sent_t_;
      gap_pending_ = false;
    }
  } else if (pending_command_) {
    f = encode(cmd::kExternControl, pending_command_->pack());
    pending_command_.reset();
    ++counters_.commands_sent;
    last_command_sent_t_ = t;
    command_sent_since_latch_ = true;
  } else if (t >= next_debug_request_t_) {
    const double units = std::round(params_.debug_interval_s / 0.01);
    const uint8_t interval = static_cast<uint8_t>(std::clamp(units, 1.0, 255.0));
    f = encode(cmd::kDebugRequest, {interval});
    next_debug_request_t_ = t + params_.debug_renew_s;
    ++counters_.debug_requests_sent;
  } else if (version_pending_) {
    f = encode(cmd::kVersionRequest, {});
    version_pending_ = false;  // asked once per connection; the reply is stored when it comes
    ++counters_.version_requests_sent;
  } else if (next_label_ < 32) {
    f = encode(cmd::kLabelRequest, {static_cast<uint8_t>(next_label_)});
    ++next_label_;
    ++counters_.label_requests_sent;
  }
  if (!f.empty()) {
    wire_free_t_ = t + wireTimeS(f.size(), params_.baud) + params_.min_frame_gap_s;
    ++counters_.frames_sent;
  }
  return f;
}

PortState LinkState::portState(double t) const {
  if (!open_) return PortState::kClosed;
  if (last_rx_t_ < 0.0) return PortState::kWaitingForData;
  if (t - last_rx_t_ > params_.stale_timeout_s) return PortState::kStale;
  return PortState::kStreaming;
}

}  // namespace mikrokopter
}  // namespace pole_quad
